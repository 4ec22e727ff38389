"""Export a mesh with its materials as an LS-DYNA keyword deck (beyond the paper).

So a user can run the reproduced model in LS-DYNA or graft the cord into a human body model: one
``*PART`` per mesh part, ``*SECTION_SOLID`` ELFORM 2 (fully integrated selective-reduced, as in the
paper), ``*MAT_OGDEN_RUBBER`` (MAT_077_O; one Ogden term, Prony cards for QLV) or ``*MAT_ELASTIC``,
``*NODE``, ``*ELEMENT_SOLID`` and the node / segment sets. Units: mm, ms, kg (force kN, stress
GPa, density kg/mm^3), the usual human-body-model system; stated in the deck header. The cards
come from :func:`keyword_lines`; :func:`cordsim.scenarios.deck.write_deck` adds the impact case
(pellet, support, contact, boundary conditions, pre-stretch, controls) for a runnable deck.

Material mappings are the config's ``materials:`` entries (``mu_Pa, alpha, nu, density_kg_m3,
viscoelastic: {reading, prony: [{G, beta_per_s}]}`` or ``E_Pa, nu, density_kg_m3``). MAT_077_O
takes the Prony moduli G_i in stress units and adds the viscous stress to the hyperelastic one, so
the normalised coefficients g_i become G_i = g_i mu0. The ``overstress`` reading is then the deck
as is; the ``normalized`` reading lowers the Ogden mu to (1 - sum g_i) mu and adjusts PR so the
bulk modulus K is unchanged. K and mu0 are the Ogden record's (``small_strain_moduli`` of the
validated material, :mod:`cordsim.materials.law`: mu0 = mu alpha / 2, K = 2 mu0 (1 + nu) /
(3 (1 - 2 nu))), those the solver's start-up wave speed is made of. LS-DYNA's viscous term acts
on the Green strain rate and its bulk energy is K (J - 1 - ln J): the deck is the same model to
first order in strain, not bit for bit the paper's Eq. 1-5.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from cordsim.io import atomic_path
from cordsim.materials.params import LAWS, validate
from cordsim.mesh.model import Mesh
from cordsim.units import si_mapping

# SI -> deck units (mm, ms, kg): length 1e3, time 1e3, stress Pa -> GPa 1e-9, kg/m^3 -> kg/mm^3 1e-9
LENGTH, PER_TIME, STRESS, DENSITY = 1e3, 1e-3, 1e-9, 1e-9
UNITS_LINE = "$ units: length mm, time ms, mass kg, force kN, stress GPa, density kg/mm^3"
_OGDEN_KEYS = {"mu_Pa", "alpha", "nu", "density_kg_m3"}
_ELASTIC_KEYS = {"E_Pa", "nu", "density_kg_m3"}
_IGNORED_KEYS = {"model", "bulk_form", "viscoelastic"}  # bulk_form: the deck uses LS-DYNA's own


def write_keyword(mesh: Mesh, materials: Mapping[str, Mapping[str, Any]], path: str | os.PathLike) -> None:
    """Write ``mesh`` with ``materials`` (part name -> material mapping) as a keyword deck."""
    lines = ["*KEYWORD", "*TITLE", f"cordsim {mesh.meta.get('case', 'mesh')} mesh", UNITS_LINE,
             *keyword_lines(mesh, materials), "*END"]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n")


def keyword_lines(mesh: Mesh, materials: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """The mesh's cards: parts (PID = part index + 1), sections, materials, nodes, elements and
    the node / segment sets (:func:`node_set_ids`)."""
    missing = [p for p in mesh.part_names if p not in materials]
    if missing:
        raise ValueError(f"write_keyword: materials has no entry for parts {missing}; "
                         f"needed: {list(mesh.part_names)}")
    lines = []
    for pid, name in enumerate(mesh.part_names, start=1):
        lines += ["*PART", name, "$ PID,SECID,MID", fields(pid, pid, pid),
                  "*SECTION_SOLID", "$ SECID,ELFORM", fields(pid, 2)]
        lines += material_cards(pid, name, materials[name])
    lines += ["*NODE", "$    NID               X               Y               Z"]
    xyz = mesh.nodes * LENGTH
    lines += [f"{i:8d}{x:16.9e}{y:16.9e}{z:16.9e}" for i, (x, y, z) in enumerate(xyz, start=1)]
    lines += ["*ELEMENT_SOLID", "$    EID     PID      N1      N2      N3      N4      N5      N6      N7      N8"]
    conn = mesh.hexes + 1
    lines += ["".join(f"{v:8d}" for v in (e, p + 1, *c))
              for e, (p, c) in enumerate(zip(mesh.part, conn), start=1)]
    for name, sid in node_set_ids(mesh).items():
        lines += ["*SET_NODE_LIST_TITLE", name, fields(sid)]
        lines += rows(mesh.node_sets[name] + 1, 8)
    for sid, (name, quads) in enumerate(sorted(mesh.face_sets.items()), start=1):
        lines += ["*SET_SEGMENT_TITLE", name, fields(sid)]
        lines += rows((quads + 1).ravel(), 4)
    return lines


def node_set_ids(mesh: Mesh) -> dict[str, int]:
    """Node set name -> its SID in the deck (1, 2, ... in name order)."""
    return {name: sid for sid, name in enumerate(sorted(mesh.node_sets), start=1)}


def material_cards(mid: int, name: str, spec: Mapping[str, Any]) -> list[str]:
    """Keyword lines of one material (Ogden + optional Prony, or linear elastic)."""
    keys = set(spec) - _IGNORED_KEYS
    if keys == _OGDEN_KEYS:
        return _ogden(mid, name, spec)
    if keys == _ELASTIC_KEYS:
        if "viscoelastic" in spec:
            raise ValueError(f"write_keyword: material {name!r}: viscoelastic is only exported for Ogden")
        si = si_mapping({k: spec[k] for k in _ELASTIC_KEYS})
        return ["*MAT_ELASTIC", f"$ {name}", "$ MID,RO,E,PR",
                fields(mid, si["density"] * DENSITY, si["E"] * STRESS, si["nu"])]
    raise ValueError(f"write_keyword: material {name!r} has keys {sorted(spec)}; expected "
                     f"{sorted(_OGDEN_KEYS)} (+ viscoelastic) or {sorted(_ELASTIC_KEYS)}")


def _ogden(mid: int, name: str, spec: Mapping[str, Any]) -> list[str]:
    si = si_mapping({k: spec[k] for k in _OGDEN_KEYS})
    mu, alpha, nu = si["mu"], si["alpha"], si["nu"]
    law = LAWS["ogden"]
    try:
        law_spec, _ = validate({**spec, "model": law.name}, name)
    except ValueError as err:
        raise ValueError(f"write_keyword: material {err}") from None
    bulk, mu0 = law.small_strain_moduli(law.make_params(law_spec))
    ve = spec.get("viscoelastic") or {}
    prony = [si_mapping(term) for term in ve.get("prony", [])]
    reading = ve.get("reading", "overstress")
    if reading == "normalized" and prony:
        mu_inf = (1.0 - sum(p["G"] for p in prony)) * mu
        _, mu0_inf = law.small_strain_moduli(law.make_params(replace(law_spec, mu=mu_inf)))
        mu, nu = mu_inf, (3 * bulk - 2 * mu0_inf) / (6 * bulk + 2 * mu0_inf)
    lines = ["*MAT_OGDEN_RUBBER", f"$ {name}: one-term Ogden, viscoelastic reading {reading!r}",
             "$ MID,RO,PR,N,NV,G,SIGF,REF",
             fields(mid, si["density"] * DENSITY, nu, 0, len(prony) or 6, 0.0, 0.0, 0.0),
             "$ MU1", fields(mu * STRESS), "$ ALPHA1", fields(alpha)]
    if prony:
        lines.append("$ GI,BETAI")
        lines += [fields(p["G"] * mu0 * STRESS, p["beta"] * PER_TIME) for p in prony]
    return lines


def fields(*values: float | int) -> str:
    """One card in LS-DYNA's comma-delimited free format, full precision (a 10-character field
    would keep 4 digits of the tiny values mm-ms-kg-GPa gives the cord: mu = 2.09e-7 GPa)."""
    return ",".join(str(int(v)) if isinstance(v, (int, np.integer)) else f"{float(v):.10g}" for v in values)


def rows(ids: np.ndarray, per_line: int) -> list[str]:
    """IDs (1-based) as set cards of ``per_line`` 10-character fields."""
    ids = np.asarray(ids)
    return ["".join(f"{int(v):10d}" for v in ids[i:i + per_line]) for i in range(0, len(ids), per_line)]
