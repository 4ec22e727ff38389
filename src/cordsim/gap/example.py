"""A diagnosis set beside the truth of the virtual experiment it diagnosed: the default run's
gap stage (the shipped example folder, examples/diagnose, through the shipped library), where
the answer can be checked because the hidden effect is known."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from cordsim.gap.benchmark import outcome, truth_label
from cordsim.gap.diagnosis import Diagnosis

SOURCE = "virtual"


def _gap(before: float, after: float) -> str:
    return f"{before:.4f} -> {after:.4f}"


def truth_table(report: Diagnosis, truth: Mapping[str, Any]) -> pd.DataFrame:
    """Rows (``quantity``, ``diagnosis``, ``truth``, ``source``) of a diagnosed virtual
    experiment against its ``truth.json`` (``effects``: effect -> parameter -> value): the
    answer and its outcome (:func:`cordsim.gap.benchmark.outcome`, the hidden effects being
    what a perfect diagnosis names), each mechanism's stated probability against whether it is
    hidden, the calibration and held-out gaps (relative RMS) before and after the shrinkage
    model, and that model's fitted effect parameters against the hidden values."""
    effects = truth["effects"]
    answer = report.answer
    prob = "" if answer.probability is None else f" (P = {answer.probability:.3f})"
    rows = [("answer", f"{answer.label}{prob}", truth_label(effects)),
            ("outcome", outcome(truth_label(effects), answer.label), "")]
    rows += [(f"P({a} present)", f"{p:.3f}", "hidden" if a in effects else "absent")
             for a, p in report.mechanism_probabilities.items()]
    shrink = report.shrinkage
    rows.append((f"calibration gap, baseline -> {shrink.model}",
                 _gap(shrink.before.calibration.total_rel_rms,
                      shrink.after.calibration.total_rel_rms), ""))
    if shrink.before.held_out is not None and shrink.after.held_out is not None:
        rows.append((f"held-out gap, baseline -> {shrink.model}",
                     _gap(shrink.before.held_out.total_rel_rms,
                          shrink.after.held_out.total_rel_rms), ""))
    fitted = next((r.parameters for r in report.ranking if r.model == shrink.model), {})
    for effect, params in effects.items():
        for name, value in params.items():
            key = f"{effect}.{name}"
            rows.append((key, f"{fitted[key]:.4g}" if key in fitted else "not fitted",
                         f"{value:.4g}"))
    return pd.DataFrame(rows, columns=["quantity", "diagnosis", "truth"]).assign(source=SOURCE)


__all__ = ["SOURCE", "truth_table"]
