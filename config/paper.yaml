# The paper's stages only (materials, indentation, impact, studies, figures, tables, report), in
# the cord's configured QLV reading: the default `snakemake -j2` without its gap example (under a
# minute: results/tables/gap_example.csv) and without the second reading's indentation and
# impact runs (~48 min of CPU: results/tables/qlv_reading.csv, the evidence for the reading), so
# that a command can name the paper's run alone:
#   snakemake -j2 --configfile config/paper.yaml
impact:
  readings: [overstress]
indentation:
  readings: [overstress]
gap:
  enabled: false
  example:
    enabled: false
