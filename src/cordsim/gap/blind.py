"""The blind suite: seeded virtual experiments with withheld effects, scored against their truth.

Each case of ``gap.blind.cases`` names its hidden effects (none, a candidate, an effect outside the
candidate list, or two at once; parameter values given or drawn with the seed). The workflow
makes its virtual data set, diagnoses it without the truth, and only then :func:`score_case`
opens the truth. Correct means: ``none`` for no effect, the candidate for a candidate,
``unexplained`` for an outside effect, the pair (``a+b``) for two candidates (one of the two
is counted as ``partial``). Both the point decision (``cause``, ``outcome``) and the
probability rule's answer (``answer``, ``answer_outcome``: also ``correct_set`` for a set
``a|b`` that holds the truth; ``wrong_single``: a single named cause that is absent) are
scored. :func:`summary` is the table results/tables/gap_blind.csv;
:func:`confusion` and :func:`figure` the confusion table and the shrinkage on held-out trials.
:func:`threshold_sweep` says how the outcome would change with ``gap_threshold`` (post hoc: a
threshold read off a suite must be checked on another suite's seeds before it is trusted).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from cordsim.gap.answer import SET_SEPARATOR, UNEXPLAINED  # noqa: E402
from cordsim.gap.decision import judge  # noqa: E402
from cordsim.gap.diagnosis import Diagnosis  # noqa: E402
from cordsim.gap.effects import CANDIDATES, OUTSIDE  # noqa: E402
from cordsim.gap.space import BASELINE  # noqa: E402


def truth_class(effects: Mapping[str, Any]) -> tuple[str, str]:
    """(class, expected cause) of a hidden-effect set: none / candidate / outside / combined."""
    names = sorted(effects)
    if not names:
        return "none", BASELINE
    if len(names) == 1:
        return (("candidate", names[0]) if names[0] in CANDIDATES else ("outside", "unexplained"))
    if all(n in CANDIDATES for n in names):
        return "combined", "+".join(names)
    return "combined_outside", "unexplained"


def _pair(name: str) -> str:
    return "+".join(sorted(name.split("+"))) if name not in (BASELINE, "unexplained") else name


def score_case(name: str, truth: Mapping[str, Any], report: Diagnosis,
               confirmation: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """One row of the suite's table; with the finite-element ``confirmation`` of its
    diagnosis (:func:`cordsim.gap.confirm.confirmation`) also the gaps from those runs
    (``fe_*``) and the held-out shrinkage they give."""
    cls, expected = truth_class(truth["effects"])
    cause = _pair(report.cause)
    outcome = point_outcome(cls, expected, cause)
    before, after = report.shrinkage.before, report.shrinkage.after
    row = {"case": name, "truth_class": cls, "truth": truth["label"], "expected": expected,
           "cause": cause, "best_candidate": _pair(report.best_candidate), "outcome": outcome,
           "gap_calibration_before": before.calibration.total_rel_rms,
           "gap_calibration_after": after.calibration.total_rel_rms,
           "gap_held_out_before": np.nan if before.held_out is None
           else before.held_out.total_rel_rms,
           "gap_held_out_after": np.nan if after.held_out is None
           else after.held_out.total_rel_rms,
           "source": "virtual"}
    if confirmation is not None:
        for part in ("calibration", "held_out"):
            c = confirmation.get(part, {})
            row[f"fe_gap_{part}_before"] = c.get("before", np.nan)
            row[f"fe_gap_{part}_after"] = c.get("after", np.nan)
        row["fe_held_out_shrinkage"] = confirmation.get("held_out", {}).get("shrinkage", np.nan)
    answer = report.answer.label
    row.update({"answer": _pair(answer), "answer_probability": report.answer.probability,
                "answer_outcome": answer_outcome(cls, expected, answer),
                "wrong_single": wrong_single(truth["effects"], answer)})
    top = next((r for r in report.ranking if _pair(r.model) == expected), None)
    if top is not None:  # the fitted values of the true model against the truth
        errs = []
        for eff, vals in truth["effects"].items():
            for par, v in vals.items():
                key = f"{eff}.{par}"
                if key in top.parameters:
                    p = next(q for q in {**CANDIDATES, **OUTSIDE}[eff].parameters
                             if q.name == par)
                    errs.append(abs(top.parameters[key] - v) / (p.high - p.low))
        row["true_model_delta_bic"] = top.delta_bic
        row["param_error_rel_range_max"] = max(errs) if errs else np.nan
    return row


def point_outcome(cls: str, expected: str, cause: str) -> str:
    """correct, partial (one of a pair's two) or wrong, for a cause (``a+b`` sorted)."""
    if cause == expected:
        return "correct"
    return "partial" if cls == "combined" and cause in expected.split("+") else "wrong"


def answer_outcome(cls: str, expected: str, answer: str) -> str:
    """:func:`point_outcome` for a definite answer; for a set (``a|b``): ``correct_set`` when it
    holds every true candidate, ``partial`` when it holds one of a pair's, else wrong."""
    if SET_SEPARATOR not in answer:
        return point_outcome(cls, expected, _pair(answer))
    members = set(answer.split(SET_SEPARATOR))
    truth = set(expected.split("+")) if cls in ("candidate", "combined") else set()
    if truth and truth <= members:
        return "correct_set"
    return "partial" if cls == "combined" and truth & members else "wrong"


def wrong_single(effects: Mapping[str, Any], answer: str) -> bool:
    """Whether the answer names a single cause that is absent from the hidden ``effects``."""
    single = answer not in (BASELINE, UNEXPLAINED) and not any(c in answer for c in "+|")
    return single and answer not in effects


def threshold_sweep(cases: Sequence[tuple[Mapping[str, Any], Diagnosis]],
                    thresholds: Sequence[float]) -> pd.DataFrame:
    """Per ``gap_threshold`` in ``thresholds``, the suite's outcome counts had the diagnoses used
    it ((truth, report) pairs; each report's other thresholds kept, its noise floor times
    ``noise_multiple`` included): correct, partial, wrong,
    ``false_findings`` (a cause other than none for no effect) and ``misses`` (none where an
    effect is hidden). Exact: the report holds the decision's inputs for every set of channels
    a decision may read (``scopes``), and none of them depends on the threshold."""
    rows = []
    for th in thresholds:
        count = {"correct": 0, "partial": 0, "wrong": 0, "false_findings": 0, "misses": 0}
        for truth, rep in cases:
            cls, expected = truth_class(truth["effects"])
            cause, _, _ = judge(rep.scopes, rep.threshold.channels, th, rep.settings)
            count[point_outcome(cls, expected, _pair(cause))] += 1
            count["false_findings"] += cls == "none" and cause != BASELINE
            count["misses"] += cls != "none" and cause == BASELINE
        rows.append({"gap_threshold": th, **count, "n_cases": len(cases),
                     "source": "virtual (post hoc on the blind suite's reports)"})
    return pd.DataFrame(rows)


def summary(rows: Sequence[Mapping[str, Any]]) -> pd.DataFrame:
    """The suite table, sorted by case, with a last row of rates per outcome."""
    df = pd.DataFrame(list(rows)).sort_values("case").reset_index(drop=True)
    return df


def confusion(df: pd.DataFrame) -> pd.DataFrame:
    """Counts of cause (columns) per expected answer (rows)."""
    return pd.crosstab(df["expected"], df["cause"])


def plot_confusion(ax, conf: pd.DataFrame) -> None:
    """A confusion table as a heat map with its counts written in."""
    ax.imshow(conf.values, cmap="Blues")
    ax.set_xticks(range(conf.shape[1]), conf.columns, rotation=45, ha="right", fontsize=7)
    ax.set_yticks(range(conf.shape[0]), conf.index, fontsize=7)
    for (i, j), v in np.ndenumerate(conf.values):
        ax.text(j, i, str(v), ha="center", va="center", fontsize=8)


def figure(df: pd.DataFrame):
    """Confusion table and held-out gap before / after per case (virtual data)."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    plot_confusion(a1, confusion(df))
    a1.set(xlabel="diagnosed cause", ylabel="expected (withheld truth)",
           title=f"{(df.outcome == 'correct').sum()} of {len(df)} correct")
    x = np.arange(len(df))
    a2.bar(x - 0.2, df.gap_held_out_before, 0.4, label="baseline (emulated)")
    a2.bar(x + 0.2, df.gap_held_out_after, 0.4, label="with the chosen model (emulated)")
    if "fe_gap_held_out_before" in df:
        a2.plot(x - 0.2, df.fe_gap_held_out_before, "kv", ms=4, label="baseline (FE runs)")
        a2.plot(x + 0.2, df.fe_gap_held_out_after, "k^", ms=4, label="chosen model (FE runs)")
    a2.set_xticks(x, df.case, rotation=60, ha="right", fontsize=7)
    a2.set(ylabel="held-out gap (relative RMS)", title="shrinkage on held-out trials")
    a2.legend(fontsize=7)
    fig.suptitle("Blind suite of the gap diagnosis on virtual experiments (not measured data)",
                 fontsize=9)
    fig.tight_layout()
    return fig
