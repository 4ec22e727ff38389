"""The impact stage's workflow side (workflow/rules/impact.smk, studies.smk): which runs there
are (:func:`plan`: pellets x QLV readings, each rule's params), the stage's plan as its rules
take it (:func:`impact_plan`), which relaxed pre-stretched state each run shares
(:func:`relax_group`, :func:`relax_groups`), and a run's row of the runs table
(:func:`summary_row`). Planning only: the simulations read what the plan passes as params, so
this module is in no simulation's source hash (:mod:`cordsim.plan.common`); the case itself is
:mod:`cordsim.scenarios.impact`."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.data.experimental import find_files
from cordsim.data.paper import load_table
from cordsim.plan.targets import Stage, Stages
from cordsim.scenarios.common import sorted_keys
from cordsim.scenarios.impact_settings import (pellet_velocities, relax_key, relax_section,
                                               settings_from_config)
from cordsim.studies.impact import impact_run_resources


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


#: the impact stage's figures (rule impact_figure)
FIGURES = ("fig7", "fig8", "fig9", "fig12", "fig13")
#: the table setting the QLV readings side by side (rule impact_qlv_reading), written when
#: ``impact.readings`` names both (:func:`compares_readings`)
QLV_TABLE = "results/tables/qlv_reading.csv"


def compares_readings(section: Mapping[str, Any]) -> bool:
    """Whether an ``impact:`` section runs more than one QLV reading, so that
    :data:`QLV_TABLE` compares them."""
    return len(section["readings"]) > 1


def run_file(name: str) -> str:
    """An impact run's dataset."""
    return f"results/impact/{name}.nc"


@dataclass(frozen=True, kw_only=True)
class ImpactPlan(Stage):
    """``runs``: the validation runs (:func:`plan`), each also in ``impact_runs`` with its mesh;
    ``run_names``: the validation runs, sorted, ``run_files`` their datasets and
    ``run_pattern`` the constraint of rule impact_fields's ``run`` (exactly those names);
    ``default_reading``: the cord's configured QLV reading, ``default_runs`` the validation runs
    in it and ``default_files`` their datasets; ``decks``: pellet -> its default-reading run,
    whose LS-DYNA deck is written, and ``deck_pattern`` the ``pellet`` constraint;
    ``figure_pattern``: the ``fig`` constraint (:data:`FIGURES`); ``mesh_quality``: the quality
    table of the study mesh; ``curves``: the digitised Persson (2009) trials a user placed in
    data/experimental/impact/ (none ship).

    Every impact simulation is a job of rule impact_run, looked up by name (:meth:`run`) among
    the runs of every stage in ``stages``: the validation runs and those of stages included later
    (studies.smk: another mesh, velocity or pia material), all planned by the time the DAG is
    built, when the rules look them up; ``meshes``: the mesh catalogue, which sets each run's
    cluster resources."""

    runs: dict[str, dict[str, Any]]
    run_names: list[str]
    run_files: list[str]
    run_pattern: str
    default_reading: str
    default_runs: list[str]
    default_files: list[str]
    decks: dict[str, str]
    deck_pattern: str
    figure_pattern: str
    mesh_quality: str
    curves: list[str]
    stages: Stages
    meshes: Mapping[str, Mapping[str, Any]]

    def run(self, name: str) -> Mapping[str, Any]:
        """The spec of impact simulation ``name`` (an unplanned name raises a KeyError naming
        it)."""
        return self.stages.impact_runs()[name]

    def relax_group(self, name: str) -> str:
        """The relaxed state run ``name`` starts from (:func:`relax_group`)."""
        return relax_group(self.run(name))

    def relaxation(self, group: str) -> dict[str, Any]:
        """What relaxation ``group`` needs (:func:`relax_groups`), among every stage's runs."""
        return relax_groups(self.stages.impact_runs())[group]

    def run_resources(self, name: str) -> dict[str, int]:
        """Run ``name``'s cluster resources, by its mesh
        (:func:`cordsim.studies.impact.impact_run_resources`)."""
        return impact_run_resources(self.meshes[self.run(name)["mesh"]])

    def relax_resources(self, group: str) -> dict[str, int]:
        """Relaxation ``group``'s cluster resources, by its mesh."""
        return impact_run_resources(self.meshes[self.relaxation(group)["mesh"]], relaxation=True)

    def deck_run(self, pellet: str) -> Mapping[str, Any]:
        """The spec of the validation run whose LS-DYNA deck is ``pellet``'s."""
        return self.impact_runs[self.decks[pellet]]


def impact_plan(config: Mapping[str, Any], stages: Stages,
                meshes: Mapping[str, Mapping[str, Any]]) -> ImpactPlan:
    """The impact stage of ``config``: its ``impact`` section and materials, the pellets' speeds
    from the paper's velocity table (data/paper/velocities.csv); its runs are looked up among
    those of ``stages`` (the registry it is added to) and costed by ``meshes``. Its targets
    are the runs table, the QLV reading table (:func:`compares_readings`), the figures, each
    pellet's deck and each validation run's field frames (results/fields/<run>.xdmf)."""
    section = config["impact"]
    runs = plan(section, config["materials"], load_table("velocities"))
    reading = config["materials"]["cord"]["viscoelastic"]["reading"]
    names = sorted(runs)
    default = sorted(r for r, p in runs.items() if p["reading"] == reading)
    decks = {runs[run]["pellet"]: run for run in default}
    return ImpactPlan(
        runs=runs, run_names=names, run_files=[run_file(run) for run in names],
        run_pattern="|".join(names), default_reading=reading, default_runs=default,
        default_files=[run_file(run) for run in default], decks=decks,
        deck_pattern="|".join(sorted(decks)), figure_pattern="|".join(FIGURES),
        mesh_quality=f"results/meshes/quality/{section['mesh']}.csv",
        curves=[os.path.relpath(p) for p in find_files("impact")], stages=stages, meshes=meshes,
        impact_runs={run: {**spec, "mesh": section["mesh"]} for run, spec in runs.items()},
        targets=("results/tables/impact_runs.csv",
                 *([QLV_TABLE] if compares_readings(section) else []),
                 *(f"results/figures/{fig}{ext}" for fig in FIGURES for ext in (".png", ".pdf")),
                 *(f"results/lsdyna/impact_{pellet}.k" for pellet in sorted(decks)),
                 *(f"results/fields/{run}.xdmf" for run in names)),
        reproduction=("results/tables/reproduction/impact.csv",))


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
