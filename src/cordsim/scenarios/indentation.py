"""Transverse indentation of the porcine cord-pia complex (Fradet et al. 2016; paper Fig. 6).

The specimen (a quarter model: symmetry planes x = 0 and z = 0) rests on a rigid plane support at
its lowest node. A 5 mm flat-ended cylindrical indenter (face area 19.6 mm^2, small edge fillet),
its axis the y axis, starts touching the top of the pia at mid-length and moves down at the test
velocity v = rate x D0, D0 the initial anterior-posterior depth of the mesh's outer surface.
Friction (Coulomb, static = dynamic) acts on the pia-indenter and the pia-support contacts.

Preload: the indenter approaches at the test velocity (reached by a short half-cosine ramp, so
first contact is not an impact); the preload (0.2 N) is reached where the full-specimen indenter
force, averaged over ``FORCE_WINDOW`` of travel (a filtered load cell; the same window as every
force comparison, :func:`force_at`), first equals it, dated at the window's centre (exact for a
force linear over the window), as a test machine triggers on a load threshold (no hold: the
paper states none). Compression is the indenter travel after the preload over the depth after
preload, c = (u(t) - u(t_pre)) / D_pre with D_pre = D0 - u(t_pre); the run stops at
``final_compression``. Forces are reported for the whole specimen (4 x the quarter model's).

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
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.validation.reproduction import row
from cordsim.scenarios.common import (build_parts, fixed_support, full_model_factor,
                                      symmetry_bcs, y_extent)
from cordsim.solver.contact import ContactImpulse, ContactPair
from cordsim.solver.dynamics import interval_mean_force, interval_spans, run_dynamic
from cordsim.solver.engine import Engine
from cordsim.solver.errors import SimulationError
from cordsim.solver.model import FORMULATIONS, RunSettings
from cordsim.solver.rigid import FlatCylinder, PrescribedBody
from cordsim.units import si_mapping

#: compression window of the force comparisons (:func:`force_at`): ~8 output rows at the default
#: output step (each already a mean over its step), narrow against the 10% study steps
FORCE_WINDOW = 0.02
#: the less-scaled run of the mass-scaling check stops this far past its checkpoint
CHECK_MARGIN = 0.02
#: the preload must be reached before the indenter has travelled this share of D0
MAX_PRELOAD_TRAVEL = 0.5
#: mass scaling modes: "initial" scales once from the reference state; "dynamic" (LS-DYNA's
#: default, MS1ST = 0) keeps the step at the target as the cord stiffens under the indenter
MASS_SCALING = ("initial", "dynamic")


def _check(key: str, value: Any, ok: bool, allowed: str) -> None:
    if not ok:
        raise ValueError(f"indentation.{key} = {value!r} is out of range: allowed {allowed}")


@dataclass(frozen=True)
class IndentationSetup:
    """One indentation run, SI (errors name these SI fields). Built from the flat,
    unit-suffixed config mapping by :meth:`from_config` (``rate_per_s``, ``preload_N``,
    ``face_area_mm2``, ``fillet_mm``, ``indenter_length_mm``, ``target_dt_us`` ...)."""

    rate: float  # nominal compression rate, 1/s (velocity = rate x D0)
    final_compression: float  # stop at this compression after preload
    preload: float = 0.2  # full-specimen indenter force that starts the test, N
    face_area: float = 19.6e-6  # indenter face area, m^2 (5 mm diameter)
    fillet: float = 0.2e-3  # indenter edge fillet radius, m
    indenter_length: float = 5e-3  # m (only its face and fillet touch the cord)
    indenter_friction: float = 0.1
    support_friction: float = 0.1
    target_dt: float | None = None  # mass scaling target step, s (None: no scaling)
    mass_scaling: str = "initial"  # "initial": once at t = 0 | "dynamic": re-scaled every cycle
    output_step: float = 0.0025  # compression between history rows
    approach_ramp: float = 0.02  # velocity ramp-up time x v / D0 (first contact is no impact)
    formulation: str = "full"
    penalty_scale: float = 0.1

    def __post_init__(self) -> None:
        _check("rate_per_s", self.rate, 0.0 < self.rate <= 1e4, "(0, 1e4] 1/s")
        _check("final_compression", self.final_compression, 0.0 < self.final_compression < 0.95,
               "(0, 0.95)")
        _check("preload", self.preload, 0.0 < self.preload <= 10.0, "(0, 10] N")
        _check("face_area", self.face_area, 0.0 < self.face_area < 1e-3, "(0, 1e-3) m^2")
        _check("indenter_friction", self.indenter_friction, 0.0 <= self.indenter_friction <= 1.0,
               "[0, 1]")
        _check("support_friction", self.support_friction, 0.0 <= self.support_friction <= 1.0,
               "[0, 1]")
        _check("target_dt", self.target_dt,
               self.target_dt is None or 0.0 < self.target_dt <= 1e-3, "None or (0, 1e-3] s")
        _check("mass_scaling", self.mass_scaling, self.mass_scaling in MASS_SCALING,
               f"one of {MASS_SCALING}")
        _check("output_step", self.output_step, 0.0 < self.output_step <= 0.1, "(0, 0.1]")
        _check("formulation", self.formulation, self.formulation in FORMULATIONS,
               f"one of {FORMULATIONS}")
        _check("penalty_scale", self.penalty_scale, 0.0 < self.penalty_scale <= 0.5, "(0, 0.5]")
        _check("approach_ramp", self.approach_ramp, 0.0 < self.approach_ramp <= 0.2, "(0, 0.2]")
        radius = math.sqrt(self.face_area / math.pi)
        _check("fillet", self.fillet, 0.0 <= self.fillet < min(radius, 0.5 *
               self.indenter_length), f"[0, {min(radius, 0.5 * self.indenter_length):.4g}) m "
               "(the face radius or half the indenter length)")

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> IndentationSetup:
        """Setup from a flat unit-suffixed mapping; unknown keys raise, naming the key."""
        si = si_mapping(section)
        names = {f.name for f in fields(cls)}
        unknown = sorted(k for k, name in zip(section, si) if name not in names)
        if unknown:
            raise ValueError(f"indentation: unknown key(s) {unknown}")
        return cls(**si)


@dataclass(frozen=True)
class Travel:
    """Indenter travel u(t), m: the velocity rises from 0 to ``velocity`` as a half-cosine over
    ``ramp`` s, then stays constant (u = v (t - ramp / 2)), so the first contact is not an
    impact on the (mass-scaled) pia nodes."""

    velocity: float
    ramp: float

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        v, r = self.velocity, self.ramp
        early = v * (0.5 * t - r / (2.0 * np.pi) * np.sin(np.pi * np.minimum(t, r) / r))
        return np.where(t < r, early, v * (t - 0.5 * r))


@dataclass
class IndentationModel:
    """The assembled model: engine, the two rigid bodies and their contact pairs, geometry."""

    engine: Engine
    indenter: PrescribedBody
    travel: Travel
    indenter_pair: ContactPair
    support_pair: ContactPair
    depth0: float  # initial outer anterior-posterior depth, m
    velocity: float  # indenter speed, m/s
    factor: float  # model force -> full-specimen force

    def indenter_force(self) -> float:
        """Full-specimen force on the indenter at the last cycle, N (positive: cord pushes up)."""
        return self.factor * float(self.indenter_pair.force[1])

    def support_force(self) -> float:
        """Full-specimen force on the support at the last cycle, N (positive: cord pushes down)."""
        return -self.factor * float(self.support_pair.force[1])


def build_model(mesh, materials: Mapping[str, Mapping[str, Any]],
                setup: IndentationSetup) -> IndentationModel:
    """Engine with symmetry planes, the support plane and the indenter on the pia's outer nodes."""
    y_min, y_max = y_extent(mesh)
    depth0 = y_max - y_min
    velocity = setup.rate * depth0
    cylinder = FlatCylinder.from_face_area(setup.face_area, setup.indenter_length, setup.fillet)
    travel = Travel(velocity, setup.approach_ramp * depth0 / velocity)
    indenter = PrescribedBody(cylinder, (0.0, y_max, 0.0),
                              lambda t: np.array([0.0, -travel(t), 0.0]))
    support = fixed_support(mesh)
    outer = mesh.node_sets["outer"]
    pairs = [ContactPair(indenter, outer, setup.indenter_friction, setup.penalty_scale),
             ContactPair(support, outer, setup.support_friction, setup.penalty_scale)]
    engine = Engine(mesh, build_parts(mesh, materials, setup.formulation),
                    bcs=symmetry_bcs(mesh), contacts=pairs, bodies=[indenter, support],
                    target_dt=setup.target_dt,
                    dynamic_mass_scaling=setup.target_dt is not None
                    and setup.mass_scaling == "dynamic")
    return IndentationModel(engine, indenter, travel, pairs[0], pairs[1], depth0, velocity,
                            full_model_factor(mesh))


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
    meter = ContactImpulse(eng)
    pair = eng.contacts.index(model.indenter_pair)
    window = FORCE_WINDOW * model.depth0 / model.velocity
    history = deque([(0.0, 0.0)])  # (meter time, indenter impulse y), oldest first
    force, span = 0.0, 0.0
    while force < setup.preload:
        eng.cycle()
        meter.update()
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


def force_at(ds: xr.Dataset, compressions: Sequence[float], window: float = FORCE_WINDOW
             ) -> np.ndarray:
    """Indenter force (N, whole specimen) at the given compressions: the mean over a window of
    ``window`` compression centred on each, so the per-cycle chatter of the contact force (a
    node leaving and re-entering contact) does not decide a comparison; exact for a linear
    force. A window that does not fit inside the run raises, naming the compression."""
    c, force = ds["compression"].values, ds["indenter_force"].values
    half = 0.5 * window
    out = []
    for value in compressions:
        _check("compressions", value, c[0] <= value - half and value + half <= c[-1],
               f"[{c[0] + half:.3g}, {c[-1] - half:.3g}] (the run +- half the window)")
        grid = np.linspace(value - half, value + half, 41)
        out.append(np.interp(grid, c, force).mean())
    return np.array(out)


def excess_variation(ds: xr.Dataset, lo: float, hi: float) -> float:
    """Total variation of the force over compressions [lo, hi] divided by its net rise, minus 1.

    Zero for a force that rises monotonically; each contact jump (a node slipping past the
    indenter's edge, a node chattering on and off the face) adds twice its size. The measure of
    'contact instability' in the mesh study."""
    c, force = ds["compression"].values, ds["indenter_force"].values
    sel = (c >= lo) & (c <= hi)
    _check("compressions", (lo, hi), sel.sum() >= 3, "a range with at least 3 output rows")
    f = force[sel]
    rise = f[-1] - f[0]
    return float(np.abs(np.diff(f)).sum() / rise - 1.0) if rise > 0 else math.inf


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


def inertia_summary(ds: xr.Dataset, compression_min: float = 0.05) -> dict[str, float]:
    """Largest kinetic/internal ratio and |indenter - support| / indenter force above
    ``compression_min`` (the first rows after the preload trigger still carry its transient)."""
    sel = ds["compression"].values >= compression_min
    fi, fs = ds["indenter_force"].values[sel], ds["support_force"].values[sel]
    return {"max_kinetic_internal_ratio": float(ds["kinetic_internal_ratio"].values[sel].max()),
            "max_force_imbalance": float(np.max(np.abs(fi - fs)
                                                / np.maximum(fi, 1e-3 * fi.max())))}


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
        _check("rates", rate, rate in rates, f"one of the configured rates {sorted(rates)}")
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
    check = section["mass_scaling_check"]
    rate, less = check["rate_per_s"], check["target_dt_us"]
    scaled = add(section["mesh"], default, rate, rates[rate])
    _check("mass_scaling_check.target_dt_us", less,
           rates[rate] is not None and less < rates[rate],
           f"(0, {rates[rate]}) us: less scaling than the {rate:g} /s run")
    reference = add(section["mesh"], default, rate, less,
                    check["checkpoint_compression"] + CHECK_MARGIN)
    return Plan(runs, main, mesh_study, (scaled, reference))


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


def within_sd_limit(ds: xr.Dataset, curve: pd.DataFrame) -> float:
    """Largest experimental compression up to which the model force stays within the curve's
    mean +- SD (the paper's 'within one standard deviation ... up to 60%')."""
    c = curve["transverse_compression"].to_numpy()
    c = c[c <= ds["compression"].values[-1]]
    model = np.interp(c, ds["compression"].values, ds["indenter_force"].values)
    mean, sd = curve["force"].to_numpy()[:c.size], curve["force_sd"].to_numpy()[:c.size]
    outside = np.flatnonzero(np.abs(model - mean) > sd)
    return float(c[-1] if outside.size == 0 else c[max(outside[0] - 1, 0)])


def reproduction_rows(runs: Mapping[float, xr.Dataset], curves: Sequence[pd.DataFrame],
                      paper: Mapping[str, float]) -> list[dict]:
    """Rows of results/tables/reproduction.csv this case fills. ``runs``: rate -> dataset of the
    default reading on the study mesh; ``paper``: reported value (%) per quantity."""
    ds = next(iter(runs.values()))
    pia = ds["element_part"].values == list(ds["part"].values).index("pia")
    volume = ds["element_volume"].values
    rows = [row("pia_area_fraction", "indentation_0.13_mm", paper["pia_area_fraction"],
                100.0 * volume[pia].sum() / volume.sum(), "%",
                "pia share of the study mesh's volume (= of its cross-section: prismatic mesh)")]
    with_sd = {float(c["compression_rate"].iloc[0]): c for c in curves if "force_sd" in c}
    limits = [within_sd_limit(runs[r], with_sd[r]) for r in sorted(runs) if r in with_sd]
    have_all = len(limits) == len(runs)
    project = 100.0 * min(limits) if have_all else math.nan
    note = ("lowest over the rates of the largest compression with the model inside mean +- SD"
            if have_all else "needs digitised Fradet 2016 mean +- SD curves for every rate in "
            "data/experimental/indentation/ (none are bundled)")
    for quantity in ("indentation_within_one_sd_limit_compression",
                     "indentation_agreement_limit_compression",
                     "indentation_divergence_onset_compression"):
        rows.append(row(quantity, "all_rates", paper[quantity], project, "%", note))
    return rows
