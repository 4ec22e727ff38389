# The paper's stages only (materials, indentation, impact, studies, figures, tables, report): the
# default `snakemake -j2` without its gap example (under a minute: results/tables/gap_example.csv),
# so that a command can name the paper's run alone:
#   snakemake -j2 --configfile config/paper.yaml
gap:
  enabled: false
  example:
    enabled: false
