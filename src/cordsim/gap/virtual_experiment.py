"""Virtual experiments with a hidden effect, for checking the diagnosis blind.

Trials are made by the full model (not the emulator) with the hidden effect(s) applied -- none,
a candidate, an effect outside the candidate list, or two at once -- on a mesh other than the
library's (so discretisation mismatch is part of the test, as with real data), with:

* specimen variability: each trial is its own specimen, its impact velocity ~ N(v0, sd), friction
  ~ U(nuisance bounds) and cross-section scale ~ N(1, sd), clipped to the nuisance bounds unless
  ``clip_specimens`` is off (specimens beyond the library's bounds, as real ones may be);
* the experiment's sampling (impact: 4,500 Hz from the detected first contact; indentation: every
  ``compression_step``), a timing offset per impact trial ~ N(0, sd) (the camera's first-contact
  frame), and Gaussian measurement noise, on the impact channel optionally correlated over
  ``noise_correlation_ms`` and digitised to ``quantum_mm`` (:mod:`cordsim.gap.measurement`);
  with ``velocity_measurement_sd_m_s``, each impact file gives its specimen's velocity as
  measured (the true one plus that sd of error), as high-speed video gives it;
* impact trials cut at the pellet's return (the first sample at or below zero after the peak);
  indentation: the mean force over the rate's specimens and its sd, one file per rate;
* with ``oracle``, every specimen also without the hidden effects: the truth's signal-to-noise.

Files follow the ``data/experimental/`` schema with ``source = virtual`` on every row
(``<out>/experiment/``); the truth (effects and values, every specimen's draw, offsets, noise,
mesh) goes to ``<out>/truth/truth.json``, which the diagnosis never reads.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cordsim.gap import space
from cordsim.gap.library import Case, run_case
from cordsim.gap.benchmark import oracle_snr
from cordsim.gap.measurement import Measurement, measure_trajectory, sampled
from cordsim.gap.trials import write_impact_trial, write_indentation_curve
from cordsim.io import write_json
from cordsim.mesh import Mesh


def _check(key: str, value: Any, ok: bool, allowed: str) -> None:
    if not ok:
        raise ValueError(f"gap.virtual.{key} = {value!r} is out of range; allowed: {allowed}")


@dataclass(frozen=True)
class VirtualSettings:
    """``gap.virtual`` in SI: trials per case, variability, noise, offsets, sampling."""

    n_trials: int = 3
    velocity_sd: float = 0.15
    scale_sd: float = 0.03
    noise_displacement: float = 20e-6
    noise_force: float = 0.02
    timing_offset_sd: float = 0.1e-3
    sample_rate: float = 4500.0
    noise_correlation: float = 0.0
    quantum: float = 0.0
    clip_specimens: bool = True
    oracle: bool = False
    velocity_measurement_sd: float | None = None

    def __post_init__(self) -> None:
        _check("n_trials", self.n_trials, 1 <= self.n_trials <= 50, "[1, 50]")
        _check("velocity_sd_m_s", self.velocity_sd, 0 <= self.velocity_sd <= 2, "[0, 2]")
        _check("scale_sd", self.scale_sd, 0 <= self.scale_sd <= 0.2, "[0, 0.2]")
        _check("noise_displacement_mm", self.noise_displacement * 1e3,
               0 <= self.noise_displacement <= 1e-3, "[0, 1]")
        _check("noise_force_N", self.noise_force, 0 <= self.noise_force <= 1, "[0, 1]")
        _check("timing_offset_sd_ms", self.timing_offset_sd * 1e3,
               0 <= self.timing_offset_sd <= 2e-3, "[0, 2]")
        _check("sample_rate_Hz", self.sample_rate, 100 <= self.sample_rate <= 1e6, "[100, 1e6]")
        _check("noise_correlation_ms", self.noise_correlation * 1e3,
               0 <= self.noise_correlation < 1e-2, "[0, 10)")
        _check("quantum_mm", self.quantum * 1e3, 0 <= self.quantum < 1e-3, "[0, 1)")
        sd = self.velocity_measurement_sd
        _check("velocity_measurement_sd_m_s", sd, sd is None or 0 <= sd <= 1, "null or [0, 1]")
        for key in ("clip_specimens", "oracle"):
            _check(key, getattr(self, key), isinstance(getattr(self, key), bool), "true or false")

    def measurement(self) -> Measurement:
        """The impact channel's measurement model."""
        return Measurement(self.noise_correlation, self.quantum, self.timing_offset_sd,
                           self.sample_rate)

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> VirtualSettings:
        keys = {"n_trials": "n_trials", "velocity_sd_m_s": "velocity_sd", "scale_sd": "scale_sd",
                "noise_displacement_mm": "noise_displacement", "noise_force_N": "noise_force",
                "timing_offset_sd_ms": "timing_offset_sd", "sample_rate_Hz": "sample_rate",
                "noise_correlation_ms": "noise_correlation", "quantum_mm": "quantum",
                "clip_specimens": "clip_specimens", "oracle": "oracle",
                "velocity_measurement_sd_m_s": "velocity_measurement_sd"}
        factor = {"noise_displacement_mm": 1e-3, "timing_offset_sd_ms": 1e-3,
                  "noise_correlation_ms": 1e-3, "quantum_mm": 1e-3}
        unknown = sorted(set(section) - set(keys) - {"impact_mesh", "indentation_mesh"})
        _check("keys", unknown, not unknown, f"{sorted(keys)}, impact_mesh, indentation_mesh")
        return cls(**{keys[k]: v * factor[k] if k in factor else v
                      for k, v in section.items() if k in keys})


def draw_effects(requested: Mapping[str, Mapping[str, float] | None], rng: np.random.Generator
                 ) -> dict[str, dict[str, float]]:
    """Hidden effect values: the given ones, and for every parameter not given a draw uniform in
    the sampled coordinate of its range (log-uniform for ranges of a decade or more)."""
    out = {}
    for name, given in requested.items():
        if name == space.BASELINE:
            continue
        dims = space.dimensions(name, {}, "impact")
        given = dict(given or {})
        pars = [p.name for p in space.effect_by_name(name).parameters]
        unknown = sorted(set(given) - set(pars))
        if unknown:
            raise ValueError(f"effect {name}: unknown parameter(s) {unknown}; allowed: {pars}")
        out[name] = {d.key.split(".", 1)[1]: given.get(d.key.split(".", 1)[1],
                                                        d.from_unit(rng.uniform()))
                     for d in dims}
    return out


def _specimen(rng: np.random.Generator, v0: float, nuisance: Mapping[str, tuple[float, float]],
              vs: VirtualSettings) -> dict[str, float]:
    def clip(key, value):
        lo, hi = nuisance[key]
        return float(min(max(value, lo), hi)) if vs.clip_specimens else float(value)
    lo, hi = nuisance["friction"]
    return {"velocity_m_s": clip("velocity_m_s", rng.normal(v0, vs.velocity_sd)),
            "friction": float(rng.uniform(lo, hi)),
            "cord_scale": clip("cord_scale", rng.normal(1.0, vs.scale_sd))}


def trial_ids(case: Case, n_trials: int) -> list[str]:
    """The trial ids :func:`generate` writes for a case (its trials' names are
    ``<case>#<id>``): one per specimen of an impact, one mean curve of an indentation rate."""
    return ([str(k + 1) for k in range(n_trials)] if case.channel == "impact"
            else [f"rate_{case.label}"])


def generate(out: str | Path, effects: Mapping[str, Mapping[str, float] | None], seed: int,
             case_list: Sequence[Case], meshes: Mapping[str, Mesh],
             materials: Mapping[str, Mapping[str, Any]], impact_section: Mapping[str, Any],
             indentation_section: Mapping[str, Any], library_settings: Mapping[str, Any],
             nuisance: Mapping[str, tuple[float, float]], vs: VirtualSettings) -> dict[str, Any]:
    """Write the trials of every case to ``out/experiment`` and the truth to ``out/truth``;
    returns the truth. ``meshes``: channel -> the mesh the trials are made on. With
    ``vs.oracle`` every specimen is also simulated without the hidden effects, and the truth
    holds the oracle's signal-to-noise (:func:`cordsim.gap.benchmark.oracle_snr`: the effect's
    change on the same specimens, at the same sampling, over the noise sd)."""
    out = Path(out)
    rng = np.random.default_rng(seed)
    hidden = draw_effects(effects, rng)
    flat = {f"{e}.{k}": v for e, vals in hidden.items() for k, v in vals.items()}
    v0 = float(impact_section["velocity_m_s"])
    truth: dict[str, Any] = {"source": "virtual", "seed": seed, "effects": hidden,
                             "label": "+".join(sorted(hidden)) or space.BASELINE,
                             "settings": asdict(vs), "meshes": {c: m.meta for c, m in
                                                                 meshes.items()},
                             "trials": []}
    changes, noise_sds = [], []  # the oracle's: the effect's change on the same specimens
    for case in case_list:
        curves, baselines = [], []
        for k in range(vs.n_trials):
            spec = _specimen(rng, v0, nuisance, vs)
            ds = run_case(case, meshes[case.channel], materials, {**flat, **spec},
                          impact_section, indentation_section, library_settings)
            x, y = ds.x.values, ds.y.values
            y0 = None
            if vs.oracle:
                y0 = (y if not hidden else run_case(
                    case, meshes[case.channel], materials, spec, impact_section,
                    indentation_section, library_settings).y.values)
            row = {"case": case.key, "trial": k + 1, **spec}
            if case.channel == "impact":
                m = vs.measurement()
                tau = float(rng.normal(0.0, vs.timing_offset_sd))
                t, noisy = measure_trajectory(x, y, tau, vs.noise_displacement, m, rng)
                measured = (None if vs.velocity_measurement_sd is None else
                            spec["velocity_m_s"] + rng.normal(0.0, vs.velocity_measurement_sd))
                write_impact_trial(out / "experiment" / "impact" / f"{case.label}_{k + 1:02d}.csv",
                                   case.label, k + 1, t, noisy, velocity=measured)
                row["timing_offset_s"] = tau
                row["measured_velocity_m_s"] = measured
                if y0 is not None:
                    changes.append(sampled(x, y, tau, m)[1] - np.interp(t - tau, x, y0, left=0.0))
                    noise_sds.append(vs.noise_displacement)
            else:
                curves.append(y)
                baselines.append(y0)
            truth["trials"].append(row)
        if curves:
            c = np.vstack(curves)
            keep = x > 0.0
            if vs.oracle:
                changes.append((c - np.vstack(baselines)).mean(axis=0)[keep])
                noise_sds.append(vs.noise_force)
            mean = c.mean(axis=0)[keep] + rng.normal(0.0, vs.noise_force, int(keep.sum()))
            sd = c.std(axis=0, ddof=1)[keep] if len(curves) > 1 else None
            write_indentation_curve(out / "experiment" / "indentation"
                                    / f"{trial_ids(case, 1)[0]}.csv",
                                    case.rate, x[keep], np.maximum(mean, 0.0), sd)
    if vs.oracle:
        truth["oracle_snr"] = oracle_snr(changes, noise_sds)
    write_json(truth, out / "truth" / "truth.json")
    return truth


def parse_params(items: Sequence[str], effect_names: Sequence[str]) -> dict[str, dict[str, float]]:
    """``K=V`` command-line values: ``param=value`` with one effect, ``effect.param=value`` with
    several; errors name the bad item and what is allowed."""
    out: dict[str, dict[str, float]] = {e: {} for e in effect_names}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--params {item!r}: expected K=V (e.g. G=0.1)")
        key, text = item.split("=", 1)
        if "." in key:
            effect, par = key.split(".", 1)
        elif len(effect_names) == 1:
            effect, par = effect_names[0], key
        else:
            raise ValueError(f"--params {item!r}: with several effects write effect.param=value")
        if effect not in out:
            raise ValueError(f"--params {item!r}: effect {effect!r} is not among --effect "
                             f"{list(effect_names)}")
        pars = {p.name: p for p in space.effect_by_name(effect).parameters}
        if par not in pars:
            raise ValueError(f"--params {item!r}: {effect} has no parameter {par!r}; allowed: "
                             f"{sorted(pars)}")
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"--params {item!r}: value {text!r} is not a number") from None
        p = pars[par]
        if not (math.isfinite(value) and p.low <= value <= p.high):
            raise ValueError(f"--params {item!r}: {effect}.{par} = {value:g} ({p.unit}) is out "
                             f"of range; allowed: [{p.low:g}, {p.high:g}]")
        out[effect][par] = value
    return out
