"""The benchmark's development set: hundreds of cheap emulator-level cases, stratified by the
oracle signal-to-noise, with data that break the diagnosis' own assumptions.

Each case hides a model (none, a candidate, a pair, or the outside stand-in
``unloading_stretch``) at a target oracle signal-to-noise ``snr`` (:mod:`cordsim.gap.benchmark`).
Its effect parameters are drawn uniformly in the library's unit cube and its noise level is
then set so that the oracle sees exactly ``snr``; a draw whose noise would fall outside
``noise_rel_range`` (a data set far cleaner or noisier than a real one) is drawn again. A
pair's members also get their own oracle snr (each alone on the same specimens, over the same
noise), which the benchmark scores it by (:func:`cordsim.gap.benchmark.seen_mechanisms`). The
data are made beyond the library's assumptions:

* every trial is its own specimen, each nuisance drawn from a normal law centred in its library
  bounds with ``specimen_sd`` times their width as sd, unclipped (1/4: about 5% of the
  specimens lie beyond the bounds, as a velocity of 4.5 +- 0.15 m/s does beyond 4.2-4.8);
* one discretisation-mode amplitude per case (another mesh), uniform within the fit's bounds;
* with ``velocity_measurement_sd``, each trial's velocity as measured (the true one plus that
  sd of error), as the trial files of a rig with high-speed video give it;
* the noise of :mod:`cordsim.gap.measurement`: correlated over ``correlation_s``, digitised to
  ``quantum_m``, a trigger offset of sd ``timing_offset_sd_s``;
* the outside stand-in slows the unloading by a factor f in [1, ``max_stretch``]
  (y(t) = y0(t_peak + (t - t_peak) / f) after the peak), which softens the unloading as cord
  damage and pia tearing do, but is neither; its noise is drawn and f solved for the target
  snr. ``paper_gap`` is the stand-in at f = 2.5, the paper's own gap (the experiment's
  unloading 2.5 x the model's), at whatever snr its drawn noise gives.

The curves are emulators' (fitted on the design and validation runs), the diagnosis uses the
design runs' only: the set says how the rules behave on such data where the emulators are right;
the finite-element suite (``gap.benchmark``) says how the diagnosis does on simulated
experiments. Labelled ``emulator-level synthetic`` in every row.

Command line (prints the strata, the Brier scores and the reliability table)::

    python -m cordsim.gap.emulator_suite --library data/gap_library/medium \\
        --config config/config.yaml config/gap_medium.yaml --replicates 3 --seed 0 \\
        --out rows.csv
"""

from __future__ import annotations

import argparse
import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from cordsim.gap import benchmark, space
from cordsim.gap.diagnose import diagnose
from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.emulator_benchmark import Emulators, development_emulators
from cordsim.gap.fit import Predictor, model_for
from cordsim.gap.library import Case
from cordsim.gap.measurement import (Measurement, measure_trajectory, peak, sampled,
                                     timing_offset)
from cordsim.gap.trials import Trial

#: the outside stand-in's name (not a candidate: expected ``unexplained`` when visible)
STRETCH = "unloading_stretch"
#: the stand-in at the paper's unloading ratio
PAPER_GAP = "paper_gap"
PAPER_STRETCH = 2.5
SOURCE = "emulator-level synthetic"


@dataclass(frozen=True)
class SuiteSettings:
    """How the development cases are made (module docstring)."""

    snr_levels: tuple[float, ...] = (0.5, 1.0, 2.0, 5.0, 10.0)
    noise_rel_range: tuple[float, float] = (0.001, 0.02)
    specimen_sd: float = 0.25
    n_trials: int = 3
    max_stretch: float = 3.0
    #: a tracker's error drifting over ~2 frames, 10 um steps (a fifth of a 50 um pixel)
    measurement: Measurement = Measurement(correlation_s=0.5e-3, quantum_m=1e-5,
                                           timing_offset_sd_s=0.1e-3)
    max_draws: int = 30
    #: each trial's measured velocity: the true one plus this sd (None: not measured)
    velocity_measurement_sd: float | None = None


def stretch_unloading(x: np.ndarray, y: np.ndarray, factor: float) -> np.ndarray:
    """``y`` with its unloading (after the peak) slowed by ``factor``."""
    k = int(np.argmax(y))
    out = y.copy()
    out[k:] = np.interp(x[k] + (x[k:] - x[k]) / factor, x, y)
    return out


def models(candidates: Sequence[str]) -> list[str]:
    """The hidden models of the effect strata: each candidate, each pair, the stand-in."""
    pairs = ["+".join(p) for p in itertools.combinations(sorted(candidates), 2)]
    return [*candidates, *pairs, STRETCH]


def plan(candidates: Sequence[str], ss: SuiteSettings, replicates: int
         ) -> list[tuple[str, float]]:
    """(hidden model, target snr) per case: every effect model at every level, as many null
    cases as one level has effect cases and one paper-shaped case, ``replicates`` times."""
    effect = models(candidates)
    one = ([(m, s) for s in ss.snr_levels for m in effect]
           + [(space.BASELINE, 0.0)] * len(effect) + [(PAPER_GAP, np.nan)])
    return one * replicates


def _draw(pred: Predictor, rng: np.random.Generator
          ) -> tuple[dict[str, float], dict[str, dict[str, float]]]:
    """The case's effect parameters and discretisation amplitudes (unit-cube uniform), and its
    hidden candidates as a truth ``{effect: {parameter: value}}``."""
    draw = {d.key: d.from_unit(float(rng.uniform())) for d in pred.dims
            if "." in d.key or d.key.startswith(space.DISCRETISATION)}
    effects: dict[str, dict[str, float]] = {}
    for key, v in draw.items():
        if "." in key:
            e, par = key.split(".", 1)
            effects.setdefault(e, {})[par] = v
    return draw, effects


@dataclass
class _Specimens:
    """One draw's trials before the measurement: per trial its case, grid, baseline curve and
    trigger offset."""

    cases: list[Case]
    x: list[np.ndarray]
    y0: list[np.ndarray]
    taus: list[float]

    def amplitude(self, curves: Sequence[np.ndarray], m: Measurement,
                  measured: Sequence[np.ndarray] | None = None) -> float:
        """The oracle snr of ``curves`` (one per trial) at noise_rel 1: the noise scales with
        the peak of the curves ``measured`` (``curves`` themselves unless given)."""
        changes, peaks = [], []
        for x, y0, y, ym, tau in zip(self.x, self.y0, curves, measured or curves, self.taus):
            t, d = sampled(x, y, tau, m)
            changes.append(d - np.interp(t - tau, x, y0, left=0.0))
            peaks.append(peak(x, ym, tau, m))
        return benchmark.oracle_snr(changes, peaks)


def _specimens(base: Predictor, draw: Mapping[str, float], cases: Sequence[Case],
               ss: SuiteSettings, rng: np.random.Generator) -> tuple[_Specimens, list[dict]]:
    """Every trial's own specimen (nuisances normal around the bounds' centre, unclipped) and
    trigger offset."""
    sp, values_all = _Specimens([], [], [], []), []
    for case in cases:
        for _k in range(ss.n_trials):
            values = dict(draw)
            for d in base.dims:
                if d.key not in values:
                    values[d.key] = d.from_unit(float(rng.normal(0.5, ss.specimen_sd)))
            x, y0 = base.curve(case.key, values)
            tau = timing_offset(ss.measurement, rng)
            sp.cases.append(case)
            sp.x.append(x)
            sp.y0.append(y0)
            sp.taus.append(tau)
            values_all.append(values)
    return sp, values_all


def _stretch_for(sp: _Specimens, target: float, ss: SuiteSettings) -> float | None:
    """The unloading factor whose oracle snr at noise_rel 1 is ``target`` (bisection in
    [1, ``max_stretch``], the change growing with the factor), or None beyond its end."""
    def amp(f):
        return sp.amplitude([stretch_unloading(x, y0, f) for x, y0 in zip(sp.x, sp.y0)],
                            ss.measurement)
    lo, hi = 1.0, ss.max_stretch
    if amp(hi) < target:
        return None
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if amp(mid) < target else (lo, mid)
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class DevelopmentCase:
    """One development case: its trials, hidden effects (``{effect: {parameter: value}}``),
    oracle snr and noise level (share of each trial's peak), and for a pair each mechanism's
    own oracle snr (its change alone on the same specimens; empty otherwise)."""

    trials: list[Trial]
    effects: dict[str, dict[str, float]]
    snr: float
    noise_rel: float
    snr_by_effect: dict[str, float]


def make_case(name: str, hidden: str, snr: float, truth_ems: Emulators, cases: Sequence[Case],
              settings: DiagnosisSettings, ss: SuiteSettings, rng: np.random.Generator
              ) -> DevelopmentCase | None:
    """One case (module docstring): a candidate's noise level is solved for the target snr;
    the stand-in's noise is drawn and its factor solved; a null case's noise is drawn
    (log-uniform in the range). None when no draw in ``max_draws`` reaches the snr with noise
    in range (an effect whose every change is larger than the noisiest data can hide)."""
    model = space.BASELINE if hidden in (space.BASELINE, STRETCH, PAPER_GAP) else hidden
    pred = Predictor(model_for(model), truth_ems, settings.discretisation_amplitude)
    base = Predictor(model_for(space.BASELINE), truth_ems, settings.discretisation_amplitude)
    lo, hi = np.log(ss.noise_rel_range)
    for _ in range(ss.max_draws):
        draw, effects = _draw(pred, rng)
        sp, values = _specimens(base, draw, cases, ss, rng)
        if hidden == space.BASELINE:
            noise_rel, curves = float(np.exp(rng.uniform(lo, hi))), sp.y0
            break
        if hidden in (STRETCH, PAPER_GAP):
            noise_rel = float(np.exp(rng.uniform(lo, hi)))
            factor = (PAPER_STRETCH if hidden == PAPER_GAP
                      else _stretch_for(sp, snr * noise_rel, ss))
            if factor is not None:
                effects = {hidden: {"factor": factor}}
                curves = [stretch_unloading(x, y0, factor) for x, y0 in zip(sp.x, sp.y0)]
                if hidden == PAPER_GAP:
                    snr = sp.amplitude(curves, ss.measurement) / noise_rel
                break
            continue
        curves = [pred.curve(c.key, v)[1] for c, v in zip(sp.cases, values)]
        noise_rel = sp.amplitude(curves, ss.measurement) / snr
        if ss.noise_rel_range[0] <= noise_rel <= ss.noise_rel_range[1]:
            break
    else:
        return None
    m = ss.measurement
    trials = []
    for i, (case, x, y, tau) in enumerate(zip(sp.cases, sp.x, curves, sp.taus)):
        t, d = measure_trajectory(x, y, tau, noise_rel * peak(x, y, tau, m), m, rng)
        v = (values[i]["velocity_m_s"] + float(rng.normal(0.0, ss.velocity_measurement_sd))
             if ss.velocity_measurement_sd is not None and case.channel == "impact" else None)
        trials.append(Trial(case, str(i % ss.n_trials + 1), t, d, "virtual", v))
    by_effect = {e: sp.amplitude([Predictor(model_for(e), truth_ems,
                                            settings.discretisation_amplitude).curve(c.key, v)[1]
                                  for c, v in zip(sp.cases, values)], m, curves) / noise_rel
                 for e in effects} if len(effects) > 1 else {}
    return DevelopmentCase(trials, effects, 0.0 if hidden == space.BASELINE else snr, noise_rel,
                           by_effect)


def run(truth_ems: Emulators, diagnosis_ems: Emulators, checks: Mapping[str, Mapping[str, Any]],
        settings: DiagnosisSettings, ss: SuiteSettings, replicates: int, seed: int
        ) -> pd.DataFrame:
    """Every case of :func:`plan`, made, diagnosed and scored (contract rows + the noise, the
    point decision's cause, the calibration gap, its threshold and the answer's reason); a
    case :func:`make_case` cannot make is a row with outcome ``unreachable`` (left out of
    every score)."""
    cases = sorted({Case.from_key(c) for _, c in diagnosis_ems}, key=lambda c: c.key)
    cases = [c for c in cases if c.channel == "impact"]
    rng = np.random.default_rng(seed)
    rows = []
    for i, (hidden, snr) in enumerate(plan(settings.candidates, ss, replicates)):
        name = f"e{i:04d}_{hidden}" + ("" if np.isnan(snr) else f"_snr{snr:g}")
        made = make_case(name, hidden, snr, truth_ems, cases, settings, ss, rng)
        if made is None:
            rows.append({"case": name, "truth": hidden, "snr": snr, "outcome": "unreachable",
                         "source": SOURCE})
            continue
        rep = diagnose(made.trials, diagnosis_ems, settings, checks)
        rows.append({**benchmark.score(name, made.effects, made.snr, rep, SOURCE,
                                       made.snr_by_effect),
                     "noise_rel": made.noise_rel, "cause": rep.cause,
                     "gap_calibration": rep.shrinkage.before.calibration.total_rel_rms,
                     "threshold": rep.threshold.applied, "answer_reason": rep.answer.reason})
    return pd.DataFrame(rows)


def summarise(rows: pd.DataFrame, n_candidates: int) -> str:
    """The unreachable cases, the strata, the Brier scores, the set answers by size (of the
    diagnosis' ``n_candidates``) and the reliability table, as Markdown."""
    gone = rows[rows["outcome"] == "unreachable"]
    rows = rows[rows["outcome"] != "unreachable"]
    b = benchmark.brier(rows)
    return "\n\n".join([f"unreachable: {len(gone)} "
                        f"({', '.join(sorted(set(gone.truth + '@' + gone.snr.astype(str))))})",
                        benchmark.strata(rows).to_markdown(index=False),
                        " | ".join(f"{k} {v:.4g}" for k, v in b.items()),
                        " | ".join(f"{k}: {v}" for k, v in benchmark.set_sizes(
                            rows, n_candidates).items()),
                        benchmark.reliability(rows).to_markdown(index=False),
                        benchmark.confusion(rows).to_markdown()])


def main(argv: Sequence[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--library", required=True, help="a shipped library or results/gap/library")
    ap.add_argument("--config", nargs="+", required=True, help="the library's configuration")
    ap.add_argument("--replicates", type=int, default=1, help="times through the plan")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--velocity-sd", type=float, default=None,
                    help="give each trial its velocity as measured with this error sd (m/s)")
    ap.add_argument("--out", required=True, help="CSV of the per-case rows")
    a = ap.parse_args(argv)
    truth_ems, ems, checks, settings = development_emulators(a.library, a.config)
    rows = run(truth_ems, ems, checks, settings,
               SuiteSettings(velocity_measurement_sd=a.velocity_sd), a.replicates, a.seed)
    rows.to_csv(a.out, index=False)
    print(summarise(rows, len(settings.candidates)))


if __name__ == "__main__":
    main()
