"""An emulator-level benchmark of the diagnosis' two decisions: the point decision (``cause``:
BIC with margins) against the probability rule (``answer``: :mod:`cordsim.gap.answer`).

Each synthetic case hides no effect, one candidate or (with pairs) two, its parameters drawn
uniformly in the library's unit cube; each case of the library (pellet, rate) gets its own
nuisances, uniform within their bounds, and a discretisation-mode amplitude uniform within
``discretisation_amplitude``. Its curves come from emulators fitted on all the library's runs
(design and validation), while the diagnosis uses those of the design runs only, so the data
differ from the diagnosis' emulators by about an emulator error; impact trials are sampled at
4,500 Hz up to the pellet's return with a timing offset (sd ``timing_offset_sd``), and every
sample gets white noise of ``noise_rel`` times the trial's peak
(:mod:`cordsim.gap.measurement`). The curves are the emulators',
not the finite-element model's: the benchmark says how the rules behave where the emulators are
right, not how the diagnosis does on simulated or measured experiments.

Command line (prints the table, writes the per-case rows)::

    python -m cordsim.gap.emulator_benchmark --library DIR --config A.yaml [B.yaml ...] \\
        --cases-per-level 50 --noise 0.0025 0.005 0.01 --seed 0 --out rows.csv
"""

from __future__ import annotations

import argparse
import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from cordsim.gap import blind, emulator, space
from cordsim.gap.diagnose import diagnose
from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.fit import Predictor, model_for
from cordsim.gap.library import Case
from cordsim.gap.measurement import Measurement, measure_trajectory, peak, timing_offset
from cordsim.gap.trials import Trial

Emulators = Mapping[tuple[str, str], emulator.Emulator]


@dataclass(frozen=True)
class SyntheticCase:
    """A synthetic data set: its name, hidden effects (``{effect: {parameter: value}}``), noise
    (share of each case's peak) and trials."""

    name: str
    effects: dict[str, dict[str, float]]
    noise_rel: float
    trials: tuple[Trial, ...]


def truth_models(candidates: Sequence[str], pairs: bool) -> list[str]:
    """The hidden models the cases cycle through: none, each candidate, each pair."""
    models = [space.BASELINE, *candidates]
    if pairs:
        models += ["+".join(p) for p in itertools.combinations(sorted(candidates), 2)]
    return models


def synthetic_case(name: str, model: str, truth_ems: Emulators, cases: Sequence[Case],
                   settings: DiagnosisSettings, noise_rel: float, n_trials: int,
                   timing_offset_sd: float, rng: np.random.Generator) -> SyntheticCase:
    """One case hiding ``model`` (the module docstring), its curves from ``truth_ems``."""
    pred = Predictor(model_for(model), truth_ems, settings.discretisation_amplitude)
    draw = {d.key: d.from_unit(float(rng.uniform())) for d in pred.dims
            if "." in d.key or d.key.startswith(space.DISCRETISATION)}
    m = Measurement(timing_offset_sd_s=timing_offset_sd)
    trials = []
    for case in cases:
        values = {**draw, **{d.key: d.from_unit(float(rng.uniform())) for d in pred.dims
                             if d.key not in draw}}
        x, y = pred.curve(case.key, values)
        if case.channel == "impact":
            for k in range(n_trials):
                tau = timing_offset(m, rng)
                t, d = measure_trajectory(x, y, tau, noise_rel * peak(x, y, tau, m), m, rng)
                trials.append(Trial(case, str(k + 1), t, d, "virtual"))
        else:
            t, d = x[x > 0.0], y[x > 0.0]
            d = d + rng.normal(0.0, noise_rel * float(np.max(np.abs(y))), d.size)
            trials.append(Trial(case, "1", t, d, "virtual"))
    effects: dict[str, dict[str, float]] = {}
    for key, v in draw.items():
        if "." in key:
            effect, par = key.split(".", 1)
            effects.setdefault(effect, {})[par] = v
    return SyntheticCase(name, effects, noise_rel, tuple(trials))


def run(truth_ems: Emulators, diagnosis_ems: Emulators, checks: Mapping[str, Mapping[str, Any]],
        settings: DiagnosisSettings, noise_levels: Sequence[float], cases_per_level: int,
        seed: int, n_trials: int = 2, timing_offset_sd: float = 0.1e-3) -> pd.DataFrame:
    """Per synthetic case (``cases_per_level`` per noise level, cycling through
    :func:`truth_models`), the diagnosis' cause and answer scored against the truth
    (:mod:`cordsim.gap.blind`'s scoring)."""
    cases = sorted({Case.from_key(c) for _, c in diagnosis_ems}, key=lambda c: c.key)
    models = truth_models(settings.candidates, settings.pairs)
    rng = np.random.default_rng(seed)
    rows = []
    for noise, i in itertools.product(noise_levels, range(cases_per_level)):
        model = models[i % len(models)]
        case = synthetic_case(f"n{noise:g}_{i:03d}", model, truth_ems, cases, settings, noise,
                              n_trials, timing_offset_sd, rng)
        rep = diagnose(list(case.trials), diagnosis_ems, settings, checks)
        truth = {"effects": case.effects, "label": model}
        rows.append({**blind.score_case(case.name, truth, rep), "noise_rel": noise,
                     "point_wrong_single": blind.wrong_single(case.effects, rep.cause),
                     "gap_calibration": rep.shrinkage.before.calibration.total_rel_rms,
                     "source": "emulator-level synthetic"})
    return pd.DataFrame(rows)


def table(rows: pd.DataFrame) -> pd.DataFrame:
    """Counts before (the point decision) and after (the probability rule), per noise level and
    over all: cases, wrong single causes, correct, correct_set, partial, none, unexplained."""
    out = []
    for level, g in [*rows.groupby("noise_rel"), ("all", rows)]:
        for rule, answer, outcome, wrong in (
                ("point (before)", "cause", "outcome", "point_wrong_single"),
                ("probability (after)", "answer", "answer_outcome", "wrong_single")):
            out.append({"noise_rel": level, "rule": rule, "cases": len(g),
                        "wrong_single": int(g[wrong].sum()),
                        **{k: int((g[outcome] == k).sum())
                           for k in ("correct", "correct_set", "partial")},
                        "none": int((g[answer] == space.BASELINE).sum()),
                        "unexplained": int((g[answer] == "unexplained").sum())})
    return pd.DataFrame(out)


def development_emulators(library: str, config: Sequence[str]
                           ) -> tuple[Emulators, Emulators, dict[str, Any], DiagnosisSettings]:
    """(truth emulators: fitted on the design and validation runs, diagnosis emulators: the
    design runs only, their checks, the diagnosis settings) of a library folder and its
    configuration files: what an emulator-level benchmark draws from and diagnoses with."""
    from cordsim.gap import pipeline
    from cordsim.gap.diagnose import emulators_from_library

    cfg = pipeline.load_config(config)
    lib = pipeline.load_library(library, cfg)
    opts = pipeline.emulator_options(cfg["gap"]["library"])
    bounds = pipeline.nuisance(cfg)
    ems, checks = emulators_from_library(lib, bounds, **opts)
    truth_ems, _ = emulators_from_library(lib, bounds, **opts, training=("d", "v"))
    return truth_ems, ems, checks, pipeline.diagnosis_settings(cfg)


def main(argv: Sequence[str] | None = None) -> None:

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--library", required=True)
    ap.add_argument("--config", nargs="+", required=True)
    ap.add_argument("--cases-per-level", type=int, default=50)
    ap.add_argument("--noise", type=float, nargs="+", default=[0.0025, 0.005, 0.01])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", required=True, help="CSV of the per-case rows")
    a = ap.parse_args(argv)
    truth_ems, ems, checks, settings = development_emulators(a.library, a.config)
    rows = run(truth_ems, ems, checks, settings, a.noise, a.cases_per_level, a.seed)
    rows.to_csv(a.out, index=False)
    print(table(rows).to_markdown(index=False))


if __name__ == "__main__":
    main()
