$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  cordsim study configuration. Every key carries its unit in its name; every object is closed
  (additionalProperties: false) so a typo'd key is an error, not a silently ignored value.
  The material laws' entries ($defs.material, the model choice, and one $defs entry per law)
  are made from the law records by cordsim.config.schema.config_schema, which completes this
  file; the ranges of the QLV wrapper and the effects below mirror cordsim.materials.params (a
  test checks they agree).
type: object
additionalProperties: false
required: [materials, meshes, single_element, fitting, indentation, impact, figures, gap, studies]

$defs:
  study_impact:
    type: object
    additionalProperties: false
    description: impact keys a study's runs override, on every run of the study alike
    properties:
      end_at: {enum: [end_time, max_deformation, separation]}
      compression_reference: {enum: [nominal, relaxed]}
      rate_measure: {enum: [loading_mean, sampled_max]}
      subcycle: {type: integer, minimum: 1, maximum: 64}
      precision: {enum: [float64, float32]}
  prony_term:
    type: object
    additionalProperties: false
    required: [G, beta_per_s]
    properties:
      G: {type: number, minimum: 0, maximum: 1, description: normalised Prony shear coefficient}
      beta_per_s: {type: number, exclusiveMinimum: 0, description: decay constant, 1/s}
  viscoelastic:
    type: object
    additionalProperties: false
    required: [reading, prony]
    properties:
      reading: {enum: [overstress, normalized]}
      history_precision: {enum: [float64, float32]}
      prony: {type: array, minItems: 1, maxItems: 6, items: {$ref: "#/$defs/prony_term"}}
  damage:
    type: object
    additionalProperties: false
    required: [softening, energy_scale_Pa, beta]
    properties:
      softening: {type: number, minimum: 0, exclusiveMaximum: 1, description: "Ogden-Roxburgh 1/r"}
      energy_scale_Pa: {type: number, exclusiveMinimum: 0, description: "Ogden-Roxburgh m, Pa"}
      beta: {type: number, minimum: 0, description: "Ogden-Roxburgh beta"}
  failure:
    type: object
    additionalProperties: false
    required: [failure_strain, band_strain, residual]
    properties:
      failure_strain: {type: number, exclusiveMinimum: 0, description: "max principal engineering strain at onset"}
      band_strain: {type: number, exclusiveMinimum: 0, description: "strain band of the softening"}
      residual: {type: number, exclusiveMinimum: 0, maximum: 1, description: "stress fraction kept after failure"}
  drainage:
    type: object
    additionalProperties: false
    required: [nu_drained, permeability_m4_per_N_s, drainage_length_mm]
    properties:
      nu_drained: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "drained Poisson's ratio (<= the law's nu; checked in code)"}
      permeability_m4_per_N_s: {type: number, exclusiveMinimum: 0, description: "hydraulic permeability, m^4/(N s)"}
      drainage_length_mm: {type: number, exclusiveMinimum: 0, description: "drainage length, mm"}
  gap_range:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number}
  gap_effect_values:           # effect name -> {parameter: value}; {} = drawn with the seed
    type: object
    propertyNames: {enum: [rate_extension, cord_damage, pia_failure, fluid_flow,
                           cord_stiffness, pia_stiffening]}
    additionalProperties:
      type: object
      additionalProperties: {type: number}

  mesh_case:
    type: object
    additionalProperties: false
    required: [semi_axis_x_mm, semi_axis_y_mm, length_mm]
    properties:
      semi_axis_x_mm: {type: number, exclusiveMinimum: 0, maximum: 50}
      semi_axis_y_mm: {type: number, exclusiveMinimum: 0, maximum: 50}
      length_mm: {type: number, exclusiveMinimum: 0, maximum: 1000}

properties:
  materials:
    type: object
    additionalProperties: false
    required: [cord, pia, pia_linear]
    properties:
      cord: {$ref: "#/$defs/material"}
      pia: {$ref: "#/$defs/material"}
      pia_linear: {$ref: "#/$defs/material"}
  meshes:
    type: object
    additionalProperties: false
    required: [core_fraction, area_preserving, quality_bar, cases, builds]
    properties:
      core_fraction: {type: number, minimum: 0.3, maximum: 0.85}
      area_preserving: {type: boolean}
      quality_bar:
        type: object
        additionalProperties: false
        required: [min_scaled_jacobian, max_volume_rel_error]
        properties:
          min_scaled_jacobian: {type: number, exclusiveMinimum: 0, maximum: 1}
          max_volume_rel_error: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      cases:
        type: object
        additionalProperties: false
        required: [indentation, impact]
        properties:
          indentation: {$ref: "#/$defs/mesh_case"}
          impact: {$ref: "#/$defs/mesh_case"}
      builds:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [case, element_size_mm, pia_thickness_mm, symmetry]
          properties:
            case: {enum: [indentation, impact]}
            element_size_mm: {type: number, exclusiveMinimum: 0, maximum: 5}
            pia_thickness_mm: {type: number, minimum: 0, maximum: 1}
            symmetry: {enum: [full, half, quarter]}

  single_element:
    type: object
    additionalProperties: false
    required: [n_steps, readings, cord_rates_per_s, cord_final_strain, pia_rate_per_s,
               pia_final_strain]
    properties:
      n_steps: {type: integer, minimum: 1, maximum: 100000}
      readings:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [overstress, normalized]}
      cord_rates_per_s:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, maximum: 10000}
      cord_final_strain: {type: number, exclusiveMinimum: -0.95, exclusiveMaximum: 0}
      pia_rate_per_s: {type: number, exclusiveMinimum: 0, maximum: 10000}
      pia_final_strain: {type: number, exclusiveMinimum: 0, maximum: 2}
  fitting:
    type: object
    additionalProperties: false
    required: [forward_model, n_steps, max_nfev, bounds, cord, pia, virtual]
    properties:
      forward_model: {enum: [single_element, incompressible]}
      n_steps: {type: integer, minimum: 2, maximum: 100000}
      max_nfev: {type: integer, minimum: 1, maximum: 1000000}
      bounds:
        type: object
        additionalProperties: false
        required: [mu_Pa, alpha, beta_per_s, z]
        properties:
          mu_Pa: {type: array, minItems: 2, maxItems: 2, items: {type: number, exclusiveMinimum: 0}}
          alpha: {type: array, minItems: 2, maxItems: 2,
                  items: {type: number, exclusiveMinimum: 0, maximum: 50}}
          beta_per_s: {type: array, minItems: 2, maxItems: 2,
                       items: {type: number, exclusiveMinimum: 0}}
          z: {type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: -50, maximum: 50}}
      cord:
        type: object
        additionalProperties: false
        required: [initial_G, initial_beta_per_s, initial_alpha]
        properties:
          initial_G:
            type: array
            minItems: 3
            maxItems: 3
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.3334}
            description: each in (0, 1/3) so that their sum stays below 1
          initial_beta_per_s:
            type: array
            minItems: 3
            maxItems: 3
            items: {type: number, exclusiveMinimum: 0}
          initial_alpha: {type: number, exclusiveMinimum: 0, maximum: 50}
      pia:
        type: object
        additionalProperties: false
        required: [initial_alpha]
        properties:
          initial_alpha: {type: number, exclusiveMinimum: 0, maximum: 50}
      virtual:
        type: object
        additionalProperties: false
        required: [seed, noise_fraction, n_points]
        properties:
          seed: {type: integer, minimum: 0}
          noise_fraction: {type: number, minimum: 0, exclusiveMaximum: 0.5}
          n_points: {type: integer, minimum: 2, maximum: 100000}

  impact:
    type: object
    additionalProperties: false
    required: [mesh, readings, pellets, pellet_mass_g, velocity_m_s, velocity_source, fillet_mm,
               pellet_length_mm, prestretch, friction, support_friction, penalty_scale, gap_mm, gravity_m_s2,
               end_time_ms, output_interval_us, field_interval_us, sample_rate_Hz,
               relax_tolerance, relax_max_cycles, energy_tolerance, formulation,
               rate_threshold_per_s, strain_rate_interval_us, max_dt_us]
    properties:
      mesh: {type: string, pattern: "^impact_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
      readings:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [overstress, normalized]}
      pellets:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [name, face_area_mm2]
          properties:
            name: {enum: [I, II, III]}
            face_area_mm2: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 10000}
      pellet_mass_g: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1000}
      velocity_m_s: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 100}
      velocity_source: {enum: [common_average, trial_average, reported]}
      fillet_mm: {type: number, minimum: 0, maximum: 50}
      pellet_length_mm: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1000}
      prestretch: {type: number, minimum: 0, exclusiveMaximum: 0.5}
      friction: {type: number, minimum: 0, maximum: 1}
      support_friction: {type: number, minimum: 0, maximum: 1}
      penalty_scale: {type: number, exclusiveMinimum: 0, maximum: 0.5}
      gap_mm: {type: number, minimum: 0, exclusiveMaximum: 10}
      gravity_m_s2: {type: number, minimum: 0, exclusiveMaximum: 100}
      end_time_ms: {type: number, exclusiveMinimum: 0, maximum: 1000}
      output_interval_us: {type: number, exclusiveMinimum: 0, maximum: 1000000}
      field_interval_us: {type: number, exclusiveMinimum: 0, maximum: 1000000}
      field_output_interval_us: {type: number, minimum: 0, maximum: 1000000}
      sample_rate_Hz: {type: number, exclusiveMinimum: 0, maximum: 10000000}
      relax_tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
      relax_max_cycles: {type: integer, minimum: 1, maximum: 100000000}
      energy_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1}
      formulation: {enum: [full, reduced]}
      rate_threshold_per_s: {type: number, exclusiveMinimum: 0}
      strain_rate_interval_us: {type: number, exclusiveMinimum: 0, maximum: 500000}
      max_dt_us: {type: number, exclusiveMinimum: 0, maximum: 1000}
      subcycle: {type: integer, minimum: 1, maximum: 64}
      end_at: {enum: [end_time, max_deformation, separation]}
      compression_reference: {enum: [nominal, relaxed]}
      rate_measure: {enum: [loading_mean, sampled_max]}
      precision: {enum: [float64, float32]}  # element and law arithmetic (absent: float64)
  figures:
    type: object
    additionalProperties: false
    required: [report]
    properties:
      report:
        type: object
        additionalProperties: false
        required: [title, open_questions]
        properties:
          title: {type: string, minLength: 1}
          open_questions:
            type: object
            minProperties: 1
            additionalProperties: {type: array, minItems: 1, items: {type: string}}

  indentation:
    type: object
    additionalProperties: false
    required: [mesh, readings, final_compression, rates, model, mesh_study, mass_scaling_check]
    properties:
      mesh: {type: string, pattern: "^indentation_h[0-9.]+_t[0-9.]+_(full|half|quarter)$"}
      readings:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [overstress, normalized]}
      final_compression: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.95}
      rates:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [rate_per_s, target_dt_us]
          properties:
            rate_per_s: {type: number, exclusiveMinimum: 0, maximum: 10000}
            target_dt_us:
              oneOf:
                - {type: "null"}
                - {type: number, exclusiveMinimum: 0, maximum: 1000}
      model:
        type: object
        additionalProperties: false
        required: [preload_N, face_area_mm2, fillet_mm, indenter_length_mm, indenter_friction,
                   support_friction, formulation, penalty_scale, mass_scaling, output_step]
        properties:
          preload_N: {type: number, exclusiveMinimum: 0, maximum: 10}
          face_area_mm2: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1000}
          fillet_mm: {type: number, minimum: 0, maximum: 10}
          indenter_length_mm: {type: number, exclusiveMinimum: 0, maximum: 100}
          indenter_friction: {type: number, minimum: 0, maximum: 1}
          support_friction: {type: number, minimum: 0, maximum: 1}
          formulation: {enum: [full, reduced]}
          penalty_scale: {type: number, exclusiveMinimum: 0, maximum: 0.5}
          mass_scaling: {enum: [dynamic, initial]}
          output_step: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      mesh_study:
        type: object
        additionalProperties: false
        required: [meshes, rate_per_s, compressions]
        properties:
          meshes:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string, pattern: "^indentation_h[0-9.]+_t[0-9.]+_(full|half|quarter)$"}
          rate_per_s: {type: number, exclusiveMinimum: 0, maximum: 10000}
          compressions:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.95}
      mass_scaling_check:
        type: object
        additionalProperties: false
        required: [rate_per_s, target_dt_us, checkpoint_compression]
        properties:
          rate_per_s: {type: number, exclusiveMinimum: 0, maximum: 10000}
          target_dt_us: {type: number, exclusiveMinimum: 0, maximum: 1000}
          checkpoint_compression: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.95}
  gap:
    type: object
    additionalProperties: false
    required: [enabled, example, candidates, cases, library, nuisance, diagnosis, virtual,
               paper, discrimination, blind]
    properties:
      enabled: {type: boolean}
      example:
        type: object
        additionalProperties: false
        required: [enabled, experiment_dir, truth, library]
        properties:
          enabled: {type: boolean}
          experiment_dir: {type: string}
          truth: {type: string}
          library: {type: string}
      candidates:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [rate_extension, cord_damage, pia_failure, fluid_flow]}
      cases:
        type: object
        additionalProperties: false
        required: [impact_pellets, indentation_rates_per_s]
        properties:
          impact_pellets:
            type: array
            uniqueItems: true
            items: {enum: [I, II, III]}
          indentation_rates_per_s:
            type: array
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0, maximum: 10000}
      library:
        type: object
        additionalProperties: false
        required: [impact_mesh, indentation_mesh, n_runs, n_baseline, n_validation, seed,
                   smoothing, anisotropic, grid_step_ms, impact_window_ms, compression_step,
                   final_compression, indentation_rates, artifact]
        properties:
          artifact: {type: string, pattern: "^[a-z0-9_]+$"}
          impact_mesh: {type: string, pattern: "^impact_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
          indentation_mesh: {type: string, pattern: "^indentation_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
          n_runs: {type: integer, minimum: 0, maximum: 10000}
          n_runs_by_effect:
            type: object
            additionalProperties: {type: integer, minimum: 0, maximum: 10000}
          refinement:
            type: object
            additionalProperties: false
            properties:
              impact_mesh: {type: string, pattern: "^impact_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
              indentation_mesh: {type: string, pattern: "^indentation_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
          n_baseline: {type: integer, minimum: 1, maximum: 10000}
          n_validation: {type: integer, minimum: 0, maximum: 1000}
          seed: {type: integer, minimum: 0}
          smoothing: {type: number, minimum: 0, maximum: 1}
          anisotropic: {type: boolean}
          grid_step_ms: {type: number, exclusiveMinimum: 0, maximum: 1}
          impact_window_ms: {type: number, exclusiveMinimum: 0, maximum: 1000}
          compression_step: {type: number, exclusiveMinimum: 0, maximum: 0.1}
          final_compression: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.95}
          indentation_rates:
            type: array
            items:
              type: object
              additionalProperties: false
              required: [rate_per_s, target_dt_us]
              properties:
                rate_per_s: {type: number, exclusiveMinimum: 0, maximum: 10000}
                target_dt_us: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1000}
      nuisance:
        type: object
        additionalProperties: false
        required: [friction, velocity_m_s, cord_scale]
        properties:
          friction: {$ref: "#/$defs/gap_range"}
          velocity_m_s: {$ref: "#/$defs/gap_range"}
          cord_scale: {$ref: "#/$defs/gap_range"}
      diagnosis:
        type: object
        additionalProperties: false
        required: [calibration, pairs, timing_offset_max_ms, split_compression, gap_threshold,
                   bic_margin, residual_fraction, max_rel_se, n_starts, seed]
        properties:
          calibration:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string, pattern: "^(impact_(I|II|III)|indentation_r[0-9.]+)$"}
          pairs: {type: boolean}
          timing_offset_max_ms: {type: number, minimum: 0, maximum: 5}
          split_compression: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          gap_threshold: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          noise_multiple: {type: number, minimum: 0, maximum: 10}
          bic_margin: {type: number, minimum: 0}
          residual_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
          emulator_margin: {type: number, minimum: 0, maximum: 10}
          pair_margin: {type: number, minimum: 0}
          gap_decision: {enum: [pooled, per_channel]}
          name_probability: {type: number, exclusiveMinimum: 0.5, exclusiveMaximum: 1}
          evidence_temperature: {type: number, minimum: 1, maximum: 100}
          specimen_extrapolation: {type: number, minimum: 0, maximum: 1}
          velocity_sd_m_s: {type: number, exclusiveMinimum: 0, maximum: 1}
          max_rel_se: {type: number, exclusiveMinimum: 0, maximum: 1}
          n_starts: {type: integer, minimum: 1, maximum: 100}
          seed: {type: integer, minimum: 0}
          discretisation_amplitude:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, minimum: 0, maximum: 10}
      virtual:
        type: object
        additionalProperties: false
        required: [impact_mesh, indentation_mesh, n_trials, velocity_sd_m_s, scale_sd,
                   noise_displacement_mm, noise_force_N, timing_offset_sd_ms, sample_rate_Hz,
                   noise_correlation_ms, quantum_mm, clip_specimens, oracle,
                   velocity_measurement_sd_m_s]
        properties:
          impact_mesh: {type: string, pattern: "^impact_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
          indentation_mesh: {type: string, pattern: "^indentation_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
          n_trials: {type: integer, minimum: 1, maximum: 50}
          velocity_sd_m_s: {type: number, minimum: 0, maximum: 2}
          scale_sd: {type: number, minimum: 0, maximum: 0.2}
          noise_displacement_mm: {type: number, minimum: 0, maximum: 1}
          noise_force_N: {type: number, minimum: 0, maximum: 1}
          timing_offset_sd_ms: {type: number, minimum: 0, maximum: 2}
          sample_rate_Hz: {type: number, minimum: 100, maximum: 1000000}
          noise_correlation_ms: {type: number, minimum: 0, exclusiveMaximum: 10}
          quantum_mm: {type: number, minimum: 0, exclusiveMaximum: 1}
          clip_specimens: {type: boolean}
          oracle: {type: boolean}
          velocity_measurement_sd_m_s: {type: [number, "null"], minimum: 0, maximum: 1}
      paper:
        type: object
        additionalProperties: false
        required: [n_search, ratio_tolerance, force_tolerance]
        properties:
          n_search: {type: integer, minimum: 1, maximum: 100000}
          ratio_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1}
          force_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1}
      discrimination:
        type: object
        additionalProperties: false
        required: [noise_rel, n_draws, seed, required]
        properties:
          noise_rel: {type: number, exclusiveMinimum: 0, maximum: 0.5}
          n_draws: {type: integer, minimum: 1, maximum: 1000}
          seed: {type: integer, minimum: 0}
          required: {type: number, exclusiveMinimum: 0, maximum: 1}
      blind:
        type: object
        additionalProperties: false
        required: [cases, threshold_sweep]
        properties:
          threshold_sweep:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          cases:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [name, seed, effects]
              properties:
                name: {type: string, pattern: "^[A-Za-z0-9_]+$"}
                seed: {type: integer, minimum: 0}
                effects: {$ref: "#/$defs/gap_effect_values"}
  studies:
    type: object
    additionalProperties: false
    required: [mesh_convergence, velocity, pia]
    properties:
      mesh_convergence:
        type: object
        additionalProperties: false
        required: [meshes, pellets, safety_factor, asymptotic_tolerance]
        properties:
          meshes:
            type: array
            minItems: 3
            maxItems: 3
            uniqueItems: true
            items: {type: string, pattern: "^impact_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
            description: three impact meshes, fine to coarse
          pellets:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string}
            description: the impact pellets whose runs the three meshes repeat
          safety_factor: {type: number, minimum: 1, maximum: 3}
          asymptotic_tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          impact: {$ref: "#/$defs/study_impact"}
      velocity:
        type: object
        additionalProperties: false
        required: [levels]
        properties:
          levels:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [min, average, max]}
          impact: {$ref: "#/$defs/study_impact"}
      pia:
        type: object
        additionalProperties: false
        required: [meshes, linear_material]
        properties:
          meshes:
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: string, pattern: "^impact_h[0-9.]+_t[0-9.]+_(quarter|half|full)$"}
          linear_material: {enum: [pia_linear]}
          impact: {$ref: "#/$defs/study_impact"}
