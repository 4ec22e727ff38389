"""The simulation library: which runs the gap study needs, and one run reduced to its channel.

A *case* is one experimental condition: an impact pellet (channel ``impact``: pellet
displacement vs time from first contact) or an indentation rate (channel ``indentation``:
indenter force vs transverse compression). For each effect (and ``none``, the baseline) and case
the library holds a seeded Latin hypercube of runs over the effect's parameters and the simulated
nuisances (:mod:`cordsim.gap.space`), plus a separate validation design (another seed) that the
emulator never sees. Run names: ``<effect>__<case>__<design>_<k>`` with design ``d`` (training)
or ``v`` (validation), e.g. ``cord_damage__impact_I__d_003``. With ``library.refinement`` the
baseline's runs of a channel are repeated on a finer mesh (label ``refined``, the same points):
their difference is the discretisation mode a fit may add (:mod:`cordsim.gap.fit`), so that the
library mesh's discretisation error is not mistaken for an effect.

:func:`run_case` runs one point through the existing scenarios (:func:`run_impact`,
:func:`run_indentation`) with the effect applied by :func:`cordsim.gap.effects.apply`, the
friction and velocity replaced and the cross-section scaled by ``cord_scale`` (x and y of every
node: semi-axes and pia thickness alike), and keeps the channel on a fixed grid (``x``, ``y``).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from cordsim.gap import space
from cordsim.gap.effects import apply, support_settings
from cordsim.mesh import Mesh
from cordsim.scenarios import impact, impact_settings, indentation, indentation_settings

CHANNELS = ("impact", "indentation")
#: channel -> (abscissa name, unit, ordinate name, unit)
AXES = {"impact": ("time_from_contact", "s", "pellet_displacement", "m"),
        "indentation": ("transverse_compression", "1", "indenter_force", "N")}


@dataclass(frozen=True)
class Case:
    """One condition: ``channel`` and ``label`` (pellet name, or rate in 1/s as text)."""

    channel: str
    label: str

    def __post_init__(self) -> None:
        if self.channel not in CHANNELS:
            raise ValueError(f"case channel = {self.channel!r}; allowed: {CHANNELS}")

    @property
    def key(self) -> str:
        """``impact_I`` or ``indentation_r50``."""
        return f"impact_{self.label}" if self.channel == "impact" else f"indentation_r{self.label}"

    @classmethod
    def from_key(cls, key: str) -> Case:
        if key.startswith("impact_"):
            return cls("impact", key[len("impact_"):])
        if key.startswith("indentation_r"):
            return cls("indentation", key[len("indentation_r"):])
        raise ValueError(f"case {key!r}: allowed forms impact_<pellet>, indentation_r<rate>")

    @property
    def rate(self) -> float:
        return float(self.label)


def cases(section: Mapping[str, Any]) -> list[Case]:
    """Every case of ``gap.cases`` (``impact_pellets``, ``indentation_rates_per_s``)."""
    return ([Case("impact", p) for p in section["impact_pellets"]]
            + [Case("indentation", f"{r:g}") for r in section["indentation_rates_per_s"]])


def run_name(effect: str, case: Case, design: str, k: int) -> str:
    return f"{effect}__{case.key}__{design}_{k:03d}"


def plan(gap: Mapping[str, Any], effects: Sequence[str]) -> dict[str, dict[str, Any]]:
    """Run name -> ``{"effect", "case", "point", "mesh"}`` for every effect in ``effects``
    (``none`` included by the caller) and case of ``gap``: ``library.n_runs`` training points per
    effect (``library.n_baseline`` for ``none``; ``library.n_runs_by_effect`` overrides a
    candidate's, for one whose response is harder to emulate) and ``library.n_validation``
    validation points, on the channel's ``library.<channel>_mesh``; with
    ``library.refinement.<channel>_mesh``, the baseline's runs again on that mesh (``refined``)."""
    lib = gap["library"]
    refine = dict(lib.get("refinement") or {})
    unknown = sorted(set(refine) - {f"{ch}_mesh" for ch in CHANNELS})
    if unknown:
        raise ValueError(f"gap.library.refinement: unknown keys {unknown}; allowed: "
                         f"{[f'{ch}_mesh' for ch in CHANNELS]}")
    if refine and space.BASELINE not in effects:
        raise ValueError("gap.library.refinement repeats the baseline's runs: the library needs "
                         f"{space.BASELINE!r} among its effects")
    nuis = space.nuisance_bounds(gap["nuisance"])
    by_effect = dict(lib.get("n_runs_by_effect") or {})
    unknown = sorted(set(by_effect) - (set(effects) - {space.BASELINE}))
    if unknown:
        raise ValueError(f"gap.library.n_runs_by_effect: {unknown} are not candidates of this "
                         f"library; allowed: {sorted(set(effects) - {space.BASELINE})}")
    runs = {}
    for i, effect in enumerate(effects):
        for j, case in enumerate(cases(gap["cases"])):
            dims = space.dimensions(effect, nuis, case.channel)
            fixed = {k: v for k, v in space.fixed_nuisances(nuis).items()
                     if k not in {d.key for d in dims}}
            n_train = (lib["n_baseline"] if effect == space.BASELINE
                       else by_effect.get(effect, lib["n_runs"]))
            for design, n, seed in (("d", n_train, lib["seed"]),
                                    ("v", lib["n_validation"], lib["seed"] + 7919)):
                if n == 0:
                    continue
                u = space.design(dims, n, seed + 101 * i + 13 * j)
                for k, row in enumerate(u):
                    runs[run_name(effect, case, design, k)] = {
                        "effect": effect, "case": case.key,
                        "point": {**space.point(dims, row), **fixed},
                        "mesh": lib[f"{case.channel}_mesh"]}
    for name, run in list(runs.items()):
        mesh = refine.get(f"{Case.from_key(run['case']).channel}_mesh")
        if run["effect"] == space.BASELINE and mesh:
            if mesh == run["mesh"]:
                raise ValueError(f"gap.library.refinement: {mesh!r} is the library's own mesh; "
                                 "give a finer one")
            runs[space.REFINED + name.removeprefix(space.BASELINE)] = {
                **run, "effect": space.REFINED, "mesh": mesh}
    return runs


def scaled_mesh(mesh: Mesh, scale: float) -> Mesh:
    """The mesh with its cross-section (x, y) scaled by ``scale`` (the cord-dimension nuisance)."""
    if not 0.5 <= scale <= 1.5:
        raise ValueError(f"cord_scale = {scale}: allowed [0.5, 1.5]")
    nodes = mesh.nodes * np.array([scale, scale, 1.0])
    meta = dict(mesh.meta)
    for key in ("semi_axis_x", "semi_axis_y", "pia_thickness"):
        if key in meta:
            meta[key] = meta[key] * scale
    return dataclasses.replace(mesh, nodes=nodes, meta=meta)


#: per channel, the ``gap.library`` keys a single run of it reads (:func:`run_case`): the rest
#: (sizes, seeds, meshes) choose which runs there are, not what one run computes
RUN_SETTINGS = {"impact": ("grid_step_ms", "impact_window_ms"),
                "indentation": ("compression_step", "final_compression", "indentation_rates")}


def run_settings(lib: Mapping[str, Any], channels: Sequence[str] = tuple(RUN_SETTINGS)
                 ) -> dict[str, Any]:
    """The part of ``gap.library`` that a run of these channels reads (a workflow job's
    parameters: a change elsewhere in the section, or in another channel's keys, reruns no
    existing run)."""
    return {k: lib[k] for ch in channels for k in RUN_SETTINGS[ch]}


def grid(channel: str, settings: Mapping[str, Any]) -> np.ndarray:
    """The channel's fixed abscissa: times 0 .. ``impact_window_ms`` every ``grid_step_ms``
    (s), or compressions 0 .. ``final_compression`` every ``compression_step``."""
    if channel == "impact":
        step, end = settings["grid_step_ms"] * 1e-3, settings["impact_window_ms"] * 1e-3
    else:
        step, end = settings["compression_step"], settings["final_compression"]
    return np.arange(0.0, end + 0.5 * step, step)


def run_case(case: Case, mesh: Mesh, materials: Mapping[str, Mapping[str, Any]],
             point: Mapping[str, float], impact_section: Mapping[str, Any],
             indentation_section: Mapping[str, Any], settings: Mapping[str, Any]) -> xr.Dataset:
    """Simulate one library point and keep its channel on the grid (``x``, ``y``); the point,
    case and cost are attributes. ``settings``: the ``gap.library`` keys of the case's
    channel (:data:`RUN_SETTINGS`: its grid; indentation: also the per-rate ``target_dt_us``)."""
    effects, nuis = space.split_point(point)
    mats = apply(materials, effects) if effects else {k: dict(v) for k, v in materials.items()}
    mesh = scaled_mesh(mesh, nuis.get("cord_scale", 1.0))
    x = grid(case.channel, settings)
    if case.channel == "impact":
        common = dict(impact_section)
        # a pellet the study section leaves out
        if case.label not in [p["name"] for p in common["pellets"]]:
            if case.label not in impact_settings.PAPER_PELLETS:
                raise ValueError(f"gap.cases.impact_pellets: {case.label!r}; allowed: "
                                 f"{sorted(impact_settings.PAPER_PELLETS)}")
            common["pellets"] = [{"name": case.label,
                                  "face_area_mm2": impact_settings.PAPER_PELLETS[case.label] * 1e6}]
        st = impact_settings.settings_from_config(common)
        # no field frames: a library run is read for its trajectory only
        st = dataclasses.replace(st, friction=nuis["friction"], support_friction=nuis["friction"],
                                 field_output_interval=0.0, **support_settings(effects))
        pellet = impact_settings.pellet_from_config(common, case.label)
        pellet = dataclasses.replace(pellet, velocity=nuis["velocity_m_s"])
        ds = impact.run_impact(mesh, mats, pellet, st)
        t, d = ds.time_from_contact.values, ds.pellet_displacement.values
        if t[-1] < x[-1]:
            raise ValueError(f"gap.library.impact_window_ms = {1e3 * x[-1]:g}: longer than the "
                             f"run's {1e3 * t[-1]:.3g} ms after contact; allowed: <= that "
                             "(raise impact.end_time_ms or lower the window)")
        y = np.interp(x, t, d)
        cost = ds.attrs["total_wall_time_s"]
    else:
        if support_settings(effects):
            raise ValueError(f"case {case.key}: compliant_support is an impact-only effect (the "
                             "indentation's support stays rigid)")
        targets = {float(r["rate_per_s"]): r["target_dt_us"] for r in settings["indentation_rates"]}
        if case.rate not in targets:
            raise ValueError(f"gap.library.indentation_rates: no entry for rate {case.rate:g} /s;"
                             f" given: {sorted(targets)}")
        setup = indentation_settings.IndentationSetup.from_config({
            **indentation_section["model"], "rate_per_s": case.rate,
            "target_dt_us": targets[case.rate],
            "final_compression": settings["final_compression"] + 0.01})
        setup = dataclasses.replace(setup, indenter_friction=nuis["friction"],
                                    support_friction=nuis["friction"])
        ds = indentation.run_indentation(mesh, mats, setup, progress=False)
        y = np.interp(x, ds.compression.values, ds.indenter_force.values)
        cost = ds.attrs["wall_time_s"]
    xname, xunit, yname, yunit = AXES[case.channel]
    return xr.Dataset(
        {"y": ("x", y, {"units": yunit, "long_name": f"{yname} (virtual: model output)"})},
        coords={"x": ("x", x, {"units": xunit, "long_name": xname})},
        attrs={"case": case.key, "channel": case.channel, "point": json.dumps(dict(point)),
               "effects": json.dumps(effects), "wall_time_s": float(cost),
               "source": "virtual (simulation library)"})


def load_runs(datasets: Mapping[str, xr.Dataset]) -> dict[tuple[str, str, str], dict[str, Any]]:
    """Group library datasets by (effect, case, design): ``{"x", "Y" (n, m), "points"}``."""
    out: dict[tuple[str, str, str], dict[str, Any]] = {}
    for name in sorted(datasets):
        effect, case, tail = name.split("__")
        ds = datasets[name]
        entry = out.setdefault((effect, case, tail.split("_")[0]),
                               {"x": ds.x.values, "Y": [], "points": []})
        entry["Y"].append(ds.y.values)
        entry["points"].append(json.loads(ds.attrs["point"]))
    for entry in out.values():
        entry["Y"] = np.vstack(entry["Y"])
    return out
