"""The impact validation case (Persson et al. 2009; paper "Transverse Impact on the SCP Complex").

A bovine cord-pia specimen rests on a rigid support (the plane y = its lowest point after the
pre-stretch); it is stretched 8% (engineering) along z by a prescribed displacement of its ``end``
node set and relaxed -- the experiment's 60 s wait, longer than every Prony time, reached as the
relaxed equilibrium (:func:`cordsim.solver.relax.relax`, all histories decayed); then a 7 g rigid
pellet with a flat, filleted face strikes mid-span from +y at 4.5 m/s with friction 0.1, and the
run continues through loading, rebound and unloading to ``end_time`` (or, with ``end_at:
max_deformation``, to just past the deformation peak; with ``end_at: separation``, to just past
the pellet leaving the cord).

The case by job, each module testable on its own:

* :mod:`cordsim.scenarios.impact_settings`: the pellet and :class:`ImpactSettings`, from the
  config and checked; what the relaxed state depends on (its key);
* :mod:`cordsim.scenarios.impact_model`: the pre-stretched, relaxed engine, the pellet and the
  support;
* :mod:`cordsim.scenarios.impact_metrics`: the outputs computed from the run (trajectory,
  mid-span compression, strain rates, volume fractions, phases);
* this module: the run itself -- :func:`run_impact` (all stages, the dynamic run with its
  termination sensors and field frames, and the dataset's attributes, :func:`run_attributes`)
  and :func:`split_frames` (the frames apart, as the workflow writes them).

The workflow's side (which runs, their relaxed states, the runs table) is
:mod:`cordsim.plan.impact`; the comparisons with the paper and the experiment are
:mod:`cordsim.validation.impact`.

Quarter models are the default (x >= 0, z >= 0, pellet axis on x = z = 0); half and full
models run unchanged, with the pellet mass scaled by the share of the specimen the mesh holds.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import xarray as xr

from cordsim.mesh.spec import MeshSpec
from cordsim.scenarios.common import full_model_factor, model_fraction
from cordsim.scenarios.impact_metrics import (RATE_GRID, STRAIN_GRID, ContactPrincipalStrain,
                                              contact_strain_rate, fraction_variables,
                                              loading_mean_strain_rate, midspan_history, phases,
                                              system_energy_error, trajectory)
from cordsim.scenarios.impact_model import add_pellet_and_support, axial_force, prestretched_engine
from cordsim.scenarios.impact_settings import ImpactSettings, Pellet
from cordsim.solver.dynamics import run_dynamic
from cordsim.solver.engine import Engine
from cordsim.solver.model import RunSettings
from cordsim.solver.relax import RelaxResult

log = logging.getLogger(__name__)


# --- when a run ends ------------------------------------------------------------------------

def past_separation(margin: float) -> Callable[[Mapping[str, Any]], bool]:
    """Termination sensor for :func:`cordsim.solver.dynamics.run_dynamic`: true at the first
    history row, once the pellet (body 0) has turned back in contact, that ends ``margin`` of
    rows without contact force -- the pellet has left the cord, not merely lost it for a few
    rows (the contact can chatter as it ends). Everything the contact defines (the peaks, the
    phase split, the contact-window strain rate and principal strain) is complete by then, and
    the run is the full run's prefix."""
    turned: list[float] = []
    last_contact = [-math.inf]

    def stop(row: Mapping[str, Any]) -> bool:
        in_contact = row["contact_force"][0][1] != 0.0
        if in_contact:
            last_contact[0] = row["time"]
            if not turned and row["body_velocity"][0][1] > 0.0:
                turned.append(row["time"])
        return bool(turned) and not in_contact and row["time"] >= last_contact[0] + margin
    return stop


def separation_margin(settings: ImpactSettings) -> float:
    """How long the pellet must be out of contact before a ``separation`` run ends: two samples
    of the 4,500 Hz record (so a sample without force lies inside: the trajectory's contact end)
    and at least one field interval (the contact-window strain rate ends at the first field
    frame after the contact)."""
    return max(2.0 / settings.sample_rate, settings.field_interval)


def past_max_deformation(field_interval: float) -> Callable[[Mapping[str, Any]], bool]:
    """Termination sensor for :func:`cordsim.solver.dynamics.run_dynamic`: true at the first
    history row at least ``field_interval`` after the first row where the pellet (body 0), in
    contact, moves away from the cord. The deformation peaks between that row and the one before
    it, and afterwards the pellet rises until it separates (gravity would need ~0.1 s to turn
    it back), so the rows' maximum is the full run's; the margin puts a field frame after the
    peak (the mid-span compression is read from those)."""
    turned: list[float] = []

    def stop(row: Mapping[str, Any]) -> bool:
        if not turned and row["contact_force"][0][1] != 0.0 and row["body_velocity"][0][1] > 0.0:
            turned.append(row["time"])
        return bool(turned) and row["time"] >= turned[0] + field_interval
    return stop


def end_sensor(settings: ImpactSettings) -> Callable[[Mapping[str, Any]], bool] | None:
    """The termination sensor of ``settings.end_at`` (None: the run goes on to ``end_time``)."""
    return {"end_time": None, "max_deformation": past_max_deformation(settings.field_interval),
            "separation": past_separation(separation_margin(settings))}[settings.end_at]


# --- what the solver records ------------------------------------------------------------------

def frame_times(field_times: tuple[float, ...], settings: ImpactSettings) -> tuple[float, ...]:
    """The field times at which a full field frame is taken: every
    ``field_output_interval / field_interval``-th from the start (none if the interval is 0)."""
    if settings.field_output_interval == 0.0:
        return ()
    stride = round(settings.field_output_interval / settings.field_interval)
    return tuple(field_times[::stride])


def split_frames(ds: xr.Dataset) -> tuple[xr.Dataset, xr.Dataset]:
    """A run dataset as (its results without the field frames, the frames alone): the frames
    are viewed (:func:`cordsim.solver.xdmf.write_fields_xdmf`), not analysed, and are most of
    its size."""
    names = [n for n in ds.data_vars if n.startswith("frame_")]
    keep = ("frame_time", "voigt", "component")
    frames = ds[names].drop_vars([c for c in ds[names].coords if c not in keep])
    frames.attrs = {k: ds.attrs[k] for k in ("pellet", "reading", "mesh_name") if k in ds.attrs}
    return ds.drop_vars(names + [c for c in ("frame_time", "voigt") if c in ds.coords]), frames


def run_settings(settings: ImpactSettings) -> RunSettings:
    """The dynamic run's settings: its end, output step, field times (every ``field_interval``
    to ``end_time``: the mid-span sampling) and frame times (:func:`frame_times`)."""
    n_fields = int(settings.end_time / settings.field_interval)
    fields = tuple(np.minimum(settings.field_interval * np.arange(n_fields + 1),
                              settings.end_time))
    return RunSettings(end_time=settings.end_time, output_interval=settings.output_interval,
                       field_times=fields, frame_times=frame_times(fields, settings),
                       energy_tolerance=settings.energy_tolerance, progress=False)


# --- the run ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RunCost:
    """What a run took: its dynamic cycles and element updates, the subcycling's promotions
    (partitions after the first), and wall times (s) of the dynamic run, of the whole run (a
    shared relaxation's counted in) and of the relaxation (``restored``: taken from a shared
    relaxed state)."""

    cycles: int
    element_updates: int
    promotions: int
    wall: float
    total_wall: float
    relax_wall: float
    restored: bool


def run_impact(mesh, materials: Mapping[str, Mapping[str, Any]], pellet: Pellet,
               settings: ImpactSettings, relaxed_from: xr.Dataset | None = None) -> xr.Dataset:
    """The whole case for one pellet: pre-stretch, relaxation, impact; the results dataset.
    ``relaxed_from``: a :func:`cordsim.scenarios.impact_model.relaxed_state` to start from
    instead of relaxing here (its cost is counted in this run's ``total_wall_time_s`` all the
    same)."""
    wall0 = time.perf_counter()
    eng, relaxed = prestretched_engine(mesh, materials, settings, relaxed_from)
    relax_wall = (float(relaxed_from.attrs["relax_wall_time_s"]) if relaxed_from is not None
                  else time.perf_counter() - wall0)
    force = axial_force(eng, mesh)
    log.info("pre-stretch %.3g relaxed in %d cycles (residual %.2e%s): axial force %.5g N",
             settings.prestretch, relaxed.cycles, relaxed.residual,
             "" if relaxed_from is None else ", restored", force)
    body, _ = add_pellet_and_support(eng, mesh, pellet, settings)
    contact_y = float(body.position[1]) - settings.gap  # the cord's undeformed top
    run = run_settings(settings)
    wall1, updates0 = time.perf_counter(), eng.element_updates
    end = end_sensor(settings)
    in_contact = ContactPrincipalStrain(eng)

    def on_row(row: Mapping[str, Any]) -> bool:
        in_contact.record(row)
        return end is not None and end(row)
    ds = run_dynamic(eng, run, strain_rate_interval=settings.strain_rate_interval, stop=on_row)
    wall = time.perf_counter() - wall1
    updates = eng.element_updates - updates0
    ds, fractions = with_outputs(eng, mesh, ds, pellet, settings, contact_y, in_contact)
    restored = relaxed_from is not None
    cost = RunCost(cycles=int(ds.attrs["cycles"]), element_updates=updates,
                   promotions=eng.subcycling.promotions, wall=wall,
                   total_wall=time.perf_counter() - wall0 + (relax_wall if restored else 0.0),
                   relax_wall=relax_wall, restored=restored)
    ds.attrs.update(run_attributes(ds, mesh, materials, pellet, settings, relaxed, force, cost,
                                   fractions))
    try:
        ds.attrs.update({f"{k}_duration_s": v for k, v in phases(ds).durations.items()})
    except ValueError as err:  # a short run (smoke) may end before the unloading is complete
        log.warning("no phase durations: %s", err)
    log.info("pellet %s: %d cycles, %d elements, %.1f s wall, %.0f ns/element-cycle; max "
             "deformation %.3f mm, compression %.1f%%, cord area reduction %.1f%%", pellet.name,
             cost.cycles, ds.attrs["n_elements"], wall, ds.attrs["ns_per_element_cycle"],
             1e3 * ds.attrs["max_deformation_m"], 100 * ds.attrs["max_transverse_compression"],
             100 * ds.attrs["max_area_reduction_cord"])
    return ds


def with_outputs(eng: Engine, mesh, ds: xr.Dataset, pellet: Pellet, settings: ImpactSettings,
                 contact_y: float, in_contact: ContactPrincipalStrain
                 ) -> tuple[xr.Dataset, dict[str, Any]]:
    """The solver's dataset with the case's outputs (:mod:`cordsim.scenarios.impact_metrics`):
    trajectory, mid-span histories, energy balance, strain rates, contact-window principal
    strain and the Figs 12-13 distributions; of the displacement field only the frame of
    maximum compression. Also the fractions' scalar attributes."""
    factor = full_model_factor(mesh)
    ds = ds.assign(trajectory(ds, settings.sample_rate, contact_y, factor))
    ds = ds.assign(midspan_history(mesh, ds, settings.compression_reference))
    mass = pellet.mass * model_fraction(mesh)
    ds = ds.assign(system_energy_error=system_energy_error(ds, mass, settings.gravity),
                   max_contact_strain_rate=contact_strain_rate(eng, ds, settings),
                   loading_mean_strain_rate=loading_mean_strain_rate(eng, ds),
                   max_contact_principal_strain=in_contact.variable())
    fvars, fattrs = fraction_variables(mesh, ds, pellet, settings)
    ds = ds.assign(fvars).assign_coords(
        rate_threshold=("rate_threshold", RATE_GRID, {"units": "1/s"}),
        strain_threshold=("strain_threshold", STRAIN_GRID, {"units": "1"}))
    k_max = int(np.argmax(ds.transverse_compression.values))
    # the mid-span histories are kept; of the displacement field only the frame of maximum
    # compression (the full record would be ~100 MB per run)
    ds = ds.isel(field_time=[k_max]).rename({"displacement": "displacement_at_max_compression"})
    return ds, fattrs


# --- the dataset's attributes -------------------------------------------------------------------

def run_attributes(ds: xr.Dataset, mesh, materials: Mapping[str, Mapping[str, Any]],
                   pellet: Pellet, settings: ImpactSettings, relaxed: RelaxResult,
                   axial_force_N: float, cost: RunCost, fractions: Mapping[str, Any]
                   ) -> dict[str, Any]:
    """A run's attributes (beside the solver's own), in this order: what was run
    (:func:`case_attributes`), its pre-stretch (:func:`prestretch_attributes`), its results
    (:func:`result_attributes`), its cost (:func:`cost_attributes`) and the Figs 12-13
    fractions (:func:`cordsim.scenarios.impact_metrics.fraction_variables`). ``ds``: the run's
    dataset with its outputs (:func:`with_outputs`)."""
    return {**case_attributes(mesh, materials, pellet, settings),
            **prestretch_attributes(relaxed, axial_force_N),
            **result_attributes(ds, mesh, pellet, settings),
            **cost_attributes(cost, mesh.hexes.shape[0]),
            **fractions}


def case_attributes(mesh, materials: Mapping[str, Mapping[str, Any]], pellet: Pellet,
                    settings: ImpactSettings) -> dict[str, Any]:
    """What was run: pellet, QLV reading, the pellet's and every setting's value, the mesh."""
    reading = materials["cord"].get("viscoelastic", {}).get("reading", "elastic")
    return {"pellet": pellet.name, "reading": reading,
            **{f"pellet_{k}": v for k, v in asdict(pellet).items() if k != "name"},
            **{f"setting_{k}": v for k, v in asdict(settings).items()},
            "model_fraction": model_fraction(mesh),
            "mesh_name": MeshSpec.from_meta(mesh.meta).name,
            "n_elements": mesh.hexes.shape[0]}


def prestretch_attributes(relaxed: RelaxResult, axial_force_N: float) -> dict[str, Any]:
    """How the relaxation ended and the axial force the pre-stretch leaves (this model's share)."""
    return {"relax_cycles": relaxed.cycles, "relax_residual": relaxed.residual,
            "prestretch_axial_force_N": axial_force_N}


def result_attributes(ds: xr.Dataset, mesh, pellet: Pellet, settings: ImpactSettings
                      ) -> dict[str, Any]:
    """The run's scalar results: maximum deformation, compressions, area reductions, peak force,
    internal energies (whole specimen), energy balance errors, whether the pellet separated."""
    factor = full_model_factor(mesh)
    mass = pellet.mass * model_fraction(mesh)
    return {
        "max_deformation_m": float(np.max(ds.pellet_displacement.values)),
        "compression_reference": settings.compression_reference,
        "max_transverse_compression": float(ds.transverse_compression.max()),
        **{f"max_{name}": float(ds[name].max()) for name in ds.data_vars
           if name.startswith("transverse_compression_")},
        "max_area_reduction_cord": float(ds.area_reduction.sel(part="cord").max()),
        "max_area_reduction_total": float(ds.area_reduction_total.max()),
        "peak_contact_force_N": float(np.max(ds.pellet_force.values)),
        **{f"max_internal_energy_{p}_J": factor * float(ds.internal_energy.sel(part=p).max())
           for p in mesh.part_names},
        "max_energy_balance_error_J": float(np.abs(ds.energy_balance_error).max()),
        "max_system_energy_error_rel": float(np.abs(ds.system_energy_error).max())
        / (0.5 * mass * pellet.velocity**2),
        "pellet_separated": bool(ds.pellet_force.values[-1] == 0.0
                                 and ds.pellet_velocity.values[-1] < 0.0)}


def cost_attributes(cost: RunCost, n_elements: int) -> dict[str, Any]:
    """The run's cost: cycles, wall times and the time per element cycle and per update."""
    return {"dynamic_cycles": cost.cycles, "wall_time_s": cost.wall,
            "total_wall_time_s": cost.total_wall,
            "relax_wall_time_s": cost.relax_wall, "relax_restored": cost.restored,
            "ns_per_element_cycle": 1e9 * cost.wall / max(cost.cycles * n_elements, 1),
            "element_updates": cost.element_updates,
            "subcycle_promotions": cost.promotions,
            "ns_per_element_update": 1e9 * cost.wall / max(cost.element_updates, 1)}
