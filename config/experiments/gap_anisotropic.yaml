# The mid-size overlay's emulators with per-dimension scales (docs/notes/2026-12-gap-runs.md,
# "A sixth run"), on top of config/gap_medium.yaml and a blind-suite file:
#   snakemake -j2 --configfile config/gap_medium.yaml config/experiments/gap_blind_third.yaml \
#       config/experiments/gap_anisotropic.yaml -- results/tables/gap_blind.csv
# No library run reads this setting; the emulator check, the diagnoses and the paper's gap rerun.
# The default since 2026-12-25 (config/config.yaml): kept so that the sixth run's commands
# still name it; that run's default arm was `anisotropic: false`.
gap:
  library:
    anisotropic: true
