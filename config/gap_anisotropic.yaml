# The mid-size overlay's emulators with per-dimension scales (docs/gap.md, "A sixth
# run"), on top of config/gap_medium.yaml and a blind-suite file:
#   snakemake -j2 --configfile config/gap_medium.yaml config/gap_blind_third.yaml \
#       config/gap_anisotropic.yaml -- results/tables/gap_blind.csv
# No library run reads this setting; the emulator check, the diagnoses and the paper's gap rerun.
gap:
  library:
    anisotropic: true
