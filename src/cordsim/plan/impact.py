"""The impact stage's workflow side (workflow/rules/impact.smk, studies.smk): which runs there
are (:func:`plan`: pellets x QLV readings, each rule's params), which relaxed pre-stretched state
each run shares (:func:`relax_group`, :func:`relax_groups`), and a run's row of the runs table
(:func:`summary_row`). Planning only: the simulations read what the plan passes as params, so
this module is in no simulation's source hash (workflow/rules/common.smk); the case itself is
:mod:`cordsim.scenarios.impact`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.scenarios.common import sorted_keys
from cordsim.scenarios.impact_settings import (pellet_velocities, relax_key, relax_section,
                                               settings_from_config)


def plan(section: Mapping[str, Any], materials: Mapping[str, Mapping[str, Any]],
         velocities: pd.DataFrame) -> dict[str, dict[str, Any]]:
    """Run name ``<pellet>_<reading>`` (e.g. ``I_overstress``) -> what its rule passes as params:
    ``pellet``, ``reading``, ``section`` (the ``impact:`` section with this pellet only, its
    ``velocity_m_s`` this pellet's speed by :func:`pellet_velocities`) and ``materials`` (cord
    and pia specs, the cord in this QLV reading), every mapping in key order."""
    speed = pellet_velocities(section, velocities)
    common = {k: v for k, v in section.items()
              if k not in ("pellets", "readings", "velocity_source")}
    runs = {}
    for entry in section["pellets"]:
        for reading in section["readings"]:
            cord = dict(materials["cord"])
            cord["viscoelastic"] = {**cord["viscoelastic"], "reading": reading}
            runs[f"{entry['name']}_{reading}"] = {
                "pellet": entry["name"], "reading": reading,
                "section": sorted_keys({**common, "velocity_m_s": speed[entry["name"]],
                                        "pellets": [dict(entry)]}),
                "materials": sorted_keys({"cord": cord, "pia": dict(materials["pia"])})}
    return runs


def relax_group(spec: Mapping[str, Any]) -> str:
    """The relaxed state a planned run (:func:`plan`'s spec plus its ``mesh``) starts from:
    ``<mesh>_<relax key>``."""
    settings = settings_from_config(relax_section(spec["section"]))
    return f"{spec['mesh']}_{relax_key(spec['mesh'], spec['materials'], settings)}"


def relax_groups(runs: Mapping[str, Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """Relax group -> what its relaxation needs (``mesh``, ``materials`` and the
    :func:`relax_section` of the ``section``), for planned runs (name -> spec)."""
    return {relax_group(spec): {"mesh": spec["mesh"], "materials": spec["materials"],
                                "section": relax_section(spec["section"])}
            for spec in runs.values()}


#: attributes of a run dataset summarised per run (results/tables/impact_runs.csv)
SUMMARY_ATTRS = ("max_deformation_m", "compression_reference", "max_transverse_compression",
                 "max_transverse_compression_relaxed", "max_transverse_compression_nominal",
                 "max_area_reduction_cord", "max_area_reduction_total", "rate_measure",
                 "cord_fraction_above_rate_threshold",
                 "cord_fraction_above_rate_threshold_sampled_max",
                 "cord_fraction_above_rate_threshold_loading_mean", "rate_window_end_s",
                 "cord_fraction_above_rate_threshold_whole_run",
                 "cord_fraction_above_rate_threshold_instantaneous", "strain_rate_interval_s",
                 "pia_fraction_strain_ge_0.20", "pia_fraction_strain_ge_0.28",
                 "pia_fraction_strain_ge_0.48", "peak_contact_force_N",
                 "max_internal_energy_cord_J", "max_internal_energy_pia_J",
                 "max_energy_balance_error_J", "max_system_energy_error_rel",
                 "prestretch_axial_force_N", "loading_duration_s", "rebound_duration_s",
                 "unloading_duration_s", "pellet_separated", "relax_cycles",
                 "relax_wall_time_s", "dynamic_cycles", "n_elements", "wall_time_s",
                 "ns_per_element_cycle")


def summary_row(run: str, ds: xr.Dataset) -> dict[str, Any]:
    """One row of the runs table: run, pellet, reading and :data:`SUMMARY_ATTRS`."""
    row = {"run": run, "pellet": ds.attrs["pellet"], "reading": ds.attrs.get("reading", "")}
    row.update({k: ds.attrs.get(k, np.nan) for k in SUMMARY_ATTRS})
    return row
