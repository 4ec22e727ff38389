# The full gap library (cluster scale): the paper's stages plus the whole gap stage of config.yaml.
# An overlay on config/config.yaml: 690 library runs and the blind suite's full-model trials,
# roughly 160 CPU-hours (an estimate scaled from measured runs, not a measured run: docs/gap.md,
# "Cost"), which is cluster work:
#   snakemake --profile config/profiles/slurm --configfile config/gap_full.yaml
# On a workstation use config/gap_medium.yaml (the same stage at mid size) instead.
gap:
  enabled: true
