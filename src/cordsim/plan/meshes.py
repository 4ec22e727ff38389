"""The meshes stage's plan (workflow/rules/meshes.smk): every mesh the ``meshes:`` section
builds, by name (:func:`cordsim.mesh.spec.catalogue`: ``<case>_h<element size mm>_t<pia
thickness mm>_<symmetry>``); scenario stages take ``results/meshes/<name>.npz`` for a name of
the catalogue."""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from cordsim.mesh.spec import catalogue
from cordsim.plan.targets import Stage


@dataclass(frozen=True, kw_only=True)
class MeshesPlan(Stage):
    """``catalogue``: mesh name -> its flat, unit-suffixed parameters (rule build_mesh's
    ``spec``); ``name_pattern``: the ``mesh`` wildcard's constraint, exactly those names;
    ``quality_tables``: each mesh's quality table, the quality summary's inputs."""

    catalogue: dict[str, dict[str, Any]]
    name_pattern: str
    quality_tables: list[str]


def meshes_plan(config: Mapping[str, Any]) -> MeshesPlan:
    """The meshes of ``config["meshes"]``; the stage's targets are the quality summary and
    each mesh as .npz and .msh."""
    meshes = catalogue(config["meshes"])
    names = sorted(meshes)
    return MeshesPlan(
        catalogue=meshes, name_pattern="|".join(re.escape(name) for name in names),
        quality_tables=[f"results/meshes/quality/{name}.csv" for name in names],
        targets=("results/meshes/quality.csv",
                 *(f"results/meshes/{name}.{ext}" for name in names for ext in ("npz", "msh"))))
