# A third blind suite on config/gap_medium.yaml: the same 16 compositions with seeds 301-316, to
# check on data never looked at the rules chosen after the first two suites
# (docs/notes/2026-12-gap-runs.md, "A sixth run"):
#   snakemake -j2 --configfile config/gap_medium.yaml config/experiments/gap_blind_third.yaml -- \
#       results/tables/gap_blind.csv
# The library is gap_medium's and is reused; only the 16 virtual jobs and their diagnoses run.
# Its tables overwrite the other suites' (results/tables/gap_blind*.csv); the case folders differ.
gap:
  blind:
    cases:
      - {name: d01_none, seed: 301, effects: {}}
      - {name: d02_none, seed: 302, effects: {}}
      - {name: d03_rate_extension, seed: 303, effects: {rate_extension: {}}}
      - {name: d04_rate_extension, seed: 304, effects: {rate_extension: {}}}
      - {name: d05_cord_damage, seed: 305, effects: {cord_damage: {}}}
      - {name: d06_cord_damage, seed: 306, effects: {cord_damage: {}}}
      - {name: d07_pia_failure, seed: 307, effects: {pia_failure: {}}}
      - {name: d08_pia_failure, seed: 308, effects: {pia_failure: {}}}
      - {name: d09_fluid_flow, seed: 309, effects: {fluid_flow: {}}}
      - {name: d10_fluid_flow, seed: 310, effects: {fluid_flow: {}}}
      - {name: d11_cord_stiffness, seed: 311, effects: {cord_stiffness: {}}}
      - {name: d12_pia_stiffening, seed: 312, effects: {pia_stiffening: {}}}
      - {name: d13_damage_rate, seed: 313, effects: {cord_damage: {}, rate_extension: {}}}
      - {name: d14_failure_flow, seed: 314, effects: {pia_failure: {}, fluid_flow: {}}}
      - {name: d15_cord_damage, seed: 315, effects: {cord_damage: {}}}
      - {name: d16_none, seed: 316, effects: {}}
