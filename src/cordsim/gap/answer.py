"""The set-valued answer of the diagnosis: the mechanisms that the model probabilities support.

From the posterior model probabilities p_m (:mod:`cordsim.gap.evidence`), a mechanism's
presence probability is P(a) = sum of p_m over the models m that contain a. With the threshold
``name_probability`` (q):

* a single cause ``a`` is named when P(a) > q; two causes ``a+b`` (both present) when both
  exceed q (possible only with pair models, as q > 1/2);
* otherwise the answer is the smallest set S of candidates whose probability of holding a
  present mechanism, P(S) = sum of p_m over the effect models m that contain a member of S,
  exceeds q (the most probable such set among those of its size), written ``a|b`` ("a or b, or
  both": mechanisms these data do not tell apart);
* when no set exceeds q (the baseline itself holds more than 1 - q), ``unexplained``;
* a single cause becomes the set of it and its *rivals*: the other single candidates whose
  calibration BIC is less than ``bic_margin`` above its own (the margin by which a candidate
  must beat the baseline: a rival the data do not reject as strongly is not ruled out). The
  probabilities alone would name the cause: they carry each model's emulator error in its
  likelihood, so a rival that fits as well through a less exact emulator (pia tearing's, 1.5%
  of the peak) loses its probability without losing to the data.

``none`` and ``unexplained`` keep the meaning of the point decision
(:func:`cordsim.gap.decision.decide`): ``none`` when the calibration gap is within the
threshold; ``unexplained`` when no model *within* the answer (one that holds its mechanisms,
or for a set one of its members) explains the gap. The gates are read on those models, most
probable first, and the first that passes carries the answer: the probabilities rank the
models through their emulators' errors, and on data with two effects the most probable model
is often a single one that fits the calibration and not the held-out pellet, while the pair
within the same set predicts both. A model fails when it

* does not *resolve* the gap: removes no more of the calibration gap than ``emulator_margin``
  times its emulator's error there, nor of the held-out gap than that times its emulator's
  error on the held-out cases (a model fitted on one pellet that predicts another beyond its
  emulators' error has not fitted an emulator's error);
* or leaves more than ``residual_fraction`` of the calibration gap, or of the held-out gap,
  each or what noise and its emulator allow there (the threshold and the model's emulator
  error on those cases, in quadrature), where larger: a model that fits the calibration but
  predicts the held-out trials no better than halfway has not explained the gap, it has
  absorbed it (on emulator-level cases an unloading slowed 2.5-fold, the paper's gap, was
  fitted by cord damage and pia tearing at the ends of their ranges and left 70% of the
  held-out gap).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from cordsim.gap.fit import model_for
from cordsim.gap.space import BASELINE

if TYPE_CHECKING:  # cordsim.gap.diagnosis imports this module: a Diagnosis holds an Answer
    from cordsim.gap.diagnosis import RankingRow

UNEXPLAINED = "unexplained"
#: separates the members of a set answer (``cord_damage|pia_failure``)
SET_SEPARATOR = "|"


@dataclass(frozen=True)
class Answer:
    """The answer's label (``none``, ``unexplained``, ``a``, ``a+b``, ``a|b|...``), its
    mechanisms, kind (none, unexplained, single, pair, set), probability (P(a), P(a and b) as
    the pair model's share, P(S); the baseline's for none; None for unexplained), the model
    the gates are read on and the reason."""

    label: str
    members: tuple[str, ...]
    kind: str
    probability: float | None
    model: str | None
    reason: str


def mechanism_probabilities(model_probabilities: Mapping[str, float]) -> dict[str, float]:
    """P(a) for every mechanism of the models: the summed probability of the models with a."""
    out: dict[str, float] = {}
    for name, p in model_probabilities.items():
        for effect in model_for(name).effects:
            out[effect] = out.get(effect, 0.0) + p
    return dict(sorted(out.items()))


def set_probability(members: tuple[str, ...], model_probabilities: Mapping[str, float]) -> float:
    """P(S): the summed probability of the effect models holding a member of ``members``."""
    return sum(p for name, p in model_probabilities.items()
               if set(model_for(name).effects) & set(members))


def supported(model_probabilities: Mapping[str, float], name_probability: float
              ) -> tuple[str, tuple[str, ...], float, str] | None:
    """(kind, members, probability, the most probable model within them) of the answer the
    probabilities support (the module docstring), or None when no set of candidates exceeds
    ``name_probability``."""
    presence = mechanism_probabilities(model_probabilities)
    named = tuple(a for a, p in presence.items() if p > name_probability)
    if named:
        kind = "single" if len(named) == 1 else "pair"
        best = models_within(kind, named, model_probabilities)[0]
        prob = presence[named[0]] if kind == "single" else model_probabilities[best]
        return kind, named, prob, best
    for size in range(2, len(presence) + 1):
        sets = [(set_probability(s, model_probabilities), s)
                for s in itertools.combinations(sorted(presence), size)]
        prob, members = max(sets)
        if prob > name_probability:
            return "set", members, prob, models_within("set", members, model_probabilities)[0]
    return None


def models_within(kind: str, members: tuple[str, ...], model_probabilities: Mapping[str, float]
                  ) -> list[str]:
    """The effect models an answer admits, most probable first: those holding every member
    (single, pair) or at least one (set)."""
    def admits(name: str) -> bool:
        held = set(members) & set(model_for(name).effects)
        return held == set(members) if kind != "set" else bool(held)
    return sorted((n for n in model_probabilities if n != BASELINE and admits(n)),
                  key=lambda n: (-model_probabilities[n], n))


def label(kind: str, members: tuple[str, ...]) -> str:
    """``a``, ``a+b`` (both present) or ``a|b`` (one of them at least)."""
    return (SET_SEPARATOR if kind == "set" else "+").join(sorted(members))


def members_of(answer_label: str, kind: str) -> tuple[str, ...]:
    """The mechanisms of an answer from its label and kind (:func:`label` read back): none for
    ``none`` and ``unexplained``."""
    if kind in ("none", UNEXPLAINED):
        return ()
    return tuple(answer_label.split(SET_SEPARATOR if kind == "set" else "+"))


@dataclass(frozen=True)
class Gates:
    """What an answer's model is held against (the module docstring): the calibration gap,
    its applied threshold and the settings read."""

    gap: float
    threshold: float
    residual_fraction: float
    emulator_margin: float


def failed_gate(model: str, row: RankingRow, gates: Gates,
                held: tuple[float, float] | None, held_error: float) -> str | None:
    """Why ``model`` (its ranking row, whose ``resolved`` is the calibration's resolution test;
    its held-out gaps, baseline's and its own, and its emulator error on the held-out cases)
    does not explain the gap, or None when it does."""
    g, margin = gates, gates.emulator_margin
    if not (row.resolved or (held is not None and held[0] - held[1] > margin * held_error)):
        return (f"its model {model} removes no more of the calibration gap than "
                f"{margin} x its emulator's error ({row.emulator_error:.4f}), nor of the "
                f"held-out gap than {margin} x its error there ({held_error:.4f})")
    allowed = max(math.hypot(g.threshold, row.emulator_error), g.residual_fraction * g.gap)
    if row.calibration_rel_rms > allowed:
        return (f"its model {model} leaves {row.calibration_rel_rms:.4f} of {g.gap:.4f} (more "
                f"than residual_fraction {g.residual_fraction} and what noise and its emulator "
                f"allow, {allowed:.4f})")
    if held is not None:
        allowed = max(math.hypot(g.threshold, held_error), g.residual_fraction * held[0])
        if held[1] > allowed:
            return (f"its model {model} leaves {held[1]:.4f} of the held-out gap "
                    f"{held[0]:.4f} (more than residual_fraction {g.residual_fraction} and "
                    f"what noise and its emulator allow, {allowed:.4f})")
    return None


def decide_answer(point_cause: str, point_reason: str, gates: Gates,
                  model_probabilities: Mapping[str, float],
                  rows: Mapping[str, RankingRow],
                  held_gaps: Callable[[str], tuple[float, float] | None],
                  held_error: Callable[[str], float],
                  rivals: Callable[[str], tuple[str, ...]], name_probability: float) -> Answer:
    """The answer (the module docstring) from the point decision's cause and reason, the
    gates, the model probabilities, the ranking rows by model (``resolved``,
    ``calibration_rel_rms``, ``emulator_error``), the held-out gaps (baseline, model) of a
    model (None without held-out cases), a model's emulator error on the held-out cases and a
    single cause's rivals (:func:`cordsim.gap.decision.alternatives`). The answer's ``model``
    is the most probable model within it that passes the gates."""
    if point_cause == BASELINE:
        return Answer(BASELINE, (), "none", model_probabilities.get(BASELINE), None, point_reason)
    found = supported(model_probabilities, name_probability)
    if found is None:
        p0 = model_probabilities.get(BASELINE, 0.0)
        return Answer(UNEXPLAINED, (), "unexplained", None, None,
                      f"calibration gap {gates.gap:.4f} but no set of candidates holds more "
                      f"than {name_probability} of the probability (the baseline holds "
                      f"{p0:.3f})")
    kind, members, prob, best = found
    name = label(kind, members)
    model = next((m for m in models_within(kind, members, model_probabilities)
                  if failed_gate(m, rows[m], gates, held_gaps(m), held_error(m)) is None), None)
    if model is None:
        why = failed_gate(best, rows[best], gates, held_gaps(best), held_error(best))
        return Answer(UNEXPLAINED, (), "unexplained", None, None,
                      f"{name} (P = {prob:.3f}) is supported, but no model within it explains "
                      f"the gap: {why}")
    fit = f"calibration gap {gates.gap:.4f} -> {rows[model].calibration_rel_rms:.4f} with {model}"
    others = rivals(members[0]) if kind == "single" else ()
    if others:
        members = tuple(sorted((*members, *others)))
        return Answer(label("set", members), members, "set", set_probability(
            members, model_probabilities), model,
            f"P({name}) = {prob:.3f} > name_probability {name_probability}, but "
            f"{', '.join(others)} fit the calibration within bic_margin in BIC; {fit}")
    return Answer(name, members, kind, prob, model,
                  f"P = {prob:.3f} > name_probability {name_probability}; {fit}")


__all__ = ["SET_SEPARATOR", "UNEXPLAINED", "Answer", "Gates", "decide_answer", "failed_gate",
           "label", "mechanism_probabilities", "members_of", "models_within", "set_probability",
           "supported"]
