"""Which mechanisms a set of tests can tell apart, and which added test would: the
discrimination matrix of a library's emulators.

A *protocol* is a set of the library's cases (``impact_I``; ``impact_I`` + ``impact_II``;
``impact_I`` + ``indentation_r50`` ...). For every protocol, every candidate A hidden in the
data and every rival B (the other candidates and the baseline), ``n_draws`` synthetic data sets
hide A (:func:`cordsim.gap.emulator_benchmark.synthetic_case`: A's parameters uniform over the
library's range, each case's nuisances uniform within their bounds, white noise of
``noise_rel`` times each case's peak, timing offsets), and A and B are both fitted to all the
protocol's trials. The rival's BIC excess over the truth's says how strongly the data reject
it. A draw counts only when A is *detectable* there (the baseline's BIC exceeds A's by
``bic_margin``): data that cannot see the effect separate nothing. The pair is *separable* on
the protocol when the rival loses by more than ``bic_margin`` in at least ``required`` of the
detectable draws; against the baseline (``rival`` none) the share is that of all draws, the
protocol's detection rate of A. Each pair that the calibration protocol cannot separate gets a
recommendation: the smallest protocol of the library that does.

Emulator-level, as the benchmark is: the curves are the emulators', not the finite-element
model's, so the matrix says what the library's physics lets data at that noise separate. A
protocol the library has not simulated (a reloading impact, an indentation deeper than its
runs) cannot be assessed until its runs are in the library.

Command line (prints both tables, writes the matrix)::

    python -m cordsim.gap.discrimination --library DIR --config A.yaml [B.yaml ...] \\
        --out discrimination.csv

(noise, draws, seed and the required share from the configuration's ``gap.discrimination``).
"""

from __future__ import annotations

import argparse
import itertools
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.gap import space
from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.emulator_benchmark import Emulators, synthetic_case
from cordsim.gap.fit import Predictor, fit_model, model_for
from cordsim.gap.library import Case

#: share of the detectable draws in which the rival must lose for a pair to count as separable
REQUIRED = 0.9
#: the tables' ``source``: synthetic data from the emulators, never measurements
SOURCE = "emulator-level synthetic (virtual)"
COLUMNS = ["protocol", "truth", "rival", "n_draws", "n_detectable", "delta_bic_median",
           "separable_fraction", "separable"]


def protocols(cases: Sequence[str], calibration: Sequence[str]) -> list[tuple[str, ...]]:
    """The calibration cases, then the calibration cases with every combination of the other
    library cases added, fewest tests first."""
    base = tuple(sorted(calibration))
    others = sorted(set(cases) - set(base))
    return [tuple(sorted(base + extra)) for k in range(len(others) + 1)
            for extra in itertools.combinations(others, k)]


def _bics(protocol: tuple[str, ...], truth: str, models: Sequence[str], truth_ems: Emulators,
          ems: Emulators, settings: DiagnosisSettings, noise_rel: float, n_trials: int,
          timing_offset_sd: float, rng: np.random.Generator) -> dict[str, float]:
    """BIC of each of ``models`` fitted to one synthetic data set on ``protocol`` hiding
    ``truth``."""
    cases = [Case.from_key(c) for c in protocol]
    data = synthetic_case("draw", truth, truth_ems, cases, settings, noise_rel, n_trials,
                          timing_offset_sd, rng)
    bics = {}
    for name in models:
        pred = Predictor(model_for(name), ems, settings.discretisation_amplitude,
                         frozenset(protocol))
        bics[name] = fit_model(pred, list(data.trials), settings.tau_max, settings.n_starts,
                               settings.seed, identify=False,
                               specimen_margin=settings.specimen_extrapolation,
                               velocity_sd=settings.velocity_sd).bic
    return bics


def matrix(truth_ems: Emulators, ems: Emulators, settings: DiagnosisSettings,
           protocol_list: Sequence[tuple[str, ...]], noise_rel: float, n_draws: int, seed: int,
           n_trials: int = 2, timing_offset_sd: float = 0.1e-3,
           required: float = REQUIRED) -> pd.DataFrame:
    """One row per (protocol, truth, rival): the draws, how many were detectable, the median
    BIC excess of the rival over the truth on those, the share of them in which it exceeds
    ``settings.bic_margin`` (for the baseline rival: the share of all draws, the detection
    rate) and whether that share reaches ``required``. ``truth_ems`` make
    the data, ``ems`` fit it (as in :mod:`cordsim.gap.emulator_benchmark`)."""
    if not 0.0 < required <= 1.0:
        raise ValueError(f"required = {required!r} is out of range: allowed (0, 1]")
    if n_draws < 1:
        raise ValueError(f"n_draws = {n_draws!r} is out of range: allowed >= 1")
    candidates = list(settings.candidates)
    rng = np.random.default_rng(seed)
    rows = []
    for protocol, truth in itertools.product(protocol_list, candidates):
        draws = [_bics(protocol, truth, [space.BASELINE, *candidates], truth_ems, ems, settings,
                       noise_rel, n_trials, timing_offset_sd, rng) for _ in range(n_draws)]
        seen = [b for b in draws if b[space.BASELINE] - b[truth] > settings.bic_margin]
        for rival in (space.BASELINE, *(c for c in candidates if c != truth)):
            excess = np.array([b[rival] - b[truth] for b in seen])
            if rival == space.BASELINE:  # the detection rate, over every draw
                fraction = len(seen) / n_draws
            else:
                fraction = float(np.mean(excess > settings.bic_margin)) if seen else float("nan")
            rows.append({"protocol": "+".join(protocol), "truth": truth, "rival": rival,
                         "n_draws": n_draws, "n_detectable": len(seen),
                         "delta_bic_median": float(np.median(excess)) if seen else float("nan"),
                         "separable_fraction": fraction,
                         "separable": bool(seen) and bool(fraction >= required)})
    return pd.DataFrame(rows, columns=COLUMNS)


def recommend(table: pd.DataFrame, calibration: Sequence[str]) -> pd.DataFrame:
    """For each (truth, rival) of candidates that the calibration protocol does not separate,
    the smallest protocol of ``table`` that does (``add``: the cases it adds; empty, and
    ``protocol`` none, when no protocol of the library separates them)."""
    base = "+".join(sorted(calibration))
    size = {p: p.count("+") for p in table["protocol"].unique()}
    rows = []
    pairs = table[(table["protocol"] == base) & ~table["separable"]
                  & (table["rival"] != space.BASELINE)]
    for r in pairs.itertuples():
        options = table[(table["truth"] == r.truth) & (table["rival"] == r.rival)
                        & table["separable"]]
        best = min(options.itertuples(), key=lambda o: size[o.protocol], default=None)
        added = [] if best is None else sorted(set(best.protocol.split("+")) -
                                               set(calibration))
        rows.append({"truth": r.truth, "rival": r.rival, "on": base,
                     "separable_fraction_on": r.separable_fraction,
                     "protocol": "none" if best is None else best.protocol,
                     "add": "+".join(added),
                     "separable_fraction": np.nan if best is None else best.separable_fraction})
    return pd.DataFrame(rows, columns=["truth", "rival", "on", "separable_fraction_on",
                                       "protocol", "add", "separable_fraction"])


def from_library(library: Mapping[str, xr.Dataset], bounds: Mapping[str, tuple[float, float]],
                 emulator_options: Mapping[str, object], settings: DiagnosisSettings,
                 noise_rel: float, n_draws: int, seed: int, required: float = REQUIRED
                 ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(:func:`matrix`, :func:`recommend`) of a library's runs over every protocol of its cases
    (:func:`protocols`): the data from the emulators of all its runs, the fits through those
    of its design runs, as in the benchmark; both tables labelled with their ``source``."""
    from cordsim.gap.diagnose import emulators_from_library

    ems, _ = emulators_from_library(library, bounds, **emulator_options)
    truth_ems, _ = emulators_from_library(library, bounds, **emulator_options,
                                          training=("d", "v"))
    cases = sorted({c for _, c in ems})
    table = matrix(truth_ems, ems, settings, protocols(cases, settings.calibration), noise_rel,
                   n_draws, seed, required=required)
    rec = recommend(table, settings.calibration)
    return tuple(t.assign(source=SOURCE) for t in (table, rec))


def main(argv: Sequence[str] | None = None) -> None:
    from cordsim.gap import pipeline

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--library", required=True, help="folder of library runs (*.nc)")
    ap.add_argument("--config", nargs="+", required=True, help="configuration file(s), merged")
    ap.add_argument("--out", required=True, help="CSV of the matrix")
    a = ap.parse_args(argv)
    cfg = pipeline.load_config(a.config)
    d = cfg["gap"]["discrimination"]
    table, rec = from_library(pipeline.load_library(a.library, cfg), pipeline.nuisance(cfg),
                              pipeline.emulator_options(cfg["gap"]["library"]),
                              pipeline.diagnosis_settings(cfg), d["noise_rel"], d["n_draws"],
                              d["seed"], d["required"])
    table.to_csv(a.out, index=False)
    print(table.to_markdown(index=False, floatfmt=".3g"))
    print()
    print(rec.to_markdown(index=False, floatfmt=".3g"))


if __name__ == "__main__":
    main()
