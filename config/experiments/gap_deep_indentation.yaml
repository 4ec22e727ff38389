# The tenth run's overlay (docs/notes/2026-12-gap-runs.md, "A tenth run"), on
# config/gap_medium.yaml and config/experiments/gap_indentation.yaml: the same 16 cases and seeds
# (301-316) with the indentation curve taken to 85% compression instead of 72%, past the impact's
# (79% for pellet II), so that a pia tear that starts near the impact's peak deformation, the kind
# the impact trajectory confuses with cord damage, also shows on the indentation loading curve,
# which cord damage leaves unchanged.
#   snakemake -j2 --rerun-triggers mtime --configfile config/gap_medium.yaml \
#       config/experiments/gap_indentation.yaml config/experiments/gap_deep_indentation.yaml \
#       -- results/tables/gap_blind.csv
# The library's indentation runs move to the 0.7 mm mesh (the 0.8 mm one overstates a tear near
# its onset about five-fold: "A ninth run"), the baseline's again on 0.45 mm (the mode), the
# virtual trials on 0.6 mm (between them). The impact library is reused. Its indentation runs
# keep their names, so with `--rerun-triggers mtime` move the ninth run's
# results/gap/library/*indentation* aside first. Its tables overwrite the other suites'
# (results/tables/gap_blind*.csv); the case folders differ.
gap:
  library:
    final_compression: 0.85
    indentation_mesh: indentation_h0.7_t0.13_quarter
    refinement:
      indentation_mesh: indentation_h0.45_t0.13_quarter
  virtual:
    indentation_mesh: indentation_h0.6_t0.13_quarter
  blind:
    cases:
      - {name: dd01_none, seed: 301, effects: {}}
      - {name: dd02_none, seed: 302, effects: {}}
      - {name: dd03_rate_extension, seed: 303, effects: {rate_extension: {}}}
      - {name: dd04_rate_extension, seed: 304, effects: {rate_extension: {}}}
      - {name: dd05_cord_damage, seed: 305, effects: {cord_damage: {}}}
      - {name: dd06_cord_damage, seed: 306, effects: {cord_damage: {}}}
      - {name: dd07_pia_failure, seed: 307, effects: {pia_failure: {}}}
      - {name: dd08_pia_failure, seed: 308, effects: {pia_failure: {}}}
      - {name: dd09_fluid_flow, seed: 309, effects: {fluid_flow: {}}}
      - {name: dd10_fluid_flow, seed: 310, effects: {fluid_flow: {}}}
      - {name: dd11_cord_stiffness, seed: 311, effects: {cord_stiffness: {}}}
      - {name: dd12_pia_stiffening, seed: 312, effects: {pia_stiffening: {}}}
      - {name: dd13_damage_rate, seed: 313, effects: {cord_damage: {}, rate_extension: {}}}
      - {name: dd14_failure_flow, seed: 314, effects: {pia_failure: {}, fluid_flow: {}}}
      - {name: dd15_cord_damage, seed: 315, effects: {cord_damage: {}}}
      - {name: dd16_none, seed: 316, effects: {}}
