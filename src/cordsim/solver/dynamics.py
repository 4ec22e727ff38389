"""The dynamic stage: cycle the engine to ``end_time`` (or until a ``stop`` condition holds),
record histories at the output rate and fields at chosen times, check the energy balance, and
return an :class:`xarray.Dataset`.

Energy bookkeeping (J, deformable body): internal = integrated stress power per part (includes
bulk viscosity), stored = the laws' w integrated over the reference volume, viscous dissipation =
internal - stored, hourglass = the spring energy of the reduced elements, external work = work of
everything that is not internal force (gravity, contact forces on the nodes, BC reactions).
balance error = kinetic + internal + hourglass - external work - mass-scaling work (the kinetic
energy of mass added during the run, :class:`cordsim.solver.engine.Engine`) - (its value at
t = 0). Contact and friction energies are those the contact pairs report (already inside the
external work).
History rows hold the energies and contact forces at t_n of the cycle that computed them; body
positions and velocities are read after the bodies advanced (t_{n+1}); fields are written at the
first t_{n+1} at or after each requested time, and at the ``frame_times`` among them a full
field frame (:mod:`cordsim.solver.field_frames`: stress, strain, strain rate, velocity). Each
row also carries the cumulative contact impulse and kick time
(:class:`cordsim.solver.contact.ContactImpulse`), so :func:`interval_mean_force` gives the exact
mean contact force between rows; with a ``strain_rate_interval`` the run also records each
element's sampled ("maximum mean") strain rate (:mod:`cordsim.solver.strain_rate`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import xarray as xr

from cordsim.solver.contact import ContactImpulse
from cordsim.solver.engine import Engine
from cordsim.solver.errors import SimulationError
from cordsim.solver.field_frames import VOIGT, frame, frame_variables
from cordsim.solver.model import RunSettings
from cordsim.solver.progress import Progress
from cordsim.solver.rigid import FreeBody
from cordsim.solver.strain_rate import SampledStrainRate


def _energies(eng: Engine) -> dict[str, np.ndarray | float]:
    out = eng.out
    hg = float(np.sum(out.hourglass))
    internal = np.array([np.sum(out.work[p.elems]) for p in eng.parts]) - np.array(
        [np.sum(out.hourglass[p.elems]) for p in eng.parts])
    stored = np.array([np.sum(out.stored[p.elems]) for p in eng.parts])
    return {"kinetic": eng.kinetic, "internal": internal, "stored": stored, "hourglass": hg,
            "external": eng.external_work, "mass_scaling": eng.mass_scaling_work,
            "added_mass": eng.added_mass}


class _Recorder:
    """Collects history rows and field snapshots while the engine runs."""

    def __init__(self, eng: Engine, settings: RunSettings,
                 strain_rate_interval: float | None = None) -> None:
        self.eng, self.settings = eng, settings
        self.impulse = ContactImpulse(eng.contacts, eng.last_step)
        self.strain_rate = (None if strain_rate_interval is None else SampledStrainRate(
            eng.hexes, eng.B, strain_rate_interval, eng.t, eng.x))
        self.rows: list[dict] = []
        self.next_out = eng.t
        self.field_times = sorted(settings.field_times)
        self.fields: list[tuple[float, np.ndarray]] = []
        self.frame_times = set(settings.frame_times)
        self.frames: list[tuple[float, dict[str, np.ndarray]]] = []
        self.take_fields()  # a field time at the start is the start state, as the sampler's t0
        self.e0: float | None = None
        self.e_max = 0.0

    def take_fields(self) -> None:
        """Record the displacement of every field time the engine has reached, and the full
        frame where that time is a frame time (at most one frame per state)."""
        eng = self.eng
        framed = bool(self.frames) and self.frames[-1][0] == eng.t
        while self.field_times and eng.t >= self.field_times[0] - 1e-12 * self.settings.end_time:
            requested = self.field_times.pop(0)
            self.fields.append((eng.t, eng.x - eng.X))
            if requested in self.frame_times and not framed:
                self.frames.append((eng.t, frame(eng)))
                framed = True

    def after_cycle(self) -> bool:
        """Record what this cycle owes; True if it wrote a history row."""
        eng, t = self.eng, self.eng.t_energy
        self.impulse.update(eng.dt_half)
        if self.strain_rate is not None:
            self.strain_rate.sample(eng.t, eng.x)
        self.take_fields()
        # rows only where every node and element is at one time (subcycling: macro times)
        if not eng.synchronized or t < self.next_out - 1e-12 * self.settings.end_time:
            return False
        self.next_out += self.settings.output_interval
        e = _energies(eng)
        total = (e["kinetic"] + float(np.sum(e["internal"])) + e["hourglass"] - e["external"]
                 - e["mass_scaling"])
        if self.e0 is None:
            self.e0 = total
        balance = total - self.e0
        # the energy scale: the body's energies and the free rigid bodies' kinetic energy, which
        # contact hands over to it (a pellet's energy at impact, before the body holds any)
        bodies = sum(b.kinetic_energy for b in eng.bodies if isinstance(b, FreeBody))
        self.e_max = max(self.e_max, e["kinetic"], float(np.sum(e["internal"])), abs(e["external"]),
                         bodies)
        if self.e_max > 0 and abs(balance) > self.settings.energy_tolerance * self.e_max:
            raise SimulationError(f"energy balance error {balance:.4g} J exceeds "
                                  f"{self.settings.energy_tolerance:g} x max energy "
                                  f"{self.e_max:.4g} J", time=t)
        e["balance"] = balance
        e["contact_force"] = [np.array(p.force, dtype=float) for p in eng.contacts]
        e["contact_energy"] = [float(p.contact_energy) for p in eng.contacts]
        e["friction"] = [float(p.friction_dissipation) for p in eng.contacts]
        e["penalty_release"] = [float(p.penalty_release) for p in eng.contacts]
        e["contact_impulse"] = self.impulse.impulse.copy()
        e["kick_time"] = self.impulse.time
        e["body_position"] = [np.array(b.position, dtype=float) for b in eng.bodies]
        e["body_velocity"] = [np.array(b.velocity, dtype=float) for b in eng.bodies]
        e["time"], e["dt"] = t, eng.dt_half
        self.rows.append(e)
        return True


def run_dynamic(eng: Engine, settings: RunSettings, strain_rate_interval: float | None = None,
                stop: Callable[[Mapping[str, Any]], bool] | None = None) -> xr.Dataset:
    """Run the dynamic stage from the engine's current state; returns the results dataset.
    ``strain_rate_interval`` (s): also record the sampled strain rate over that interval.
    ``stop(row)``: called with each new history row (keys as the recorder's: ``time``,
    ``body_velocity``, ``contact_force``, ...); True ends the run there, before ``end_time``
    (a termination sensor)."""
    rec = _Recorder(eng, settings, strain_rate_interval)
    prog = Progress(settings.end_time, settings.progress, label="dynamic",
                    open_end=stop is not None)
    c_start = eng.cycles
    while eng.t < settings.end_time * (1.0 - 1e-12):
        if eng.cycles - c_start >= settings.max_cycles:
            raise SimulationError(f"max_cycles = {settings.max_cycles} reached", time=eng.t)
        eng.cycle()
        wrote = rec.after_cycle()
        prog.update(eng.cycles, eng.t)
        if wrote and stop is not None and stop(rec.rows[-1]):
            break
    prog.update(eng.cycles, eng.t, force=True)
    return to_dataset(eng, rec)


def _stack(rows: list[dict], key: str, shape: tuple[int, ...]) -> np.ndarray:
    return np.array([np.asarray(r[key], dtype=float).reshape(shape) for r in rows])


def interval_spans(ds: xr.Dataset) -> np.ndarray:
    """Kick time (s) each history row's impulse covers since the previous row (the first row:
    since the stage start, so a dataset with leading rows dropped stays consistent)."""
    return np.diff(ds["kick_time"].values, prepend=0.0)


def interval_mean_force(ds: xr.Dataset) -> np.ndarray:
    """Mean contact force on each body over each row's span (:func:`interval_spans`),
    (time, pair, 3) N: the impulse difference over the kick-time difference."""
    impulse = ds["contact_impulse"].values
    d_impulse = np.diff(impulse, axis=0, prepend=np.zeros((1,) + impulse.shape[1:]))
    return d_impulse / interval_spans(ds)[:, None, None]


def to_dataset(eng: Engine, rec: _Recorder) -> xr.Dataset:
    """Histories, per-element maxima and fields as a dataset with units and long names."""
    rows = rec.rows
    npairs, nbodies, nparts = len(eng.contacts), len(eng.bodies), len(eng.parts)
    xyz = ["x", "y", "z"]
    h = {
        "dt": (("time",), _stack(rows, "dt", ()), "s", "time step"),
        "kinetic_energy": (("time",), _stack(rows, "kinetic", ()), "J",
                           "kinetic energy of the deformable body"),
        "internal_energy": (("time", "part"), _stack(rows, "internal", (nparts,)), "J",
                            "internal energy (integrated stress power)"),
        "stored_energy": (("time", "part"), _stack(rows, "stored", (nparts,)), "J",
                          "elastic stored energy"),
        "hourglass_energy": (("time",), _stack(rows, "hourglass", ()), "J", "hourglass energy"),
        "external_work": (("time",), _stack(rows, "external", ()), "J",
                          "work of external forces, contact and reactions on the nodes"),
        "mass_scaling_work": (("time",), _stack(rows, "mass_scaling", ()), "J",
                              "kinetic energy of the mass added by dynamic mass scaling"),
        "added_mass": (("time",), _stack(rows, "added_mass", ()), "kg",
                       "mass added by mass scaling (this model)"),
        "energy_balance_error": (("time",), _stack(rows, "balance", ()), "J",
                                 "kinetic + internal + hourglass - external work - mass-scaling "
                                 "work - initial"),
        "contact_force": (("time", "pair", "component"),
                          _stack(rows, "contact_force", (npairs, 3)), "N",
                          "contact force on the rigid body"),
        "contact_energy": (("time", "pair"), _stack(rows, "contact_energy", (npairs,)), "J",
                           "contact (penalty) energy"),
        "friction_dissipation": (("time", "pair"), _stack(rows, "friction", (npairs,)), "J",
                                 "friction dissipation"),
        "penalty_release": (("time", "pair"), _stack(rows, "penalty_release", (npairs,)), "J",
                            "penalty energy released by stiffness falls (the step grew above "
                            "the pair's reference step)"),
        "contact_impulse": (("time", "pair", "component"),
                            _stack(rows, "contact_impulse", (npairs, 3)), "N s",
                            "cumulative impulse of the contact force on the rigid body since the "
                            "stage start (sum of leapfrog kicks dt_n F_n)"),
        "kick_time": (("time",), _stack(rows, "kick_time", ()), "s",
                      "sum of the leapfrog kicks dt_n since the stage start (the span of "
                      "contact_impulse)"),
        "body_position": (("time", "body", "component"),
                          _stack(rows, "body_position", (nbodies, 3)), "m",
                          "rigid body reference point position"),
        "body_velocity": (("time", "body", "component"),
                          _stack(rows, "body_velocity", (nbodies, 3)), "m/s",
                          "rigid body velocity"),
    }
    data = {k: xr.Variable(d, v, {"units": u, "long_name": ln}) for k, (d, v, u, ln) in h.items()}
    data["viscous_dissipation"] = xr.Variable(
        ("time", "part"), data["internal_energy"].values - data["stored_energy"].values,
        {"units": "J",
         "long_name": "viscous dissipation (internal - stored, incl. bulk viscosity)"})
    data["max_effective_strain_rate"] = xr.Variable(
        ("element",), eng.out.rate_max.copy(),
        {"units": "1/s", "long_name": "time max of the per-cycle instantaneous effective strain "
         "rate sqrt(2/3 D':D') at the element centre"})
    sampler = rec.strain_rate
    if sampler is not None:
        data["max_sampled_strain_rate"] = xr.Variable(("element",), sampler.max_rate.copy(), {
            "units": "1/s", "sampling_interval_s": sampler.interval, "samples": sampler.samples,
            "long_name": "maximum mean strain rate: time max of sqrt(2/3 dev(dE):dev(dE)) / dt, "
            "dE the increment of the element-mean Hencky strain ln U over each sampling interval "
            f"dt of {sampler.interval * 1e6:.4g} us"})
    data["max_principal_strain"] = xr.Variable(
        ("element",), eng.out.strain_max.copy(),
        {"units": "1", "long_name": "time max of max principal engineering strain (lambda - 1)"})
    data["element_part"] = xr.Variable(("element",), eng.part_of.astype(np.int64),
                                       {"units": "1", "long_name": "part index of each element"})
    data["element_volume"] = xr.Variable(("element",), eng.V0.copy(),
                                         {"units": "m3", "long_name": "reference element volume"})
    data["displacement"] = xr.Variable(
        ("field_time", "node", "component"),
        np.array([u for _, u in rec.fields]).reshape(len(rec.fields), eng.X.shape[0], 3),
        {"units": "m", "long_name": "nodal displacement at field_time"})
    frames = {}
    if rec.settings.frame_times:
        data |= frame_variables([f for _, f in rec.frames], eng.X.shape[0], eng.hexes.shape[0])
        frames = {"frame_time": ("frame_time", np.array([t for t, _ in rec.frames], dtype=float),
                                 {"units": "s", "long_name": "field output frame time"}),
                  "voigt": ("voigt", list(VOIGT))}
    coords = {"time": ("time", _stack(rows, "time", ()), {"units": "s", "long_name": "time"}),
              "field_time": ("field_time", np.array([t for t, _ in rec.fields], dtype=float),
                             {"units": "s", "long_name": "field output time"}),
              "part": ("part", list(eng.part_names)), "component": ("component", xyz),
              **frames}
    return xr.Dataset(data, coords=coords, attrs={
        "added_mass_kg": eng.added_mass, "cycles": eng.cycles,
        "formulations": ",".join(p.spec.formulation for p in eng.parts)})
