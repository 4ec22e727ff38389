# Example scenario for `cordsim run` (runs in a few seconds): a 4 x 4 x 8 mm block of the
# paper's cord material (Table 1: Ogden mu = 209 Pa, alpha = 7.52, nu = 0.499, three-term QLV),
# its bottom face held, its top face pushed down at 0.1 m/s for 8 ms (10% compression).
#   cordsim run examples/box_compression.yaml   # -> results/examples/box_compression.nc
# Units are in the key names (_mm, _ms, _m_s, _Pa, _per_s); examples/README.md lists the keys.
mesh:
  box: {size_mm: [4, 4, 8], divisions: [4, 4, 8]}   # node sets xmin, xmax, ..., zmax
parts:
  box:
    formulation: full
    material:
      model: ogden
      mu_Pa: 209.0
      alpha: 7.52
      nu: 0.499
      density_kg_m3: 1040.0
      viscoelastic:
        reading: overstress
        prony:
          - {G: 0.033, beta_per_s: 2.0}
          - {G: 0.296, beta_per_s: 13.0}
          - {G: 0.406, beta_per_s: 406.0}
bcs:
  - {node_set: zmin, components: [0, 1, 2], kind: fixed}
  - {node_set: zmax, components: [2], kind: velocity, value_m_s: -0.1}
run: {end_time_ms: 8.0, output_interval_ms: 0.1, field_times_ms: [4.0, 8.0]}
output: results/examples/box_compression.nc
