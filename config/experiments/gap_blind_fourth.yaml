# A fourth blind suite on config/gap_medium.yaml: the same 16 compositions with seeds 401-416,
# generated after the default and the options of the third suite's run were fixed, to check them
# on data none of them was chosen on (docs/notes/2026-12-gap-runs.md, "A seventh run"):
#   snakemake -j2 --configfile config/gap_medium.yaml config/experiments/gap_blind_fourth.yaml -- \
#       results/tables/gap_blind.csv
# The library is gap_medium's and is reused; only the 16 virtual jobs and their diagnoses run.
# Its tables overwrite the other suites' (results/tables/gap_blind*.csv); the case folders differ.
# With `--rerun-triggers mtime` (to reuse a library built at another commit) delete
# results/tables/gap_blind.csv first: that trigger alone does not plan a summary whose file
# exists, even when its cases are new.
gap:
  blind:
    cases:
      - {name: e01_none, seed: 401, effects: {}}
      - {name: e02_none, seed: 402, effects: {}}
      - {name: e03_rate_extension, seed: 403, effects: {rate_extension: {}}}
      - {name: e04_rate_extension, seed: 404, effects: {rate_extension: {}}}
      - {name: e05_cord_damage, seed: 405, effects: {cord_damage: {}}}
      - {name: e06_cord_damage, seed: 406, effects: {cord_damage: {}}}
      - {name: e07_pia_failure, seed: 407, effects: {pia_failure: {}}}
      - {name: e08_pia_failure, seed: 408, effects: {pia_failure: {}}}
      - {name: e09_fluid_flow, seed: 409, effects: {fluid_flow: {}}}
      - {name: e10_fluid_flow, seed: 410, effects: {fluid_flow: {}}}
      - {name: e11_cord_stiffness, seed: 411, effects: {cord_stiffness: {}}}
      - {name: e12_pia_stiffening, seed: 412, effects: {pia_stiffening: {}}}
      - {name: e13_damage_rate, seed: 413, effects: {cord_damage: {}, rate_extension: {}}}
      - {name: e14_failure_flow, seed: 414, effects: {pia_failure: {}, fluid_flow: {}}}
      - {name: e15_cord_damage, seed: 415, effects: {cord_damage: {}}}
      - {name: e16_none, seed: 416, effects: {}}
