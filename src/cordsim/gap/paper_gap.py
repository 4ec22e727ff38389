"""The paper's own gap as evidence: which candidates can produce it, and with what parameters.

No experimental curves are public, so the evidence is what the paper reports of the gap
(data/paper/reported.csv): the simulated unloading is 60% shorter than the experiment's (the
experiment's unloading is 1 / (1 - 0.60) = 2.5 times the model's), the maximum deformation is
within 7% of the experiment, and the indentation model is stiffer than the experiment above
60% compression while within one SD below it. Through each candidate's impact emulators (at the
nominal nuisances) the effect's range is searched for the values closest to those targets; a
candidate is *consistent* when at some values in its range the unloading ratio reaches the
target within ``ratio_tolerance`` while every pellet's maximum deformation stays within 7% of the
baseline's, and -- where the library has indentation cases -- the force above the split is
lower than the baseline's and below it within ``force_tolerance``. The indentation evidence
covers the experiments' range only (``max_compression``, the indentation case's final
compression): a library indented further (to separate pia tearing from cord damage) is not
compared with the paper beyond it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import qmc

from cordsim.analysis import split_phases, until_return
from cordsim.gap.emulator import Emulator
from cordsim.gap.fit import Predictor, discretisation_key, model_for
from cordsim.gap.library import CHANNELS
from cordsim.gap.space import BASELINE
from cordsim.data.paper import reported_value


def targets(directory: str | Path | None = None) -> dict[str, float]:
    """Targets from data/paper/reported.csv: the unloading ratio experiment / model
    (1 / (1 - 0.60) = 2.5) and the maximum-deformation bound (0.07)."""
    short = reported_value("unloading_duration_shortfall", "mean", "%", directory)
    return {"unloading_ratio": 1.0 / (1.0 - short),
            "max_deformation_bound": reported_value("max_deformation_rel_diff_bound",
                                                    "all_pellets", None, directory)}


def unloading(x: np.ndarray, d: np.ndarray, sample_rate: float = 4500.0) -> float:
    """Unloading duration (s) of a trajectory by the paper's method at ``sample_rate``."""
    t = np.arange(0.0, x[-1], 1.0 / sample_rate)
    try:
        return split_phases(*until_return(t, np.interp(t, x, d))).durations["unloading"]
    except ValueError:
        return float("nan")


def assess(emulators: Mapping[tuple[str, str], Emulator], models: Sequence[str],
           nominal: Mapping[str, float], goal: Mapping[str, float], n_search: int = 256,
           seed: int = 0, ratio_tolerance: float = 0.2, split_compression: float = 0.6,
           force_tolerance: float = 0.1, max_compression: float = 1.0) -> list[dict[str, Any]]:
    """One row per model (a candidate, or a pair ``a+b`` predicted by superposition as the
    diagnosis does, :class:`cordsim.gap.fit.Predictor`, on the library mesh): consistent?, the
    values closest to the targets and what they give."""
    impact = sorted(c for (e, c) in emulators if e == BASELINE and c.startswith("impact_"))
    indent = sorted(c for (e, c) in emulators if e == BASELINE and c.startswith("indentation_"))
    base = {c: emulators[(BASELINE, c)].predict(nominal) for c in impact + indent}
    base_unl = {c: unloading(emulators[(BASELINE, c)].x, base[c]) for c in impact}
    library_mesh = {discretisation_key(ch): 0.0 for ch in CHANNELS}
    rows = []
    for name in models:
        model = model_for(name)
        pred = Predictor(model, emulators, (0.0, 0.0))
        dims = [d for e in model.effects for d in emulators[(e, impact[0])].dims if "." in d.key]
        u = qmc.LatinHypercube(d=len(dims), seed=seed).random(n_search)
        best = None
        for row in u:
            vals = {**nominal, **library_mesh,
                    **{d.key: d.from_unit(float(x)) for d, x in zip(dims, row)}}
            ratio, defo = [], []
            for c in impact:
                x, y = pred.curve(c, vals)
                ratio.append(unloading(x, y) / base_unl[c])
                defo.append(abs(y.max() / base[c].max() - 1.0))
            above, below = [], []
            for c in indent:
                x, y = pred.curve(c, vals)
                f = y / np.maximum(base[c], 1e-12)
                hi = (x >= split_compression) & (x <= max_compression)
                lo = (x > 0.1) & (x < split_compression)
                above.append(float(np.mean(f[hi])))
                below.append(float(np.max(np.abs(f[lo] - 1.0))))
            r = float(np.nanmean(ratio))
            miss = abs(r - goal["unloading_ratio"]) / goal["unloading_ratio"]
            ok = (miss <= ratio_tolerance and max(defo) <= goal["max_deformation_bound"]
                  and all(a < 1.0 for a in above)
                  and all(b <= force_tolerance for b in below))
            key = (not ok, miss)
            if best is None or key < best[0]:
                best = (key, {"model": name, "consistent": ok, "unloading_ratio": r,
                              "unloading_ratio_target": goal["unloading_ratio"],
                              "max_deformation_change_max": max(defo),
                              "indentation_force_ratio_above_split":
                                  float(np.mean(above)) if above else np.nan,
                              "indentation_force_change_below_split_max":
                                  float(max(below)) if below else np.nan,
                              "parameters": {d.key: vals[d.key] for d in dims},
                              "source": "virtual (emulated model) against reported numbers"})
        rows.append(best[1])
    return rows
