# A fifth blind suite on config/gap_medium.yaml: the same 16 compositions with seeds 501-516,
# generated at 5df7e4c with the library rebuilt at that commit, to check the default diagnosis
# (isotropic emulators, pair_margin 0, the pooled gap, 0.5% or twice the noise floor) on data
# it was never looked at with (docs/notes/2026-12-gap-runs.md, "An eleventh run"):
#   snakemake -j2 --configfile config/gap_medium.yaml config/experiments/gap_blind_fifth.yaml -- \
#       results/tables/gap_blind.csv results/tables/gap_emulator.csv results/tables/gap_paper.csv
# Its tables overwrite the other suites' (results/tables/gap_blind*.csv); the case folders differ.
gap:
  blind:
    cases:
      - {name: f01_none, seed: 501, effects: {}}
      - {name: f02_none, seed: 502, effects: {}}
      - {name: f03_rate_extension, seed: 503, effects: {rate_extension: {}}}
      - {name: f04_rate_extension, seed: 504, effects: {rate_extension: {}}}
      - {name: f05_cord_damage, seed: 505, effects: {cord_damage: {}}}
      - {name: f06_cord_damage, seed: 506, effects: {cord_damage: {}}}
      - {name: f07_pia_failure, seed: 507, effects: {pia_failure: {}}}
      - {name: f08_pia_failure, seed: 508, effects: {pia_failure: {}}}
      - {name: f09_fluid_flow, seed: 509, effects: {fluid_flow: {}}}
      - {name: f10_fluid_flow, seed: 510, effects: {fluid_flow: {}}}
      - {name: f11_cord_stiffness, seed: 511, effects: {cord_stiffness: {}}}
      - {name: f12_pia_stiffening, seed: 512, effects: {pia_stiffening: {}}}
      - {name: f13_damage_rate, seed: 513, effects: {cord_damage: {}, rate_extension: {}}}
      - {name: f14_failure_flow, seed: 514, effects: {pia_failure: {}, fluid_flow: {}}}
      - {name: f15_cord_damage, seed: 515, effects: {cord_damage: {}}}
      - {name: f16_none, seed: 516, effects: {}}
