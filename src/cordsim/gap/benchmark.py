"""Scoring the benchmark of the gap diagnosis: what a perfect diagnosis answers for a case, how
an answer scores against it, and how well the stated probabilities are calibrated.

A case hides effects (none, candidates, or an effect outside the candidate list) in data whose
*oracle signal-to-noise* ``snr`` is known: the root mean square, over every sample of every
trial, of the true effect's change from the baseline on the same specimen (same nuisances, same
timing) divided by the noise's standard deviation. The oracle knows the specimen; a diagnosis
does not, so below ``VISIBLE_SNR`` no method can be asked to see the effect:

* expected ``none``: no hidden effect, or one the oracle cannot see (snr < ``VISIBLE_SNR``);
* expected ``unexplained``: a visible effect outside the candidate list (alone or with others);
* expected ``a`` or ``a+b``: visible candidates. Where the oracle also gives each hidden
  mechanism's own signal-to-noise (its change alone on the same specimen), a pair expects
  the mechanisms it sees at ``SEEN_SNR`` or above, or its more visible one when it sees
  neither: the oracle's rule for one effect, read per mechanism (a pair at snr 10 whose damage
  alone moves the curve by 0.3 noise sd expects the tear; naming the damage as well is not
  wrong, it is present).

An answer *asserts* its mechanisms (``a``, ``a+b``) or *offers* them (a set ``a|b``: one at
least). Outcome: ``correct`` (asserts every expected mechanism and nothing absent),
``correct_set`` (a set holding every expected mechanism), ``partial`` (asserts some of the
expected mechanisms and nothing absent, or a set holding some present mechanism), ``missed``
(``none`` or ``unexplained`` where mechanisms, or ``none`` where an outside effect, were
expected: nothing false is said) and ``wrong`` (an absent mechanism asserted, a set holding
no present mechanism, or any finding where ``none`` was expected). ``wrong_single``: a single
asserted cause that is absent, the worst output the tool can give.

Calibration is scored on the mechanism probabilities: for each case and candidate, the stated
P(a present) against whether ``a`` is in the expected answer (the truth as far as the data can
show it). :func:`reliability` bins them; :func:`brier` is their mean squared error, beside the
score of always stating the base rate (the climatological reference) and the answers' own
probabilities against their outcome.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from cordsim.gap.answer import SET_SEPARATOR, UNEXPLAINED  # noqa: E402
from cordsim.gap.blind import plot_confusion, wrong_single  # noqa: E402
from cordsim.gap.diagnosis import Diagnosis  # noqa: E402
from cordsim.gap.effects import CANDIDATES  # noqa: E402
from cordsim.gap.space import BASELINE  # noqa: E402

#: oracle signal-to-noise below which an effect counts as invisible (expected ``none``)
VISIBLE_SNR = 1.0
#: the stratum the benchmark's done-criterion is stated on ("the cases the oracle can see")
SEEN_SNR = 3.0
#: the contract columns of results/tables/gap_benchmark.csv, in order
COLUMNS = ("case", "truth", "snr", "expected", "answer", "probability", "outcome",
           "wrong_single", "source")
OUTCOMES = ("correct", "correct_set", "partial", "missed", "wrong")


def oracle_snr(changes: Sequence[np.ndarray], noise_sd: Sequence[float]) -> float:
    """RMS over all samples of each trial's effect change (effect minus baseline on the same
    specimen) over that trial's noise sd."""
    z = np.concatenate([np.asarray(c, float) / s for c, s in zip(changes, noise_sd)])
    return float(np.sqrt(np.mean(z * z))) if z.size else 0.0


def truth_label(effects: Collection[str]) -> str:
    """``none`` or the hidden effects joined by ``+`` (sorted)."""
    return "+".join(sorted(effects)) or BASELINE


def seen_mechanisms(effects: Mapping[str, Any], snr_by_effect: Mapping[str, float] | None
                    ) -> list[str]:
    """The hidden mechanisms a perfect diagnosis names (module docstring): with each one's own
    oracle snr, those at ``SEEN_SNR`` or above, else the most visible one; all without."""
    if not snr_by_effect or len(effects) < 2:
        return list(effects)
    seen = [e for e in effects if snr_by_effect[e] >= SEEN_SNR]
    return seen or [max(effects, key=lambda e: snr_by_effect[e])]


def expected_answer(effects: Mapping[str, Any], snr: float,
                    snr_by_effect: Mapping[str, float] | None = None) -> str:
    """What a perfect diagnosis answers (module docstring); ``snr_by_effect``: each hidden
    mechanism's own oracle snr, where the oracle gives it."""
    if not effects or snr < VISIBLE_SNR:  # NaN (no oracle): the truth alone decides
        return BASELINE
    if any(e not in CANDIDATES for e in effects):
        return UNEXPLAINED
    return truth_label(seen_mechanisms(effects, snr_by_effect))


def _members(answer: str) -> tuple[set[str], bool]:
    """(mechanisms, asserted: True for ``a``/``a+b``, False for a set ``a|b``)."""
    if SET_SEPARATOR in answer:
        return set(answer.split(SET_SEPARATOR)), False
    return set(answer.split("+")), True


def outcome(expected: str, answer: str, present: Collection[str] = ()) -> str:
    """correct, correct_set, partial, missed or wrong (module docstring); ``present``: hidden
    mechanisms beyond the expected ones (those the oracle sees too little of), which an answer
    may name without being wrong."""
    if answer == expected:
        return "correct"
    if expected == BASELINE:
        return "wrong"
    if answer in (BASELINE, UNEXPLAINED):
        return "missed"
    if expected == UNEXPLAINED:
        return "wrong"
    truth = set(expected.split("+"))
    hidden = truth | set(present)
    named, asserted = _members(answer)
    if asserted:
        if not named <= hidden:
            return "wrong"
        return "correct" if truth <= named else "partial"
    if truth <= named:
        return "correct_set"
    return "partial" if hidden & named else "wrong"


def score(case: str, effects: Mapping[str, Any], snr: float, report: Diagnosis,
          source: str, snr_by_effect: Mapping[str, float] | None = None) -> dict[str, Any]:
    """One contract row of a diagnosed case, with each hidden mechanism's own snr where the
    oracle gives it (``snr_by_effect``, as ``a:snr`` joined by ``;``) and each candidate's
    stated probability (``p_<candidate>``) for the calibration."""
    expected = expected_answer(effects, snr, snr_by_effect)
    answer, prob = report.answer.label, report.answer.probability
    row = {"case": case, "truth": truth_label(effects), "snr": float(snr),
           "expected": expected, "answer": answer,
           "probability": np.nan if prob is None else float(prob),
           "outcome": outcome(expected, answer, effects),
           "wrong_single": wrong_single(effects, answer), "source": source,
           "snr_by_mechanism": ";".join(f"{e}:{v:.3g}" for e, v in
                                        sorted((snr_by_effect or {}).items()))}
    for a, p in report.mechanism_probabilities.items():
        row[f"p_{a}"] = float(p)
    return row


def _events(rows: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """(stated P(a present), 1 where ``a`` is in the expected answer) per case and candidate."""
    p, o = [], []
    for col in (c for c in rows.columns if c.startswith("p_")):
        a = col[2:]
        for prob, exp in zip(rows[col], rows["expected"]):
            if np.isfinite(prob):
                p.append(prob)
                o.append(exp not in (BASELINE, UNEXPLAINED) and a in exp.split("+"))
    return np.asarray(p, float), np.asarray(o, float)


def brier(rows: pd.DataFrame) -> dict[str, float]:
    """Brier score of the mechanism probabilities, the base-rate reference, and that of the
    answers' probabilities against correct / correct_set."""
    p, o = _events(rows)
    out = {"events": int(p.size),
           "brier_mechanisms": float(np.mean((p - o) ** 2)) if p.size else np.nan,
           "brier_base_rate": float(np.mean((o.mean() - o) ** 2)) if p.size else np.nan}
    stated = rows[np.isfinite(rows["probability"])]
    hit = stated["outcome"].isin(["correct", "correct_set"]).to_numpy(float)
    out["answers_with_probability"] = int(len(stated))
    out["brier_answers"] = (float(np.mean((stated["probability"].to_numpy() - hit) ** 2))
                            if len(stated) else np.nan)
    return out


def reliability(rows: pd.DataFrame, n_bins: int = 10) -> pd.DataFrame:
    """Per bin of stated mechanism probability: events, mean stated, observed frequency."""
    p, o = _events(rows)
    edges = np.linspace(0.0, 1.0, n_bins + 1)
    k = np.clip(np.digitize(p, edges[1:-1]), 0, n_bins - 1)
    return pd.DataFrame([{"low": edges[i], "high": edges[i + 1], "events": int((k == i).sum()),
                          "stated": float(p[k == i].mean()) if (k == i).any() else np.nan,
                          "observed": float(o[k == i].mean()) if (k == i).any() else np.nan}
                         for i in range(n_bins)])


def strata(rows: pd.DataFrame, edges: Sequence[float] = (0.0, VISIBLE_SNR, SEEN_SNR, np.inf)
           ) -> pd.DataFrame:
    """Outcome counts per expected kind and snr stratum (``no oracle`` where the virtual
    experiments did not simulate it), and over all."""
    kind = rows["expected"].map(lambda e: e if e in (BASELINE, UNEXPLAINED) else "mechanism")
    band = pd.Series(pd.cut(rows["snr"], list(edges), right=False).astype(str),
                     index=rows.index).where(rows["snr"].notna(), "no oracle")
    out = []
    for (k, b), g in [*rows.groupby([kind, band], dropna=False), (("all", "all"), rows)]:
        out.append({"expected": k, "snr": b, "cases": len(g),
                    **{o: int((g["outcome"] == o).sum()) for o in OUTCOMES},
                    "wrong_single": int(g["wrong_single"].sum())})
    return pd.DataFrame(out)


def set_sizes(rows: pd.DataFrame, n_candidates: int) -> dict[str, int]:
    """The set answers (``a|b``) by number of members, and how many of them hold every one of
    the ``n_candidates``: such a set says there is an effect and nothing of which, and a
    ``correct_set`` of it is correct by construction."""
    sets = rows["answer"].dropna().astype(str)
    size = sets.str.split(SET_SEPARATOR, regex=False).str.len()
    size = size[size > 1]
    out = {f"sets of {k}": int((size == k).sum()) for k in sorted(size.unique())}
    out["sets of every candidate"] = int((size == n_candidates).sum())
    return out


def confusion(rows: pd.DataFrame) -> pd.DataFrame:
    """Counts of answers (columns) per expected answer (rows)."""
    return pd.crosstab(rows["expected"], rows["answer"])


def figure(rows: pd.DataFrame, title: str):
    """The confusion matrix (expected against answer) and the reliability curve of the stated
    mechanism probabilities, with the Brier scores."""
    rel, b = reliability(rows), brier(rows)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4))
    plot_confusion(a1, confusion(rows))
    hits = int(rows["outcome"].isin(["correct", "correct_set"]).sum())
    a1.set(xlabel="answer", ylabel="expected (withheld truth and oracle)",
           title=f"{hits} of {len(rows)} correct or a set holding the truth")
    a2.plot([0, 1], [0, 1], color="0.6", lw=1, label="perfect calibration")
    seen = rel[rel["events"] > 0]
    a2.plot(seen["stated"], seen["observed"], "o-", label="stated P(mechanism present)")
    for _, r in seen.iterrows():
        a2.annotate(str(int(r["events"])), (r["stated"], r["observed"]), fontsize=6,
                    textcoords="offset points", xytext=(3, 3))
    a2.set(xlim=(0, 1), ylim=(0, 1), xlabel="stated probability (bin mean)",
           ylabel="observed frequency",
           title=f"Brier {b['brier_mechanisms']:.3f} (base rate {b['brier_base_rate']:.3f})")
    a2.legend(fontsize=7, loc="upper left")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


__all__ = ["COLUMNS", "OUTCOMES", "SEEN_SNR", "VISIBLE_SNR", "brier", "confusion",
           "expected_answer", "figure", "oracle_snr", "outcome", "reliability", "score", "strata",
           "truth_label"]
