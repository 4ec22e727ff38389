"""The impact case's model (:mod:`cordsim.scenarios.impact`): the specimen's engine from a mesh
and the ``materials:`` specs, pre-stretched and relaxed, and the pellet and support put on it.

* :func:`prestretched_engine`: engine, symmetry planes, end motion; the nodes start on the
  homogeneous stretch x' = (x / sqrt(l), y / sqrt(l), l z) (the incompressible uniaxial guess) so
  the relaxation only removes the cord-pia Poisson mismatch instead of ringing the slow axial
  mode (~50 ms period on the 70 mm quarter model: ~10^5 cycles). One end node on the axis has
  its y (and, without a mid-sagittal plane, x) held to remove the rigid-body modes the prescribed
  z motion leaves; by symmetry its reaction is zero.
* :func:`relaxed_state`: the relaxed positions as a dataset, which every run with the same
  :func:`cordsim.scenarios.impact_settings.relax_key` can start from.
* :func:`add_pellet_and_support`: the pellet (a free body guided along y, the model's share of
  the 7 g, gravity along -y) and the support, each in penalty contact with the ``outer`` nodes.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from cordsim.mesh.spec import MeshSpec
from cordsim.scenarios.common import build_parts, model_fraction, symmetry_bcs
from cordsim.scenarios.impact_settings import ImpactSettings, Pellet, check, relax_key
from cordsim.solver.contact import ContactPair
from cordsim.solver.engine import Engine
from cordsim.solver.model import NodalBC
from cordsim.solver.relax import RelaxResult, relax, restore
from cordsim.solver.rigid import FlatCylinder, FreeBody, MountedBody, Plane, PrescribedBody


def axis_end_node(mesh) -> int:
    """The ``end`` node closest to the cord axis (x = y = 0) on the z > 0 end."""
    end = mesh.node_sets["end"]
    end = end[mesh.nodes[end, 2] > 0]
    return int(end[np.argmin(np.hypot(mesh.nodes[end, 0], mesh.nodes[end, 1]))])


def relaxed_state(mesh, materials: Mapping[str, Mapping[str, Any]],
                  settings: ImpactSettings) -> xr.Dataset:
    """Pre-stretch and relax (:func:`prestretched_engine`); the state every run with its
    :func:`relax_key` can start from: the nodal positions, how the relaxation ended, its cost."""
    wall0 = time.perf_counter()
    eng, result = prestretched_engine(mesh, materials, settings)
    name = MeshSpec.from_meta(mesh.meta).name
    return xr.Dataset({"x": (("node", "component"), eng.x.copy(), {
        "units": "m", "long_name": "nodal positions of the relaxed pre-stretched specimen"})},
        attrs={"relax_key": relax_key(name, materials, settings),
               "mesh_name": name, "relax_cycles": result.cycles,
               "relax_residual": result.residual, "relax_pseudo_time_s": result.pseudo_time,
               "relax_wall_time_s": time.perf_counter() - wall0})


def prestretched_engine(mesh, materials: Mapping[str, Mapping[str, Any]],
                        settings: ImpactSettings, relaxed: xr.Dataset | None = None
                        ) -> tuple[Engine, RelaxResult]:
    """Engine of ``mesh`` with the ``materials:`` config spec of each part, stretched by
    ``settings.prestretch`` and relaxed; returned at rest with the end motion held (t = 0,
    energies counted from here). ``relaxed`` (:func:`relaxed_state` of the same key): start
    from its positions instead of relaxing again (:func:`cordsim.solver.relax.restore`: the
    same engine bit for bit; without a pre-stretch there is nothing to restore)."""
    lam = 1.0 + settings.prestretch
    sets = mesh.node_sets
    end = sets["end"]
    bcs = []
    for side in (1.0, -1.0):  # each end plane moves as a whole (full models have two)
        nodes = end[np.sign(mesh.nodes[end, 2]) == side]
        if nodes.size:
            u = settings.prestretch * float(mesh.nodes[nodes, 2].mean())
            bcs.append(NodalBC(nodes, (2,), "displacement", lambda t, u=u: u))
    bcs += symmetry_bcs(mesh)
    pinned = (1,) if "symmetry_x" in sets else (0, 1)
    bcs.append(NodalBC(np.array([axis_end_node(mesh)]), pinned))
    eng = Engine(mesh, build_parts(mesh, materials, settings.formulation,
                                   precision=settings.precision), bcs=bcs,
                 max_dt=settings.max_dt, subcycle=settings.subcycle)
    if settings.prestretch == 0.0:  # stress-free reference: nothing to relax
        return eng, RelaxResult(0, 0.0, 0.0)
    if relaxed is not None:
        key = relax_key(MeshSpec.from_meta(mesh.meta).name, materials, settings)
        check("relaxed state (relax_key)", relaxed.attrs["relax_key"],
              relaxed.attrs["relax_key"] == key,
              f"{key}, a state relaxed with this mesh, these materials and pre-stretch settings")
        restore(eng, relaxed.x.values)
        a = relaxed.attrs
        return eng, RelaxResult(int(a["relax_cycles"]), float(a["relax_residual"]),
                                float(a["relax_pseudo_time_s"]))
    eng.x[:] = mesh.nodes * np.array([lam**-0.5, lam**-0.5, lam])
    result = relax(eng, hold_time=eng.dt_half, tolerance=settings.relax_tolerance,
                   max_cycles=settings.relax_max_cycles)
    return eng, result


def axial_force(eng: Engine, mesh) -> float:
    """Axial (z) force the specimen carries through its z > 0 end, N (this model's share)."""
    end = mesh.node_sets["end"]
    end = end[mesh.nodes[end, 2] > 0]
    return float(eng.f_int[end, 2].sum())


def add_pellet_and_support(eng: Engine, mesh, pellet: Pellet, settings: ImpactSettings
                           ) -> tuple[FreeBody, PrescribedBody | MountedBody]:
    """Put the support (rigid, or on a compliant mount) under the relaxed specimen and the pellet
    ``settings.gap`` above it, both in contact with the ``outer`` nodes (pellet first: pair 0,
    body 0)."""
    outer = mesh.node_sets["outer"]
    y = eng.x[outer, 1]
    surface = FlatCylinder.from_face_area(pellet.face_area, pellet.length, pellet.fillet)
    share = model_fraction(mesh)
    body = FreeBody(surface, (0.0, float(y.max()) + settings.gap, 0.0), pellet.mass * share,
                    velocity=(0.0, -pellet.velocity, 0.0), gravity=(0.0, -settings.gravity, 0.0),
                    free=(False, True, False))
    base = (0.0, float(y.min()), 0.0)
    if settings.support_compliance > 0.0:  # this model's share of the whole support's mount
        support = MountedBody(Plane((0.0, 1.0, 0.0)), base,
                              share / settings.support_compliance, settings.support_relaxation)
    else:
        support = PrescribedBody(Plane((0.0, 1.0, 0.0)), base, lambda t: np.zeros(3))
    eng.bodies[:] = [body, support]
    eng.contacts[:] = [ContactPair(body, outer, settings.friction, settings.penalty_scale),
                       ContactPair(support, outer, settings.support_friction,
                                   settings.penalty_scale)]
    return body, support
