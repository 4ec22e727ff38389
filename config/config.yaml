# cordsim: the paper's study, every value explicit. Keys carry their unit (converted to SI once,
# in cordsim.units). Validated against workflow/schemas/config.schema.yaml before any job
# starts.
# Sources: data/paper/materials.csv (Table 1) and data/paper/assumptions.csv (what the paper omits).

materials:
  cord:                      # spinal cord parenchyma, Table 1 (fit to Jannesar et al. 2018)
    model: ogden
    mu_Pa: 209.0
    alpha: 7.52
    nu: 0.499
    density_kg_m3: 1040.0    # not stated in the paper: data/paper/assumptions.csv
    bulk_form: paper         # paper: K/2 (J-1)^2 (Eq. 1) | lsdyna: K (J - 1 - ln J) (MAT_077_O)
    viscoelastic:
      reading: overstress    # overstress | normalized (docs/design.md; evidence in assumptions.csv)
      prony:
        - {G: 0.033, beta_per_s: 2.0}
        - {G: 0.296, beta_per_s: 13.0}
        - {G: 0.406, beta_per_s: 406.0}
  pia:                       # pia mater, Table 1 (fit to Jin et al. 2006)
    model: ogden
    mu_Pa: 42000.0
    alpha: 12.58
    nu: 0.49
    density_kg_m3: 1130.0    # not stated in the paper: data/paper/assumptions.csv
    bulk_form: paper
  pia_linear:                # comparison pia (Kimpara et al. 2006), Fig. 10
    model: linear_elastic
    E_Pa: 39.3e+6
    nu: 0.3                  # not stated in the paper: data/paper/assumptions.csv
    density_kg_m3: 1130.0

# Meshes (cordsim.mesh): cross-sections inferred from the paper's own facts, recorded in
# data/paper/assumptions.csv. The cord keeps its size; the pia sits outside it.
meshes:
  core_fraction: 0.75         # O-grid inner block size (cordsim.mesh.divisions); 0.75 gives the
                              # paper's element counts within 8% at 0.8 mm (0.6: cord +29%)
  area_preserving: true       # boundary nodes pushed out by the chord sag: exact section area
  quality_bar:                # no inverted element, scaled Jacobian >= 0.5, volume 0.5%
    min_scaled_jacobian: 0.5
    max_volume_rel_error: 0.005
  cases:
    indentation:              # porcine, Fradet et al. 2016 (paper: 25 mm specimen)
      semi_axis_x_mm: 4.5     # lateral
      semi_axis_y_mm: 3.15    # anterior-posterior
      length_mm: 25.0
    impact:                   # bovine, Persson et al. 2009 (paper: 140 mm specimen)
      semi_axis_x_mm: 7.0
      semi_axis_y_mm: 5.0
      length_mm: 140.0
  builds:
    - {case: indentation, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: indentation, element_size_mm: 0.6, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: indentation, element_size_mm: 0.45, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: indentation, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: full}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 0.4, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 0.2, pia_thickness_mm: 0.13, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.0, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.2, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.27, symmetry: quarter}
    - {case: impact, element_size_mm: 0.8, pia_thickness_mm: 0.13, symmetry: full}
    - {case: impact, element_size_mm: 1.2, pia_thickness_mm: 0.13, symmetry: quarter}  # gap library
    - {case: impact, element_size_mm: 1.0, pia_thickness_mm: 0.13, symmetry: quarter}  # refinement
    # the gap library's indentation refinement mesh (gap.library.refinement)
    - {case: indentation, element_size_mm: 0.7, pia_thickness_mm: 0.13, symmetry: quarter}

# Single-element responses and material fits (cordsim.fitting.fit; Table 1, Figs 4-5).
single_element:                       # the uniaxial tests of Figs 4-5 (model and virtual data)
  n_steps: 400                        # equal steps along each constant-rate ramp
  readings: [overstress, normalized]  # both QLV readings are written (docs/design.md)
  cord_rates_per_s: [0.32, 2.83, 25.44, 77.22]   # paper: Jannesar et al. (2018) rates
  cord_final_strain: -0.65            # inferred from the paper's R^2 and RMSE (assumptions.csv)
  pia_rate_per_s: 0.05                # paper: Jin et al. (2006) quasi-static rate
  pia_final_strain: 0.20              # assumed tension range (assumptions.csv)
fitting:
  forward_model: single_element       # single_element (the solver's laws) | incompressible
  n_steps: 200                        # forward-model steps per curve evaluation
  max_nfev: 2000                      # optimiser budget per stage (trf, 2-point Jacobian)
  bounds:                             # box of the search (log coordinates inside)
    mu_Pa: [1.0, 1.0e+6]
    alpha: [0.5, 50.0]
    beta_per_s: [1.0e-2, 1.0e+5]
    z: [-15.0, 15.0]                  # softmax coordinates of G_i (G_i down to ~3e-7)
  cord:
    initial_G: [0.25, 0.25, 0.25]     # paper: initial guesses 0.25
    initial_beta_per_s: [2.83, 25.44, 77.22]   # paper: "corresponding to the strain rates"
    initial_alpha: 2.0                # not stated; mu0 then follows from the initial slope
  pia:
    initial_alpha: 2.0
  virtual:                            # used only when data/experimental holds no curves
    seed: 2021
    noise_fraction: 0.02              # assumptions.csv: virtual_noise_fraction
    n_points: 40

# Impact validation case (Persson 2009; cordsim.scenarios.impact).
impact:                        # Persson et al. (2009) pellet impact, paper "Transverse Impact"
  mesh: impact_h0.8_t0.13_quarter   # paper: 0.8 mm, pia 0.13 mm; quarter symmetry
  readings: [overstress, normalized]  # both QLV readings run: results/tables/qlv_reading.csv
  pellets:                     # paper: same mass, faces of 314 / 157 / 78.5 mm^2
    - {name: I, face_area_mm2: 314.0}
    - {name: II, face_area_mm2: 157.0}
    - {name: III, face_area_mm2: 78.5}
  pellet_mass_g: 7.0           # paper: 7 g (the model carries its share: 1.75 g on a quarter)
  velocity_source: common_average  # every pellet at one speed, the mean of the pellets' trial
                               # averages (3.21 m/s; Fig. 11 table, data/paper/velocities.csv) |
                               # trial_average: each pellet at its own trials' average (3.23 /
                               # 2.92 / 3.49) | reported: all at velocity_m_s (docs/reproduction.md)
  velocity_m_s: 4.5            # paper: the experiments' reported nominal velocity
  fillet_mm: 0.5               # not stated: a small edge fillet so the face edge is not a knife
  pellet_length_mm: 10.0       # not stated; only the face touches the cord
  prestretch: 0.08             # paper: 8% engineering axial strain, then relaxation (60 s)
  friction: 0.1                # paper: pia-impactor, static = dynamic (Rashid et al. 2012)
  support_friction: 0.1        # not stated: the pellet's value
  penalty_scale: 0.1           # k = scale m / dt_ref^2, dt_ref the largest step seen
  gap_mm: 0.05                 # pellet face above the cord at t = 0
  gravity_m_s2: 9.81           # on the pellet, along -y (vertical rig; the cord's weight is
                               # carried by the support and left out)
  end_time_ms: 25.0            # through loading, rebound and unloading
  output_interval_us: 10.0     # history rows (the 4,500 Hz series is resampled from these)
  field_interval_us: 100.0     # mid-span section sampling (compression, area reduction)
  field_output_interval_us: 500.0  # full field frames for ParaView (results/fields/<run>.xdmf:
                               # stress, strain, rate, velocity; 0.8 MB a frame, 41 MB a run at
                               # 0.8 mm), a multiple of field_interval_us; 0: none
  sample_rate_Hz: 4500.0       # paper: trajectories reported at 4,500 Hz
  relax_tolerance: 1.0e-3      # out-of-balance / internal force norm at the relaxed state
  relax_max_cycles: 50000
  energy_tolerance: 0.05       # solver stops if |balance error| > 5% of the largest energy
  formulation: full            # paper: fully integrated hexahedra
  precision: float32           # element and law arithmetic | float64 (nodal state and time
                               # integration stay float64; the 0.8 mm validation runs' table
                               # within 0.04 points of float64; the relaxation, the indentation
                               # and the gap stage run float64: docs/performance.md, "Mixed
                               # precision")
  compression_reference: nominal  # transverse compression = on-axis deformation / the section's
                               # depth as meshed, before the pre-stretch | relaxed: / the relaxed,
                               # pre-stretched depth at impact (docs/reproduction.md)
  rate_measure: loading_mean   # Fig. 12's per-element rate: strain at the maximum deformation
                               # over the loading time | sampled_max: the largest rate over any
                               # strain_rate_interval_us of the contact (docs/reproduction.md)
  rate_threshold_per_s: 77.22  # paper: highest calibrated strain rate (Fig. 12)
  strain_rate_interval_us: 100.0  # the sampled_max rate's sampling interval
                               # (cordsim.solver.strain_rate; assumptions.csv)
  max_dt_us: 2.0               # step bound: the pia-free model (cord alone ~35 us) would let the
                               # pellet move a node 10-20% of an element per step (pia: ~1 us)
  subcycle: 4                  # cord elements away from the pia step 4 x the pia's step (1: off).
                               # 22 runs measured: maximum deformation within 0.01%, the other
                               # outputs within ~1% of the unsubcycled runs (the stiff linear
                               # pia's sampled ones more), 47-49% fewer element updates
                               # (docs/performance.md, "Subcycling")
  end_at: end_time             # end_time | max_deformation (stop one field interval after the
                               # pellet turns back: all a mesh-convergence run needs) |
                               # separation (stop just after the pellet leaves the cord)

# The impact studies (cordsim.studies.impact, workflow/rules/studies.smk).
studies:                       # the impact studies, every pellet of impact.pellets, in
                               # the default QLV reading (materials.cord.viscoelastic.reading)
  mesh_convergence:            # paper: Richardson extrapolation over 0.8 / 0.4 / 0.2 mm
    meshes: [impact_h0.2_t0.13_quarter, impact_h0.4_t0.13_quarter,
             impact_h0.8_t0.13_quarter]        # fine to coarse (Celik et al. 2008 order)
    pellets: [I]               # paper: "a model" at three mesh sizes. Pellet I: its meshes
                               # differed most when all three triplets ran (0.47% against 0.24
                               # and 0.31%, at 4.5 m/s: docs/notes/2026-12-performance-history.md);
                               # [I, II, III] repeats it per pellet (+2 h of CPU: two 0.2 mm runs)
    safety_factor: 1.25        # Celik et al. (2008): Fs = 1.25 for three or more grids
    asymptotic_tolerance: 0.1  # in the asymptotic range when |GCI_32 / (r21^p GCI_21) - 1| <= 0.1
    impact:                    # impact keys these runs override (the same on all three meshes):
      end_at: max_deformation  # the extrapolated quantities peak by then (~2.5 ms of the 25)
      subcycle: 3              # measured at 0.8 mm: maximum deformation within 0.005%, compression
                               # within 0.13% of the unsubcycled runs; 3 is what the 0.2 mm runs
                               # were measured with (docs/performance.md)
  velocity:                    # Fig. 11: each pellet at the paper's velocity table values
    levels: [min, average, max]   # columns of data/paper/velocities.csv
    impact:                    # every output of these runs (Figs 3, 11: the trajectory to
      end_at: separation       # separation; the maxima) is complete when the pellet leaves
  pia:                         # paper: thickness 0, 0.13, 0.20, 0.27 mm and a linear elastic pia
    meshes: [impact_h0.8_t0_quarter, impact_h0.8_t0.13_quarter, impact_h0.8_t0.2_quarter,
             impact_h0.8_t0.27_quarter]
    linear_material: pia_linear   # materials entry replacing the Ogden pia on impact.mesh
    impact:                    # likewise (Fig. 10: maxima; its pia strain distribution then
      end_at: separation       # covers the contact only); the 0.13 mm member is then a run of
                               # its own, not the validation run (which goes on to
                               # impact.end_time_ms for Figs 7-9 and the gap library)

# Figures 1-2 take their meshes and rigid bodies from the indentation and impact sections.
figures:
  report:
    title: "cordsim: reproduction of the spinal cord-pia FE study (Ogden + QLV cord, Ogden pia)"
    open_questions:                       # topic -> data/paper/assumptions.csv quantities
      QLV reading: [qlv_reading]
      Cross-sections: [indentation_section_semi_axes, impact_section_semi_axes, pia_placement,
                       pia_share_definition]
      Densities: [cord_density, pia_density]
      Linear elastic pia: [pia_elastic_nu]
      Impact numbers (docs/reproduction.md): [impact_velocity_source,
                                              impact_compression_definition,
                                              impact_strain_rate_definition]

# Indentation validation case (Fradet 2016; cordsim.scenarios.indentation).
indentation:                 # Fradet et al. (2016), paper "Transverse Indentation ..." and Fig. 6
  mesh: indentation_h0.45_t0.13_quarter   # paper: 0.45 mm used for the study
  readings: [overstress, normalized]      # both QLV readings at every rate (docs/design.md)
  final_compression: 0.72    # paper: to at least 70% (travel after preload / depth after it)
  rates:                     # nominal rates; velocity = rate x initial AP depth of the mesh
    - {rate_per_s: 0.5, target_dt_us: 80.0}   # mass scaled (pia step ~0.9 us unscaled)
    - {rate_per_s: 5.0, target_dt_us: 8.0}    # mass scaled
    - {rate_per_s: 50.0, target_dt_us: null}  # no mass scaling at 50 /s
  model:
    preload_N: 0.2           # paper: 0.2 N, as in the experiment (whole specimen)
    face_area_mm2: 19.6      # paper: 5 mm indenter, 19.6 mm^2
    fillet_mm: 0.2           # not stated: "small edge fillet" (smooth contact at the edge)
    indenter_length_mm: 5.0  # only the face and its fillet meet the cord
    indenter_friction: 0.1   # paper: static = dynamic 0.1, pia-metal (Rashid et al. 2012)
    support_friction: 0.1    # not stated: the same tissue-metal value on the support
    formulation: full        # paper: fully integrated hexahedra
    penalty_scale: 0.1       # k = 0.1 m / dt_ref^2, dt_ref the largest step seen
    mass_scaling: initial    # once at t = 0 | dynamic: re-scaled every cycle (LS-DYNA default;
                             # +24% force at 70% at 0.5 /s, 80 us: scenarios/indentation.py)
    output_step: 0.0025      # compression between history rows
  mesh_study:                # paper: force at 10-50% for 0.8, 0.6, 0.45 mm
    meshes: [indentation_h0.8_t0.13_quarter, indentation_h0.6_t0.13_quarter,
             indentation_h0.45_t0.13_quarter]
    rate_per_s: 50.0         # not stated; the unscaled rate, so mass scaling cannot mix in
    compressions: [0.1, 0.2, 0.3, 0.4, 0.5]
  mass_scaling_check:        # force within 1% of a run with less scaling
    rate_per_s: 0.5
    target_dt_us: 40.0       # half the 0.5 /s target: 4x less added mass
    checkpoint_compression: 0.6   # the paper's 60% agreement limit

# Sim-to-real gap diagnosis (cordsim.gap, workflow/rules/gap.smk, docs/gap.md).
gap:                         # sim-to-real gap diagnosis (docs/gap.md)
  enabled: false             # the library and blind suite, opt-in: config/gap_medium.yaml
                             # (workstation, hours) or config/gap_full.yaml (cluster; docs/gap.md
                             # "Cost")
  example:                   # the default run's gap stage (under a minute): a shipped VIRTUAL
    enabled: true            # experiment with a known hidden effect diagnosed through the
    experiment_dir: examples/diagnose/experiment   # shipped library, set beside its truth
    truth: examples/diagnose/truth/truth.json      # (results/tables/gap_example.csv)
    library: data/gap_library/medium
  candidates: [rate_extension, cord_damage, pia_failure, fluid_flow]
  cases:                     # experimental conditions simulated for the library and trials
    impact_pellets: [I, II, III]
    indentation_rates_per_s: [5.0, 50.0]
  library:
    impact_mesh: impact_h1.2_t0.13_quarter        # coarser than the study's 0.8 mm (cost); the
    indentation_mesh: indentation_h0.8_t0.13_quarter   # virtual experiments use other meshes
    n_runs: 24               # Latin-hypercube runs per candidate and case (<= 6 dimensions)
    n_baseline: 12           # runs of the baseline per case (nuisances only, <= 3 dimensions)
    n_validation: 3          # fresh runs per effect and case, never in the emulator's library
    refinement:              # the baseline's runs again on a finer mesh: their difference is the
      impact_mesh: impact_h1_t0.13_quarter  # discretisation mode every fit may add, one per
      indentation_mesh: indentation_h0.7_t0.13_quarter  # channel (not the virtual meshes)
    seed: 20261212
    artifact: full           # rule gap_library_artifact copies this library, stamped, to
                             # data/gap_library/<artifact>/ for shipping (docs/gap.md)
    smoothing: 0.0           # thin-plate-spline smoothing (0: interpolate the runs)
    anisotropic: true        # per-dimension scales chosen by leave-one-out: pia tearing's
                             # switch-like response emulated twice as well (docs/gap.md,
                             # "Method"; docs/notes/2026-12-25-gap-gates-within.md)
    grid_step_ms: 0.05       # the emulated trajectory's time step (20 kHz > 4,500 Hz samples)
    impact_window_ms: 24.0   # trajectory kept from first contact (impact end_time_ms 25)
    compression_step: 0.01   # the emulated indentation curve's step
    final_compression: 0.72  # paper: to at least 70%
    indentation_rates:       # mass scaling per rate (as the indentation stage)
      - {rate_per_s: 5.0, target_dt_us: 8.0}
      - {rate_per_s: 50.0, target_dt_us: null}
  nuisance:                  # simulated nuisances: [low, high] of the library and the fits
    friction: [0.05, 0.2]    # pellet/indenter and support Coulomb coefficient (paper: 0.1)
    velocity_m_s: [4.2, 4.8] # impact velocity spread around the reported 4.5 m/s
    cord_scale: [0.95, 1.05] # cross-section scale (specimen size; +-5%)
  diagnosis:
    calibration: [impact_I, indentation_r50]  # fitted; every other case is held out
    pairs: true              # also fit every pair of candidates (superposed emulators)
    timing_offset_max_ms: 0.5   # |tau| bound per impact trial (about two 4,500 Hz frames)
    split_compression: 0.6   # indentation phases below / above (paper: diverges above 60%)
    gap_threshold: 0.005     # relative RMS gap below which the cause is `none`: with the
                             # discretisation mode the mid-size suite's null cases miss by
                             # 0.27-0.55% (docs/notes/2026-12-gap-runs.md, "A fifth run")
    noise_multiple: 2.0      # ... or this x the data's own noise floor, where larger (the 12
                             # null cases: 0.75-1.73 x theirs;
                             # docs/notes/2026-12-gap-runs.md, "An eighth run")
    bic_margin: 10.0         # delta BIC a candidate needs ("very strong", Kass & Raftery 1995)
    residual_fraction: 0.35  # share of the calibration gap the winner may leave
    emulator_margin: 1.0     # the winner removes more of the gap than this x its emulator's
                             # leave-one-out error (0: off)
    pair_margin: 0.0         # delta BIC a pair needs over its best member (0: off)
    gap_decision: pooled     # pooled: the gap of all channels decides; per_channel: each
                             # channel against its own threshold
                             # (docs/notes/2026-12-gap-runs.md, "A tenth run")
    name_probability: 0.9    # the answer names a cause (or a pair) only when its presence
                             # probability exceeds this, else the smallest set of candidates
                             # above it (a|b), else unexplained (docs/gap.md, "Probabilities")
    evidence_temperature: 3.0  # p_m ~ P_m Z_m^(1/T): the untempered evidence is overconfident
                             # (docs/notes/2026-12-25-gap-rivals.md; T = 1: plain posterior)
    specimen_extrapolation: 0.25  # each trial is its own specimen with its own nuisances,
                             # which may lie this share of their library range beyond it
                             # (docs/gap.md, "Specimens")
    velocity_sd_m_s: 0.05    # sd of an impact velocity a trial file gives (velocity_m_s): the
                             # specimen's velocity is held within 2 sd of it
    max_rel_se: 0.25         # identifiable: standard error < 25% of the parameter's range
    n_starts: 4              # least-squares starts per model
    seed: 0
    discretisation_amplitude: [0.0, 5.0]  # each channel's mode amplitude: 0 the library mesh,
                             # 1 the refinement; the converged limit at order 2 is 1/(1-r^-2):
                             # impact (1.2 -> 1.0 mm) 3.3, indentation (0.8 -> 0.7 mm) 4.3
  virtual:                   # virtual experiments (labelled virtual everywhere)
    impact_mesh: impact_h0.8_t0.13_quarter          # not the library's mesh
    indentation_mesh: indentation_h0.6_t0.13_quarter
    n_trials: 3              # specimens (trials) per case
    velocity_sd_m_s: 0.15
    scale_sd: 0.03
    noise_displacement_mm: 0.02
    noise_force_N: 0.02
    timing_offset_sd_ms: 0.1
    sample_rate_Hz: 4500.0   # paper: Persson (2009) trajectories at 4,500 Hz
    noise_correlation_ms: 0.0  # trajectory noise: white (0) or an AR(1) drift over this time
    quantum_mm: 0.0          # trajectory samples rounded to this step (0: not digitised)
    clip_specimens: true     # specimens' velocity and size clipped to gap.nuisance's bounds
    oracle: false            # also simulate each specimen without the hidden effect: the
                             # truth's signal-to-noise (the benchmark's strata; twice the runs)
    velocity_measurement_sd_m_s: null  # a measured impact velocity in each trial file, the
                             # true one plus this sd of error (null: none written)
  paper:                     # the paper's reported gap as evidence (results/tables/gap_paper.csv)
    n_search: 256            # emulator evaluations per candidate
    ratio_tolerance: 0.2     # unloading ratio within 20% of the reported 2.5
    force_tolerance: 0.1     # indentation below the split within 10% (the paper: within 1 SD)
  discrimination:            # which mechanisms the library's cases tell apart, which added case
    noise_rel: 0.005         # would (results/tables/gap_discrimination.csv; docs/gap.md): the
    n_draws: 8               # synthetic data's white noise (share of each case's peak), data
    seed: 0                  # sets per hidden candidate and protocol, and the share of the
    required: 0.9            # detectable ones in which a rival must lose by bic_margin
  blind:                     # >= 16 seeded cases; effects with no values are drawn by the seed
    threshold_sweep: [0.0025, 0.005, 0.0075, 0.01, 0.015, 0.02, 0.03, 0.05]  # post hoc table
    cases:
      - {name: b01_none, seed: 101, effects: {}}
      - {name: b02_none, seed: 102, effects: {}}
      - {name: b03_rate_extension, seed: 103, effects: {rate_extension: {}}}
      - {name: b04_rate_extension, seed: 104, effects: {rate_extension: {}}}
      - {name: b05_cord_damage, seed: 105, effects: {cord_damage: {}}}
      - {name: b06_cord_damage, seed: 106, effects: {cord_damage: {}}}
      - {name: b07_pia_failure, seed: 107, effects: {pia_failure: {}}}
      - {name: b08_pia_failure, seed: 108, effects: {pia_failure: {}}}
      - {name: b09_fluid_flow, seed: 109, effects: {fluid_flow: {}}}
      - {name: b10_fluid_flow, seed: 110, effects: {fluid_flow: {}}}
      - {name: b11_cord_stiffness, seed: 111, effects: {cord_stiffness: {}}}
      - {name: b12_pia_stiffening, seed: 112, effects: {pia_stiffening: {}}}
      - {name: b13_damage_rate, seed: 113, effects: {cord_damage: {}, rate_extension: {}}}
      - {name: b14_failure_flow, seed: 114, effects: {pia_failure: {}, fluid_flow: {}}}
      - {name: b15_cord_damage, seed: 115, effects: {cord_damage: {}}}
      - {name: b16_none, seed: 116, effects: {}}
