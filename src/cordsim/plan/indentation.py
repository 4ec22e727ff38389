"""The indentation stage's workflow side (workflow/rules/indentation.smk): which runs there are
(:func:`plan`: rates x QLV readings on the study mesh, the mesh study, the mass-scaling check;
each run's mesh, setup and materials, the rules' params), the stage's plan as its rules take it
(:func:`indentation_plan`, with the digitised Fradet et al. (2016) curves a user placed in
data/experimental/indentation/) and the tables over the finished runs: the runs table
(:func:`run_summary`), the mesh study (:func:`convergence_table`) and the mass-scaling check
(:func:`mass_scaling_check`). Planning only: the simulations read what the plan passes as params,
so this module is in no simulation's source hash (:mod:`cordsim.plan.common`); the case itself is
:mod:`cordsim.scenarios.indentation`."""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.data.experimental import find_files
from cordsim.plan.targets import Stage
from cordsim.scenarios.indentation_metrics import excess_variation, force_at, inertia_summary
from cordsim.scenarios.indentation_settings import IndentationSetup, check

#: the less-scaled run of the mass-scaling check stops this far past its checkpoint
CHECK_MARGIN = 0.02


@dataclass(frozen=True)
class Plan:
    """Every run the ``indentation:`` config section asks for, by name, and what each study uses.

    ``runs``: name -> ``{"mesh", "setup" (flat unit-suffixed), "materials" (part -> spec)}``;
    ``main``: (rate, QLV reading) -> name; ``mesh_study``: mesh name -> name (default reading);
    ``mass_check``: (scaled run, run with less scaling) at the check's rate (default reading)."""

    runs: dict[str, dict[str, Any]]
    main: dict[tuple[float, str], str]
    mesh_study: dict[str, str]
    mass_check: tuple[str, str]


def plan(section: Mapping[str, Any], materials: Mapping[str, Mapping[str, Any]]) -> Plan:
    """Run catalogue of the ``indentation:`` section; ``materials`` is the config's mapping
    (``cord`` with its ``viscoelastic.reading`` the default, ``pia``)."""
    default = materials["cord"]["viscoelastic"]["reading"]
    rates = {r["rate_per_s"]: r["target_dt_us"] for r in section["rates"]}
    runs: dict[str, dict[str, Any]] = {}

    def add(mesh: str, reading: str, rate: float, target_us: float | None,
            final: float = section["final_compression"]) -> str:
        check("rates", rate, rate in rates, f"one of the configured rates {sorted(rates)}")
        name = f"{mesh}_{reading}_r{rate:g}"
        if target_us != rates[rate]:
            name += f"_dt{target_us:g}us"
        cord = {**materials["cord"],
                "viscoelastic": {**materials["cord"]["viscoelastic"], "reading": reading}}
        setup = {**section["model"], "rate_per_s": rate, "target_dt_us": target_us,
                 "final_compression": final}
        IndentationSetup.from_config(setup)  # fail at planning time, naming the key
        runs[name] = {"mesh": mesh, "setup": setup,
                      "materials": {"cord": cord, "pia": dict(materials["pia"])}}
        return name

    main = {(rate, reading): add(section["mesh"], reading, rate, target)
            for rate, target in rates.items() for reading in section["readings"]}
    study = section["mesh_study"]
    mesh_study = {mesh: add(mesh, default, study["rate_per_s"], rates[study["rate_per_s"]])
                  for mesh in study["meshes"]}
    mass_check = section["mass_scaling_check"]
    rate, less = mass_check["rate_per_s"], mass_check["target_dt_us"]
    scaled = add(section["mesh"], default, rate, rates[rate])
    check("mass_scaling_check.target_dt_us", less,
          rates[rate] is not None and less < rates[rate],
          f"(0, {rates[rate]}) us: less scaling than the {rate:g} /s run")
    reference = add(section["mesh"], default, rate, less,
                    mass_check["checkpoint_compression"] + CHECK_MARGIN)
    return Plan(runs, main, mesh_study, (scaled, reference))


def run_file(name: str) -> str:
    """An indentation run's dataset."""
    return f"results/indentation/{name}.nc"


@dataclass(frozen=True, kw_only=True)
class IndentationPlan(Stage):
    """``runs``: run name -> what rule indentation_run passes (``mesh``, ``setup``,
    ``materials``; :class:`Plan`); ``run_names``: every run, sorted, and ``run_files`` their
    datasets; ``run_pattern``: the ``run`` wildcard's constraint, exactly those names;
    ``convergence_files``: the mesh study's runs; ``mass_scaling_files``: (the scaled run, the
    run with less scaling);
    ``main_keys``: the (rate, reading) keys of the main runs, sorted, and ``main_files`` their
    datasets; ``default_reading``: the cord's configured QLV reading, ``default_rates`` the rates
    of its main runs and ``default_files`` their datasets; ``curves``: the user's curves."""

    runs: dict[str, dict[str, Any]]
    run_names: list[str]
    run_files: list[str]
    run_pattern: str
    convergence_files: list[str]
    mass_scaling_files: tuple[str, str]
    main_keys: list[tuple[float, str]]
    main_files: list[str]
    default_reading: str
    default_rates: list[float]
    default_files: list[str]
    curves: list[str]


def indentation_plan(config: Mapping[str, Any]) -> IndentationPlan:
    """The indentation stage of ``config`` (its ``indentation`` section and materials)."""
    catalogue = plan(config["indentation"], config["materials"])
    reading = config["materials"]["cord"]["viscoelastic"]["reading"]
    names = sorted(catalogue.runs)
    main_keys = sorted(catalogue.main)
    rates = sorted(rate for rate, r in catalogue.main if r == reading)
    scaled, reference = catalogue.mass_check
    return IndentationPlan(
        runs=catalogue.runs, run_names=names, run_files=[run_file(name) for name in names],
        run_pattern="|".join(re.escape(name) for name in names),
        convergence_files=[run_file(name) for name in catalogue.mesh_study.values()],
        mass_scaling_files=(run_file(scaled), run_file(reference)),
        main_keys=main_keys, main_files=[run_file(catalogue.main[key]) for key in main_keys],
        default_reading=reading, default_rates=rates,
        default_files=[run_file(catalogue.main[(rate, reading)]) for rate in rates],
        curves=[os.path.relpath(p) for p in find_files("indentation")],
        targets=("results/tables/indentation_convergence.csv",
                 "results/tables/indentation_runs.csv",
                 "results/tables/indentation_mass_scaling.csv",
                 "results/figures/fig6.png", "results/figures/fig6.pdf"),
        reproduction=("results/tables/reproduction/indentation.csv",))


def run_summary(name: str, ds: xr.Dataset) -> dict[str, Any]:
    """One row of the runs table: cost (cycles, wall time, ns per element-cycle), mass scaling
    and inertia, preload, and the largest energy balance error relative to the internal energy."""
    a = ds.attrs
    internal = float(ds["internal_energy"].sum("part").values.max())
    return {"run": name, "rate_per_s": ds.attrs["velocity_m_s"] / a["depth_initial_m"],
            "element_size_mm": a["element_size_mm"], "n_elements": a["n_elements"],
            "cycles": a["cycles"], "wall_time_s": a["wall_time_s"],
            "ns_per_element_cycle": a["ns_per_element_cycle"],
            "target_dt_us": 1e6 * a["target_dt_s"], "added_mass_full_kg": a["added_mass_full_kg"],
            "preload_force_N": a["preload_force_N"],
            "depth_after_preload_mm": 1e3 * a["depth_after_preload_m"],
            "final_compression": float(ds["compression"].values[-1]),
            "max_energy_balance_error_rel": float(np.abs(ds["energy_balance_error"]).max()) /
            internal, **inertia_summary(ds)}


def convergence_table(runs: Mapping[float, xr.Dataset], compressions: Sequence[float]
                      ) -> pd.DataFrame:
    """Mesh study: force at each compression per element size (mm), its difference from the
    finest mesh, and the excess variation of each run over the compressions' range."""
    finest = min(runs)
    ref = force_at(runs[finest], compressions)
    rows = []
    for size in sorted(runs, reverse=True):
        ds = runs[size]
        force = force_at(ds, compressions)
        ev = excess_variation(ds, min(compressions), max(compressions))
        for c, fc, fr in zip(compressions, force, ref):
            rows.append({"element_size_mm": size, "compression": c, "force_N": fc,
                         "rel_diff_to_finest": fc / fr - 1.0, "excess_variation": ev,
                         "n_elements": ds.attrs["n_elements"]})
    return pd.DataFrame(rows)


def mass_scaling_check(scaled: xr.Dataset, reference: xr.Dataset, checkpoint: float
                       ) -> dict[str, float]:
    """Force of a mass-scaled run vs a run with less scaling at ``checkpoint`` compression."""
    f_s, f_r = force_at(scaled, [checkpoint])[0], force_at(reference, [checkpoint])[0]
    out = {"checkpoint_compression": checkpoint, "force_scaled_N": f_s, "force_reference_N": f_r,
           "force_rel_diff": f_s / f_r - 1.0}
    for tag, ds in (("scaled", scaled), ("reference", reference)):
        out[f"target_dt_{tag}_us"] = 1e6 * ds.attrs["target_dt_s"]
        out[f"added_mass_{tag}_kg"] = ds.attrs["added_mass_full_kg"]
        out[f"max_kinetic_internal_ratio_{tag}"] = inertia_summary(ds)[
            "max_kinetic_internal_ratio"]
    return out
