"""What both validation cases build the same way from a mesh and the configuration.

* :func:`build_parts`: one :class:`~cordsim.solver.model.PartSpec` per mesh part, its material
  from the ``materials:`` mapping of the same name (so a mesh without pia needs no pia material);
* :func:`symmetry_bcs`: the symmetry planes the mesh's ``meta["symmetry"]`` implies (quarter:
  x = 0 and z = 0; half: x = 0; full: none);
* :func:`model_fraction` / :func:`full_model_factor`: the share of the specimen the mesh holds,
  so forces, masses and energies are reported for the whole specimen (4 x a quarter);
* :func:`y_extent`: lowest and highest y of the outer surface nodes, where the support and the
  impactor start (not the nominal semi-axis: area-preserving meshes push boundary nodes out by
  the chord sag, so a surface placed at the semi-axis would start inside the mesh);
* :func:`fixed_support`: the rigid plane the specimen rests on, touching its lowest node;
* :func:`sorted_keys`: a run's planned values with every mapping in key order, so the workflow
  sees the same params whatever order a config overlay leaves the keys in.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from cordsim.materials import build
from cordsim.solver.model import NodalBC, PartSpec, symmetry
from cordsim.solver.rigid import Plane, PrescribedBody

#: symmetry name (mesh meta) -> (share of the specimen, symmetry node set and its normal axis)
SYMMETRY_PLANES: dict[str, tuple[float, tuple[tuple[str, int], ...]]] = {
    "full": (1.0, ()),
    "half": (0.5, (("symmetry_x", 0),)),
    "quarter": (0.25, (("symmetry_x", 0), ("symmetry_z", 2))),
}


def _symmetry(mesh) -> str:
    name = mesh.meta.get("symmetry")
    if name not in SYMMETRY_PLANES:
        raise ValueError(f"mesh meta symmetry = {name!r}; allowed: {sorted(SYMMETRY_PLANES)}")
    return name


def build_parts(mesh, materials: Mapping[str, Mapping[str, Any]], formulation: str = "full",
                hourglass_coefficient: float = 0.1, precision: str = "float64"
                ) -> dict[str, PartSpec]:
    """Part name -> PartSpec for every part of ``mesh``; ``materials[part]`` is the config spec;
    every part in the working ``precision``."""
    missing = [p for p in mesh.part_names if p not in materials]
    if missing:
        raise ValueError(f"materials has no entry for mesh part(s) {missing}; "
                         f"given: {sorted(materials)}")
    return {p: PartSpec(build(materials[p], f"materials.{p}"), formulation, hourglass_coefficient,
                        precision) for p in mesh.part_names}


def symmetry_bcs(mesh) -> list[NodalBC]:
    """Zero normal velocity on each symmetry plane of ``mesh`` (from ``meta["symmetry"]``)."""
    planes = SYMMETRY_PLANES[_symmetry(mesh)][1]
    return [symmetry(mesh.node_sets[name], axis) for name, axis in planes]


def model_fraction(mesh) -> float:
    """Share of the specimen the mesh holds: 1 (full), 0.5 (half), 0.25 (quarter)."""
    return SYMMETRY_PLANES[_symmetry(mesh)][0]


def full_model_factor(mesh) -> float:
    """Factor from this model's forces to the whole specimen's (4 for a quarter model)."""
    return 1.0 / model_fraction(mesh)


def y_extent(mesh) -> tuple[float, float]:
    """(lowest, highest) y of the ``outer`` node set, m."""
    y = mesh.nodes[mesh.node_sets["outer"], 1]
    return float(y.min()), float(y.max())


def fixed_support(mesh) -> PrescribedBody:
    """Rigid plane y <= y_min under the specimen, touching its lowest outer node."""
    return PrescribedBody(Plane((0.0, 1.0, 0.0)), (0.0, y_extent(mesh)[0], 0.0),
                          lambda t: np.zeros(3))


def sorted_keys(value: Any) -> Any:
    """``value`` with every mapping inside it rebuilt in sorted key order: Snakemake compares
    params in key order, and a config overlay reorders the keys it touches, so an unsorted run
    spec would rerun after an overlay that changes none of its values."""
    if isinstance(value, Mapping):
        return {k: sorted_keys(value[k]) for k in sorted(value)}
    if isinstance(value, (list, tuple)):
        return [sorted_keys(v) for v in value]
    return value
