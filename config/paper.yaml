# The paper's stages only: materials, indentation, impact, studies, figures, tables and the report,
# without the gap stage (issue 7), whose full library is cluster work (docs/gap.md, "Cost"):
#   snakemake -j2 --configfile config/paper.yaml
gap:
  enabled: false
