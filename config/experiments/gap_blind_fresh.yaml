# A second blind suite on config/gap_medium.yaml: the same 16 compositions of hidden effects with
# new seeds (so new drawn values, specimens, noise and offsets), to check on data never looked at
# a setting read off the first suite (docs/notes/2026-12-gap-runs.md, "A fifth run"):
#   snakemake -j2 --configfile config/gap_medium.yaml config/experiments/gap_blind_fresh.yaml -- \
#       results/tables/gap_blind.csv
# The library is gap_medium's and is reused; only the 16 virtual jobs and their diagnoses run.
# Its tables overwrite the first suite's (results/tables/gap_blind*.csv); the case folders differ.
gap:
  blind:
    cases:
      - {name: c01_none, seed: 201, effects: {}}
      - {name: c02_none, seed: 202, effects: {}}
      - {name: c03_rate_extension, seed: 203, effects: {rate_extension: {}}}
      - {name: c04_rate_extension, seed: 204, effects: {rate_extension: {}}}
      - {name: c05_cord_damage, seed: 205, effects: {cord_damage: {}}}
      - {name: c06_cord_damage, seed: 206, effects: {cord_damage: {}}}
      - {name: c07_pia_failure, seed: 207, effects: {pia_failure: {}}}
      - {name: c08_pia_failure, seed: 208, effects: {pia_failure: {}}}
      - {name: c09_fluid_flow, seed: 209, effects: {fluid_flow: {}}}
      - {name: c10_fluid_flow, seed: 210, effects: {fluid_flow: {}}}
      - {name: c11_cord_stiffness, seed: 211, effects: {cord_stiffness: {}}}
      - {name: c12_pia_stiffening, seed: 212, effects: {pia_stiffening: {}}}
      - {name: c13_damage_rate, seed: 213, effects: {cord_damage: {}, rate_extension: {}}}
      - {name: c14_failure_flow, seed: 214, effects: {pia_failure: {}, fluid_flow: {}}}
      - {name: c15_cord_damage, seed: 215, effects: {cord_damage: {}}}
      - {name: c16_none, seed: 216, effects: {}}
