# The indentation channel added to the mid-size suite (docs/notes/2026-12-gap-runs.md, "A ninth
# run"): the third suite's 16 cases (seeds 301-316: the same hidden effects and the same impact
# trials, since the indentation trials are drawn after them) with a 50 /s indentation curve to
# 72% compression in the calibration. Cord damage (Ogden-Roxburgh) leaves a monotonic loading
# curve unchanged and pia tearing does not, so this channel is what should tell them apart on the
# impact trajectory:
#   snakemake -j2 --rerun-triggers mtime --configfile config/gap_medium.yaml \
#       config/experiments/gap_indentation.yaml -- results/tables/gap_blind.csv
# The impact library is gap_medium's and is reused; the indentation library (its 0.8 mm mesh,
# the baseline again on 0.6 mm, the virtual trials on 0.7 mm: between them, as the impact
# channel's 1.8 / 1.2 / 1.5 mm) and the 16 virtual jobs and diagnoses run. Its tables overwrite
# the other suites' (results/tables/gap_blind*.csv); the case folders differ.
gap:
  cases:
    indentation_rates_per_s: [50.0]
  library:
    indentation_mesh: indentation_h0.8_t0.13_quarter
    refinement:
      indentation_mesh: indentation_h0.6_t0.13_quarter
  diagnosis:
    calibration: [impact_I, indentation_r50]
  virtual:
    indentation_mesh: indentation_h0.7_t0.13_quarter
  blind:
    cases:
      - {name: di01_none, seed: 301, effects: {}}
      - {name: di02_none, seed: 302, effects: {}}
      - {name: di03_rate_extension, seed: 303, effects: {rate_extension: {}}}
      - {name: di04_rate_extension, seed: 304, effects: {rate_extension: {}}}
      - {name: di05_cord_damage, seed: 305, effects: {cord_damage: {}}}
      - {name: di06_cord_damage, seed: 306, effects: {cord_damage: {}}}
      - {name: di07_pia_failure, seed: 307, effects: {pia_failure: {}}}
      - {name: di08_pia_failure, seed: 308, effects: {pia_failure: {}}}
      - {name: di09_fluid_flow, seed: 309, effects: {fluid_flow: {}}}
      - {name: di10_fluid_flow, seed: 310, effects: {fluid_flow: {}}}
      - {name: di11_cord_stiffness, seed: 311, effects: {cord_stiffness: {}}}
      - {name: di12_pia_stiffening, seed: 312, effects: {pia_stiffening: {}}}
      - {name: di13_damage_rate, seed: 313, effects: {cord_damage: {}, rate_extension: {}}}
      - {name: di14_failure_flow, seed: 314, effects: {pia_failure: {}, fluid_flow: {}}}
      - {name: di15_cord_damage, seed: 315, effects: {cord_damage: {}}}
      - {name: di16_none, seed: 316, effects: {}}
