"""Transverse indentation of the porcine cord-pia complex (Fradet et al. 2016; paper Fig. 6).

The specimen (a quarter model: symmetry planes x = 0 and z = 0) rests on a rigid plane support at
its lowest node. A 5 mm flat-ended cylindrical indenter (face area 19.6 mm^2, small edge fillet),
its axis the y axis, starts touching the top of the pia at mid-length and moves down at the test
velocity v = rate x D0, D0 the initial anterior-posterior depth of the mesh's outer surface.
Friction (Coulomb, static = dynamic) acts on the pia-indenter and the pia-support contacts.

Preload: the indenter approaches at the test velocity (reached by a short half-cosine ramp, so
first contact is not an impact); the preload (0.2 N) is reached where the full-specimen indenter
force, averaged over ``FORCE_WINDOW`` of travel (a filtered load cell; the same window as every
force comparison, :func:`~cordsim.scenarios.indentation_metrics.force_at`), first equals it,
dated at the window's centre (exact for a force linear over the window), as a test machine
triggers on a load threshold (no hold: the paper states none). Compression is the indenter
travel after the preload over the depth after preload, c = (u(t) - u(t_pre)) / D_pre with
D_pre = D0 - u(t_pre); the run stops at ``final_compression``. Forces are reported for the
whole specimen (4 x the quarter model's).

Force readings are mean forces over each output step (contact impulse / time,
:class:`cordsim.solver.contact.ContactImpulse`), never instantaneous samples: on a coarse mesh a
few nodes carry the load and the per-cycle force chatters by 5-10% whether or not the mass is
scaled (measured: the 66-element test model at 5 /s, unscaled and scaled to 2.5, 5 and 10 us),
so one sample per output step aliases that chatter into the curve and into the preload trigger.
The force rises slowly through the preload (~1 N/s at 0.5 /s on the smoke mesh), so a noise of
1% of 0.2 N moves an instantaneous trigger by milliseconds: with mass scaling to 80 and 40 us the
forces at equal travel agree to 0.3% while the compression zero differed by 1% of the depth.

Gravity is left out: the whole specimen (1.2 g) weighs 12 mN, 6% of the preload, which the load
cell's zero absorbs in the experiment.

Mass scaling (``target_dt``) is for the slow rates; the dataset carries the kinetic/internal
energy ratio and the support force, so inertia can be judged: with no body force and no y
constraint on the symmetry planes, support force - indenter force = dP_y/dt of the cord. That
balance is blind to lateral inertia (the symmetry planes take the x and z momentum), which is
why ``mass_scaling`` is ``initial`` (once at t = 0): the cord under the indenter stiffens as it
is compressed, and the step of the 0.45 mm, 0.5 /s run falls from the 80 us target to 38 us at
the preload and 4.5 us at 70% (78,252 cycles). Re-scaled every cycle (``dynamic``, LS-DYNA's
default) the same run takes 21,037 cycles but adds the mass where the cord bulges sideways: its
force is 1.0 / 3.8 / 9.8 / 24% above the once-scaled run's at 30 / 50 / 60 / 70% compression,
with a y-force imbalance of only 2%.

The case by job, each module testable on its own:

* :mod:`cordsim.scenarios.indentation_settings`: :class:`IndentationSetup`, from the config and
  checked;
* :mod:`cordsim.scenarios.indentation_model`: the engine, the indenter and its travel, the
  support;
* :mod:`cordsim.scenarios.indentation_metrics`: what a run's dataset is read for (force at a
  compression, contact instability, inertia);
* this module: the run itself -- :func:`apply_preload`, :func:`indent` and
  :func:`run_indentation` (model, preload and indentation; the run's configuration and cost as
  the dataset's attributes).

The workflow's side (which runs, the runs, mesh-study and mass-scaling tables) is
:mod:`cordsim.plan.indentation`; the comparison with the paper and the experiment is
:mod:`cordsim.validation.indentation`.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import xarray as xr

from cordsim.scenarios.indentation_metrics import FORCE_WINDOW
from cordsim.scenarios.indentation_model import IndentationModel, build_model
from cordsim.scenarios.indentation_settings import IndentationSetup
from cordsim.solver.contact import ContactImpulse
from cordsim.solver.dynamics import interval_mean_force, interval_spans, run_dynamic
from cordsim.solver.errors import SimulationError
from cordsim.solver.model import RunSettings

#: the preload must be reached before the indenter has travelled this share of D0
MAX_PRELOAD_TRAVEL = 0.5


@dataclass(frozen=True)
class Preload:
    """Where the preload was reached: time (s, the averaging window's centre), force (N, full
    specimen: the window mean), cycles used, depth; ``trigger_time`` (s): the window's end, the
    time of the engine state the indentation continues from."""

    time: float
    force: float
    cycles: int
    depth: float  # depth after preload D_pre, m
    trigger_time: float


def apply_preload(model: IndentationModel, setup: IndentationSetup) -> Preload:
    """Cycle until the full-specimen indenter force averaged over the last ``FORCE_WINDOW`` x D0
    of travel (contact impulse over at least that span) reaches ``setup.preload``; the preload
    time is that span's centre, the depth after preload D_pre = D0 - u(t_pre). Contact forces
    of a cycle belong to t_n (``engine.t_energy``)."""
    eng = model.engine
    meter = ContactImpulse(eng.contacts, eng.last_step)
    pair = eng.contacts.index(model.indenter_pair)
    window = FORCE_WINDOW * model.depth0 / model.velocity
    history = deque([(0.0, 0.0)])  # (meter time, indenter impulse y), oldest first
    force, span = 0.0, 0.0
    while force < setup.preload:
        eng.cycle()
        meter.update(eng.dt_half)
        history.append((meter.time, float(meter.impulse[pair, 1])))
        while len(history) > 1 and history[1][0] <= meter.time - window:
            history.popleft()  # history[0]: the latest reading at least a window back
        span = meter.time - history[0][0]
        if span >= window:
            force = model.factor * (history[-1][1] - history[0][1]) / span
        if model.travel(eng.t) > MAX_PRELOAD_TRAVEL * model.depth0:
            raise SimulationError(
                f"preload {setup.preload} N not reached after {MAX_PRELOAD_TRAVEL:.0%} of the "
                f"depth; mean force {force:.4g} N", time=eng.t)
    t_pre = eng.t_energy - 0.5 * span
    if t_pre < model.travel.ramp:
        raise SimulationError(f"preload {setup.preload} N reached during the velocity ramp; "
                              f"lower indentation.approach_ramp ({setup.approach_ramp})",
                              time=t_pre)
    return Preload(t_pre, force, eng.cycles, float(model.depth0 - model.travel(t_pre)),
                   eng.t_energy)


def indent(model: IndentationModel, pre: Preload, setup: IndentationSetup,
           progress: bool | None = None) -> xr.Dataset:
    """From the preload on, indent to ``setup.final_compression`` (one output step past it, so
    the last history row reaches it); histories of compression (at each output step's middle)
    and both forces (means over the step; the first row, a single cycle, is dropped)."""
    travel = (setup.final_compression + setup.output_step) * pre.depth
    settings = RunSettings(end_time=pre.time + travel / model.velocity,
                           output_interval=setup.output_step * pre.depth / model.velocity,
                           progress=progress)
    ds = run_dynamic(model.engine, settings).isel(time=slice(1, None))
    f = model.factor
    eng = model.engine
    i_ind, i_sup = eng.contacts.index(model.indenter_pair), eng.contacts.index(model.support_pair)
    mean = interval_mean_force(ds)
    # each mean spans the kicks since the previous row; it belongs to the span's middle (to half
    # a cycle of the ~50+ cycles of an output step)
    t_mid = ds["time"].values - 0.5 * interval_spans(ds)
    internal = ds["internal_energy"].sum("part").values
    new = {
        "compression": ((model.travel(t_mid) - model.travel(pre.time)) / pre.depth, "1",
                        "transverse compression: indenter travel after preload / depth after "
                        "preload, at the middle of the output step"),
        "indenter_force": (f * mean[:, i_ind, 1], "N",
                           "force on the indenter, whole specimen, mean over the output step"),
        "support_force": (-f * mean[:, i_sup, 1], "N",
                          "force on the support, whole specimen, mean over the output step"),
        "kinetic_internal_ratio": (np.divide(ds["kinetic_energy"].values, internal,
                                             out=np.zeros_like(internal), where=internal > 0),
                                   "1", "kinetic / internal energy"),
    }
    for name, (values, unit, long_name) in new.items():
        ds[name] = xr.Variable(("time",), values, {"units": unit, "long_name": long_name})
    ds.attrs.update(
        full_model_factor=f, depth_initial_m=model.depth0, velocity_m_s=model.velocity,
        preload_time_s=pre.time, preload_trigger_time_s=pre.trigger_time,
        preload_force_N=pre.force, preload_cycles=pre.cycles,
        depth_after_preload_m=pre.depth, added_mass_full_kg=f * model.engine.added_mass)
    return ds


def run_indentation(mesh, materials: Mapping[str, Mapping[str, Any]], setup: IndentationSetup,
                    progress: bool | None = None) -> xr.Dataset:
    """Build, preload and indent; the dataset carries the full run configuration and its cost
    (cycles, wall time, ns per element-cycle: the whole step, contact included)."""
    start = time.perf_counter()
    model = build_model(mesh, materials, setup)
    ds = indent(model, apply_preload(model, setup), setup, progress)
    wall = time.perf_counter() - start
    cycles, n_elem = int(model.engine.cycles), int(mesh.hexes.shape[0])
    ds.attrs.update(
        case="indentation", mesh=mesh.meta, setup=asdict(setup), materials=dict(materials),
        element_size_mm=1e3 * mesh.meta["element_size"],
        target_dt_s=np.nan if setup.target_dt is None else setup.target_dt,
        cycles=cycles, n_elements=n_elem, wall_time_s=wall,
        ns_per_element_cycle=1e9 * wall / (cycles * n_elem))
    return ds
