"""The materials stage's plan (workflow/rules/materials.smk): the curves each part's material is
fitted to -- the digitised curves a user placed in data/experimental/<kind>/ (none ship), else
the virtual ones generated from Table 1 -- and the single-element runs of the Table 1 models."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from cordsim.data.experimental import find_files
from cordsim.materials.params import CHOICES
from cordsim.plan.targets import Stage

#: the experimental data folder: the user's curves and the schema of each kind
EXPERIMENTAL = "data/experimental"
#: part -> the kind of its experimental curves
KIND = {"cord": "cord_compression", "pia": "pia_tension"}
#: the QLV readings a cord can be run in
READINGS = next(c.options for c in CHOICES["viscoelastic"] if c.key == "reading")


@dataclass(frozen=True, kw_only=True)
class MaterialsPlan(Stage):
    """``virtual_curves``: part -> the virtual curves generated for it (one per rate);
    ``user_curves``: part -> the user's curves (empty when none); ``curves``: part -> those it is
    fitted to (the user's, else the virtual ones); ``schemas``: part -> its curves' schema;
    ``cord_specs``: QLV reading -> the cord's material in that reading (the single-element runs
    write both); ``cord_single_element``: the single-element datasets of the configured
    readings; ``truth``: part -> the material its virtual curves came from (parts fitted to user
    curves have none); ``part_pattern``, ``reading_pattern``: the wildcards' constraints."""

    virtual_curves: dict[str, list[str]]
    user_curves: dict[str, list[str]]
    curves: dict[str, list[str]]
    schemas: dict[str, str]
    cord_specs: dict[str, dict[str, Any]]
    cord_single_element: list[str]
    truth: dict[str, dict[str, Any]]
    part_pattern: str
    reading_pattern: str


def materials_plan(config: Mapping[str, Any], experimental: str = EXPERIMENTAL
                   ) -> MaterialsPlan:
    """The materials stage of ``config`` (its ``single_element`` rates and readings, the cord
    and pia materials), with the user's curves found under ``experimental``."""
    se = config["single_element"]
    cord = config["materials"]["cord"]
    virtual = {
        "cord": [f"results/virtual/cord_compression/rate_{r:g}.csv"
                 for r in se["cord_rates_per_s"]],
        "pia": [f"results/virtual/pia_tension/rate_{se['pia_rate_per_s']:g}.csv"],
    }
    user = {part: [os.path.relpath(p) for p in find_files(kind, experimental)]
            for part, kind in KIND.items()}
    single_element = [f"results/single_element/cord_{reading}.nc" for reading in se["readings"]]
    return MaterialsPlan(
        virtual_curves=virtual, user_curves=user,
        curves={part: user[part] or virtual[part] for part in KIND},
        schemas={part: f"{experimental}/schema/{kind}.json" for part, kind in KIND.items()},
        cord_specs={reading: {**cord, "viscoelastic": {**cord["viscoelastic"],
                                                       "reading": reading}}
                    for reading in READINGS},
        cord_single_element=single_element,
        truth={p: config["materials"][p] for p in KIND if not user[p]},
        part_pattern="|".join(KIND), reading_pattern="|".join(READINGS),
        targets=("results/tables/table1.csv",
                 *(f"results/figures/{fig}.{ext}" for fig in ("fig4", "fig5")
                   for ext in ("png", "pdf")),
                 *single_element, "results/single_element/pia.nc"),
        reproduction=("results/tables/reproduction/materials.csv",))
