# The gap stage at workstation scale (mid size): the paper's configuration plus the gap stage.
# An overlay on config/config.yaml; its blind suite runs on the 2-core machine in about 1.7-2.4
# hours with -j2 (docs/gap.md, "Cost"):
#   snakemake -j2 --configfile config/gap_medium.yaml -- results/tables/gap_blind.csv \
#       results/tables/gap_emulator.csv results/tables/gap_paper.csv
# Reduced from the full stage (config/gap_full.yaml), each for cost: impact only (pellet I
# calibrates, II is held out), friction and cross-section fixed at their nominal values (the
# library varies the impact velocity only), 8 library runs per candidate and case (24 for
# pia_failure) on a 1.8 mm mesh (and the baseline's again on 1.2 mm, the discretisation mode),
# one virtual specimen per case on a 1.5 mm mesh, 13 ms simulated instead of 25, and the cord
# subcycled (impact.subcycle 3; within 0.005% of the unsubcycled maximum deformation at 0.8 mm).
# The 16 blind cases, the candidates and the decision rule are the full configuration's. Records
# of the experiments run on top of it are in config/experiments/.
meshes:
  builds:                    # config.yaml's list plus the 1.8 and 1.5 mm meshes (0.7 mm
                             # indentation: config/experiments/gap_indentation.yaml's
                             # virtual mesh)
    - {case: indentation, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: indentation, element_size_mm: 0.6, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: indentation, element_size_mm: 0.45, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: indentation, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: full}
    - {case: indentation, element_size_mm: 0.7, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 0.4, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 0.2, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.0, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.2, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.27, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: full}
    - {case: impact, element_size_mm: 1.2, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 1.8, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 1.5, pia_thickness_mm: 0.13, symmetry: quarter}

impact:                      # library and virtual runs alike
  subcycle: 3
  end_time_ms: 13.0          # the pellet is back at its contact point by ~6-7 ms in every run
                             # (the phase analysis ends there); the full stage keeps 25 ms

gap:
  enabled: true              # config.yaml's default run leaves the gap stage out
  cases:
    impact_pellets: [I, II]  # I calibrates, II is held out
    indentation_rates_per_s: []
  library:
    impact_mesh: impact_h1.8_t0.13_quarter   # 1,248 elements
    artifact: medium         # the library that ships: data/gap_library/medium/
    n_runs: 8                # >= d + 2 for a 3-parameter effect + velocity
    n_runs_by_effect:        # pia_failure's threshold response: 8 runs emulated it to 6% of the
      pia_failure: 24        #   peak; 32 runs more (docs/notes/2026-12-gap-runs.md, "A fourth run")
    n_baseline: 4
    n_validation: 1
    refinement:              # the baseline's runs again on 1.2 mm: the discretisation mode
      impact_mesh: impact_h1.2_t0.13_quarter   # (docs/notes/2026-12-gap-runs.md, "A fifth run")
    impact_window_ms: 12.0
  nuisance:
    friction: [0.1, 0.1]     # the paper's value, not varied (cost: one more library dimension)
    cord_scale: [1.0, 1.0]
  diagnosis:
    calibration: [impact_I]
    discretisation_amplitude: [0.0, 3.0]   # 1/(1 - 1.2/1.8): the converged limit at order 1
  virtual:
    impact_mesh: impact_h1.5_t0.13_quarter   # 1,880 elements: not the library's mesh
    n_trials: 1
