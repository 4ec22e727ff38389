# CI smoke run, every rule coarse and short (`snakemake -j2 --configfile config/smoke.yaml`).
# It overlays config/config.yaml (Snakemake merges --configfile on top of it;
# mappings merge key by key, lists are replaced). Every rule runs, on coarse meshes and short
# runs; nothing here is a study result.

meshes:  # coarse meshes, a short impact specimen
  cases:
    indentation: {semi_axis_x_mm: 4.5, semi_axis_y_mm: 3.15, length_mm: 25.0}
    impact: {semi_axis_x_mm: 7.0, semi_axis_y_mm: 5.0, length_mm: 20.0}
  builds:
    - {case: indentation, element_size_mm: 1.2, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: indentation, element_size_mm: 1.2, pia_thickness_mm: 0.13, symmetry: full}
    - {case: impact, element_size_mm: 1.5, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 1.2, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 1.0, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 1.5, pia_thickness_mm: 0.0, symmetry: quarter}
    - {case: impact, element_size_mm: 1.5, pia_thickness_mm: 0.2, symmetry: quarter}
    - {case: impact, element_size_mm: 1.5, pia_thickness_mm: 0.27, symmetry: quarter}
    - {case: impact, element_size_mm: 1.5, pia_thickness_mm: 0.13, symmetry: full}

single_element:
  n_steps: 100
fitting:
  n_steps: 60
  max_nfev: 60
  virtual:
    n_points: 15

impact:                        # coarse 20 mm specimen, one pellet, short run: every rule runs
  mesh: impact_h1.5_t0.13_quarter
  pellets:
    - {name: I, face_area_mm2: 314.0}
  end_time_ms: 5.0             # the pellet is back out of the cord by then

indentation:                 # coarse, short: every rule, nothing here is a study result
  mesh: indentation_h1.2_t0.13_quarter
  readings: [overstress]
  final_compression: 0.2
  rates:
    - {rate_per_s: 50.0, target_dt_us: 2.0}
  mesh_study:
    meshes: [indentation_h1.2_t0.13_quarter]
    rate_per_s: 50.0
    compressions: [0.05, 0.15]   # force_at averages over +- 0.01
  mass_scaling_check:
    rate_per_s: 50.0
    target_dt_us: 1.0
    checkpoint_compression: 0.1

gap:                         # coarse and few: every gap rule runs; nothing here is a result
  enabled: true              # config.yaml's default run leaves the gap stage out; CI runs it
  candidates: [cord_damage]  # one candidate (the blind cases' effect): CI cost
  cases:
    impact_pellets: [I, II]  # I calibrates, II is held out
    indentation_rates_per_s: []
  library:
    impact_mesh: impact_h1.5_t0.13_quarter
    artifact: smoke
    n_runs: 6                # = d + 2 for a 3-parameter effect + velocity: the smallest
    n_baseline: 3            #   library with a thin-plate-spline emulator
    n_validation: 1
    refinement: {impact_mesh: impact_h1_t0.13_quarter}  # the discretisation mode's runs
    impact_window_ms: 4.8    # smoke impact end_time_ms is 5
  nuisance:                  # smoke: only the velocity varies (fewer dimensions, fewer runs)
    friction: [0.1, 0.1]
    cord_scale: [1.0, 1.0]
  diagnosis:
    calibration: [impact_I]
    pairs: false
    n_starts: 2
  virtual:
    impact_mesh: impact_h1.2_t0.13_quarter
    n_trials: 1
  paper:
    n_search: 32
  discrimination:
    n_draws: 2
  blind:
    cases:
      - {name: b01_none, seed: 101, effects: {}}
      - {name: b05_cord_damage, seed: 105, effects: {cord_damage: {softening: 0.5}}}

studies:                     # coarse triplet on the 20 mm specimen: every study rule runs;
                             # nothing here is a study result
  mesh_convergence:          # r = 1.2 and 1.25: below Celik's 1.3 (the table says so)
    meshes: [impact_h1_t0.13_quarter, impact_h1.2_t0.13_quarter, impact_h1.5_t0.13_quarter]
  pia:
    meshes: [impact_h1.5_t0_quarter, impact_h1.5_t0.13_quarter, impact_h1.5_t0.2_quarter,
             impact_h1.5_t0.27_quarter]
