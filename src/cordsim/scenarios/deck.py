"""A runnable LS-DYNA deck of the impact validation case (:mod:`cordsim.scenarios.impact`).

Units: mm, ms, kg, kN, GPa (:data:`cordsim.mesh.lsdyna.UNITS_LINE`; 1 m/s = 1 mm/ms). The deck
holds the mesh, parts and materials (:func:`cordsim.mesh.lsdyna.keyword_lines`: ELFORM 2,
MAT_077_O with the cord's Prony cards) and the case as the project runs it:

* symmetry planes as ``*BOUNDARY_SPC_SET`` (the normal displacement), and the end node on the
  axis held in y (and x without a mid-sagittal plane) against the rigid-body modes;
* the pre-stretch as ``*BOUNDARY_PRESCRIBED_MOTION_SET`` of each end plane, ramped in dynamic
  relaxation (``*CONTROL_DYNAMIC_RELAXATION``; its curve ``SIDR = 1``) and held in the transient
  (a second card, curve ``SIDR = 0``): the project's relaxed equilibrium, reached LS-DYNA's way;
* the support as a fixed ``*RIGIDWALL_PLANAR`` (friction ``support_friction``) at the homogeneous
  stretch's estimate of the stretched specimen's lowest point, y_min / sqrt(1 + prestretch);
* the pellet as a rigid shell disc of its face (``*MAT_RIGID``, free along y only), the model's
  share of its mass through the density, ``gap`` above the same estimate of the top, in
  ``*CONTACT_AUTOMATIC_NODES_TO_SURFACE`` (penalty, static and dynamic friction ``friction``)
  with the ``outer`` nodes, and its speed as ``*INITIAL_VELOCITY_GENERATION`` with PHASE 0
  (applied after the relaxation, which would otherwise damp it);
* ``*CONTROL_TERMINATION`` at ``end_time``, ``*CONTROL_TIMESTEP`` (TSSFAC 0.9, the step capped
  at ``max_dt`` by a curve), d3plot at ``field_interval``, glstat and rcforc at
  ``output_interval``.

Not carried over: the face fillet (the disc is flat), gravity, the project's penalty scale and
relaxation tolerance (LS-DYNA's own contact stiffness and DR criterion are used).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from cordsim.io import atomic_path
from cordsim.mesh.lsdyna import LENGTH, UNITS_LINE, fields, keyword_lines, node_set_ids, rows
from cordsim.mesh.model import Mesh
from cordsim.scenarios.common import SYMMETRY_PLANES, model_fraction
from cordsim.scenarios.impact_model import axis_end_node
from cordsim.scenarios.impact_settings import (ImpactSettings, Pellet, pellet_from_config,
                                               settings_from_config)

TIME = 1e3  # s -> ms
#: pseudo time over which the dynamic relaxation ramps the pre-stretch in, ms
RELAX_RAMP_MS = 2.0
#: the pellet disc: quads per side of its mapped square, shell thickness (mm)
DISC_DIVISIONS, SHELL_THICKNESS_MM = 8, 0.01
#: curve IDs: pre-stretch in relaxation, pre-stretch held in the transient, the step cap
RELAX_CURVE, HOLD_CURVE, DT_CURVE = 1, 2, 3


@dataclass(frozen=True)
class ImpactCase:
    """One pellet's impact run (SI), as :func:`cordsim.scenarios.impact.run_impact` takes it."""

    pellet: Pellet
    settings: ImpactSettings

    @classmethod
    def from_config(cls, section: Mapping[str, Any], pellet: str) -> ImpactCase:
        """The case of pellet ``pellet`` from an ``impact:`` section; a validation run's own
        section (:func:`cordsim.plan.impact.plan`) carries that pellet's speed."""
        return cls(pellet_from_config(section, pellet), settings_from_config(section))


def write_deck(mesh: Mesh, materials: Mapping[str, Mapping[str, Any]], case_settings: ImpactCase,
               path: str | os.PathLike) -> None:
    """Write the whole impact deck of ``mesh`` (an impact mesh: ``end``, ``outer`` and its
    symmetry node sets) with ``materials`` (part name -> the config's material mapping)."""
    lines = ["*KEYWORD", "*TITLE",
             f"cordsim impact, pellet {case_settings.pellet.name}, {mesh.meta.get('case', '')}",
             UNITS_LINE, *keyword_lines(mesh, materials), *case_lines(mesh, case_settings), "*END"]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n")


def case_lines(mesh: Mesh, case: ImpactCase) -> list[str]:
    """The cards after the mesh: controls, database, boundary conditions, pellet and support."""
    pellet, s = case.pellet, case.settings
    if s.support_compliance > 0.0:
        raise ValueError(f"impact support_compliance = {s.support_compliance * 1e3:g} mm/N: the "
                         "deck writes the rigid support (*RIGIDWALL_PLANAR) only; allowed: 0")
    sets = node_set_ids(mesh)
    next_sid = max(sets.values(), default=0) + 1
    shrink = (1.0 + s.prestretch) ** -0.5
    outer_y = mesh.nodes[mesh.node_sets["outer"], 1] * LENGTH
    end_ms = s.end_time * TIME
    lines = [
        "*CONTROL_TERMINATION", "$ ENDTIM", fields(end_ms),
        "*CONTROL_TIMESTEP", "$ DTINIT,TSSFAC,ISDO,TSLIMT,DT2MS,LCTM",
        fields(0.0, 0.9, 0, 0.0, 0.0, DT_CURVE),
        "*CONTROL_DYNAMIC_RELAXATION", "$ NRCYCK,DRTOL,DRFCTR,DRTERM,TSSFDR,IRELAL,EDTTL,IDRFLG",
        fields(250, 1e-3, 0.995, 1e6, 0.0, 0, 0.0, 1),
        "*DATABASE_BINARY_D3PLOT", "$ DT", fields(s.field_interval * TIME),
        "*DATABASE_GLSTAT", "$ DT", fields(s.output_interval * TIME),
        "*DATABASE_RCFORC", "$ DT", fields(s.output_interval * TIME),
        *_curve(RELAX_CURVE, 1, [(0.0, 0.0), (RELAX_RAMP_MS, 1.0), (1e6, 1.0)]),
        *_curve(HOLD_CURVE, 0, [(0.0, 1.0), (10 * end_ms, 1.0)]),
        *_curve(DT_CURVE, 0, [(0.0, s.max_dt * TIME), (10 * end_ms, s.max_dt * TIME)]),
    ]
    for name, axis in SYMMETRY_PLANES[mesh.meta["symmetry"]][1]:
        lines += ["*BOUNDARY_SPC_SET", "$ NSID,CID,DOFX,DOFY,DOFZ,DOFRX,DOFRY,DOFRZ",
                  fields(sets[name], 0, *(int(a == axis) for a in range(3)), 0, 0, 0)]
    pinned = (1,) if "symmetry_x" in mesh.node_sets else (0, 1)
    lines += ["*BOUNDARY_SPC_NODE", "$ NID,CID,DOFX,DOFY,DOFZ,DOFRX,DOFRY,DOFRZ",
              fields(axis_end_node(mesh) + 1, 0, *(int(a in pinned) for a in range(3)), 0, 0, 0)]
    end = mesh.node_sets["end"]
    for side in (1.0, -1.0):  # each end plane moves as a whole (full models have two)
        nodes = end[np.sign(mesh.nodes[end, 2]) == side]
        if not nodes.size:
            continue
        u = s.prestretch * float(mesh.nodes[nodes, 2].mean()) * LENGTH
        lines += ["*SET_NODE_LIST_TITLE", f"end_{'plus' if side > 0 else 'minus'}_z",
                  fields(next_sid), *rows(nodes + 1, 8)]
        for curve in (RELAX_CURVE, HOLD_CURVE):
            lines += ["*BOUNDARY_PRESCRIBED_MOTION_SET", "$ NSID,DOF,VAD,LCID,SF",
                      fields(next_sid, 3, 2, curve, u)]
        next_sid += 1
    lines += ["*RIGIDWALL_PLANAR", "$ NSID,NSIDEX,BOXID,OFFSET", fields(sets["outer"], 0, 0, 0.0),
              "$ XT,YT,ZT,XH,YH,ZH,FRIC", fields(0.0, shrink * float(outer_y.min()), 0.0,
                                                 0.0, shrink * float(outer_y.min()) + 1.0, 0.0,
                                                 s.support_friction)]
    face_y = shrink * float(outer_y.max()) + s.gap * LENGTH
    lines += pellet_lines(mesh, pellet, face_y, len(mesh.part_names) + 1, next_sid,
                          sets["outer"], s.friction)
    return lines


def pellet_lines(mesh: Mesh, pellet: Pellet, face_y: float, pid: int, sid: int,
                 outer_sid: int, friction: float) -> list[str]:
    """The pellet: part ``pid`` of rigid shells on its face (y = ``face_y`` mm) over the
    quadrants the mesh models, its node set ``sid``, the contact with the ``outer`` nodes and its
    initial velocity."""
    xy, quads = pellet_disc(mesh, pellet.radius * LENGTH)
    t = SHELL_THICKNESS_MM
    a, b = xy[quads[:, 2]] - xy[quads[:, 0]], xy[quads[:, 3]] - xy[quads[:, 1]]
    area = 0.5 * float(np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum())
    density = pellet.mass * model_fraction(mesh) / (area * t)  # kg/mm^3
    n0 = mesh.nodes.shape[0] + 1  # pellet node IDs follow the mesh's
    e0 = mesh.hexes.shape[0] + 1
    lines = ["*PART", "pellet", "$ PID,SECID,MID", fields(pid, pid, pid),
             "*SECTION_SHELL", "$ SECID,ELFORM,SHRF,NIP", fields(pid, 2, 1.0, 2),
             "$ T1,T2,T3,T4", fields(t, t, t, t),
             "*MAT_RIGID", "$ pellet: along y only (CON1 6: x, z held; CON2 7: no rotation)",
             "$ MID,RO,E,PR", fields(pid, density, 210.0, 0.3),
             "$ CMO,CON1,CON2", fields(1.0, 6, 7), "$ LCO", fields(0.0),
             "*NODE"]
    lines += [f"{n0 + i:8d}{x:16.9e}{face_y + 0.5 * t:16.9e}{z:16.9e}"
              for i, (x, z) in enumerate(xy)]
    lines += ["*ELEMENT_SHELL", "$ EID,PID,N1,N2,N3,N4"]
    # corners (i, j), (i+1, j), (i+1, j+1), (i, j+1): along x, then z, so the normal x cross z
    # is -y, towards the cord (the automatic contact looks at both sides all the same)
    lines += [fields(e0 + i, pid, *(n0 + q)) for i, q in enumerate(quads)]
    lines += ["*SET_NODE_LIST_TITLE", "pellet", fields(sid), *rows(np.arange(len(xy)) + n0, 8)]
    lines += ["*CONTACT_AUTOMATIC_NODES_TO_SURFACE", "$ SSID,MSID,SSTYP,MSTYP",
              fields(outer_sid, pid, 4, 3), "$ FS,FD", fields(friction, friction),
              "$ SFS,SFM", fields(1.0, 1.0),
              "*INITIAL_VELOCITY_GENERATION", "$ ID,STYP,OMEGA,VX,VY,VZ",
              fields(pid, 2, 0.0, 0.0, -pellet.velocity, 0.0),  # m/s = mm/ms
              "$ XC,YC,ZC,NX,NY,NZ,PHASE", fields(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0)]
    return lines


def pellet_disc(mesh: Mesh, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """(x, z) nodes and quads of a disc of ``radius`` centred on x = z = 0, over the quadrants
    the mesh models (x >= 0 with a ``symmetry_x`` plane, z >= 0 with ``symmetry_z``): a square
    grid mapped onto the disc by (u sqrt(1 - v^2 / 2), v sqrt(1 - u^2 / 2))."""
    n = DISC_DIVISIONS
    u = np.linspace(0.0 if "symmetry_x" in mesh.node_sets else -1.0, 1.0, n + 1)
    v = np.linspace(0.0 if "symmetry_z" in mesh.node_sets else -1.0, 1.0, n + 1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    xz = radius * np.stack([uu * np.sqrt(1 - vv**2 / 2), vv * np.sqrt(1 - uu**2 / 2)], -1)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    k = (i * (n + 1) + j).ravel()
    quads = np.stack([k, k + n + 1, k + n + 2, k + 1], axis=1)
    return xz.reshape(-1, 2), quads


def _curve(lcid: int, sidr: int, points: list[tuple[float, float]]) -> list[str]:
    return ["*DEFINE_CURVE", "$ LCID,SIDR", fields(lcid, sidr), "$ A1,O1",
            *(fields(a, o) for a, o in points)]
