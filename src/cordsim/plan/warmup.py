"""Compile the cached Numba kernels once, before the workflow fans out.

Numba compiles per argument *type*, not value, so representative materials (the laws and
wrappers the study uses, with any values) fill the on-disk cache for every later job: the
single-element driver and one cycle of each element formulation per law and working precision
(the element kernels are cached per law since they dispatch on the parameter type,
cordsim.materials.dispatch, and per precision since float32 has kernels of its own,
cordsim.precision; ~15 s each to compile, which every simulation job paid before). The values
below are deliberately not read from the configuration: the warm-up must not rerun when a
material value changes.
"""

from __future__ import annotations

from cordsim.materials import build
from cordsim.materials.uniaxial import uniaxial_response
from cordsim.precision import PRECISIONS
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.engine import Engine
from cordsim.solver.model import PartSpec

_REPRESENTATIVE = {
    "qlv_ogden": {
        "model": "ogden", "mu_Pa": 200.0, "alpha": 7.0, "nu": 0.499, "density_kg_m3": 1000.0,
        "bulk_form": "paper",
        "viscoelastic": {"reading": "overstress", "prony": [{"G": 0.3, "beta_per_s": 10.0}]},
    },
    "ogden": {
        "model": "ogden", "mu_Pa": 4e4, "alpha": 12.0, "nu": 0.49, "density_kg_m3": 1000.0,
        "bulk_form": "paper",
    },
    "linear_elastic": {"model": "linear_elastic", "E_Pa": 1e6, "nu": 0.3, "density_kg_m3": 1e3},
}


def compile_kernels() -> list[str]:
    """Run each representative material through the single-element response and one cycle of
    a one-element model per formulation and precision; return their names."""
    mesh = box_mesh((1e-3, 1e-3, 1e-3), (1, 1, 1))
    for spec in _REPRESENTATIVE.values():
        material = build(spec)
        uniaxial_response(material, strain_rate_per_s=1.0, final_strain=-0.1, n_steps=4)
        for formulation in ("full", "reduced"):
            for precision in PRECISIONS:
                Engine(mesh, {"box": PartSpec(material, formulation, precision=precision)}).cycle()
    return list(_REPRESENTATIVE)
