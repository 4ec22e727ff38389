# The parsimony rule for pairs switched on (docs/notes/2026-12-gap-runs.md, "A fifth run",
# "A sixth run"), on top of config/gap_medium.yaml and a blind-suite file (and optionally
# config/experiments/gap_anisotropic.yaml):
#   snakemake -j2 --configfile config/gap_medium.yaml config/experiments/gap_blind_third.yaml \
#       config/experiments/gap_pair_margin.yaml -- results/tables/gap_blind.csv
# Measured on three suites, not the default. Only the diagnoses and the suite's tables rerun.
gap:
  diagnosis:
    pair_margin: 10.0
