# The paper's stages only (materials, indentation, impact, studies, figures, tables, report): the
# same run as the default `snakemake -j2`, which leaves the gap stage out; kept so that a command
# can name it explicitly:
#   snakemake -j2 --configfile config/paper.yaml
gap:
  enabled: false
