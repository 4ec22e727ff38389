"""The rules a diagnosis (:func:`cordsim.gap.diagnose.diagnose`) decides by: the gap threshold
from the data's own noise, each model's emulator error on the scale of the gap it is held
against, the point decision (``none``, a cause, or ``unexplained``; per channel or pooled), the
alternatives within a BIC margin, and every model's posterior probability from its evidence.
The rules are stated in :mod:`cordsim.gap.diagnose`'s docstring; each function here is one of
them, on plain numbers and the report's parts (:mod:`cordsim.gap.diagnosis`), so that a sweep
or a benchmark can re-apply it to a report."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from cordsim.gap import evidence, space, stats
from cordsim.gap.diagnosis import (Alternative, BestCandidate, ChannelThreshold, DiagnosisSettings,
                                   RankingRow, ScopeVerdict)
from cordsim.gap.fit import FitResult, model_for
from cordsim.gap.trials import Trial
from cordsim.gap.where import sample_weights


def model_probabilities(fits: Mapping[str, FitResult], cal: Sequence[Trial],
                        checks: Mapping[str, Mapping[str, Any]], temperature: float = 1.0
                        ) -> tuple[dict[str, float], dict[str, float]]:
    """(posterior probability, ln evidence) of every fitted model on the calibration trials
    ``cal`` (:mod:`cordsim.gap.evidence`): one noise model for all, per channel that of the fit
    with the smallest innovation sd (its sd and its trials' AR(1) coefficients), with each
    model's emulator error (:func:`emulator_sd`) in quadrature; the evidence tempered by
    ``temperature``."""
    reference = {c: min(fits.values(), key=lambda f: f.sigma[c])
                 for c in {t.case.channel for t in cal}}
    noise = {c: f.sigma[c] for c, f in reference.items()}
    phis = {t.name: stats.ar1_coefficient(reference[t.case.channel].residuals[t.name])
            for t in cal}
    peak = {case: max(float(np.max(np.abs(t.y))) for t in cal if t.case.key == case)
            for case in {t.case.key for t in cal}}
    log_z = {name: evidence.fit_log_evidence(f, cal, noise, phis,
                                             emulator_sd(name, peak, checks))
             for name, f in fits.items()}
    return evidence.posterior(log_z, evidence.model_prior(list(fits)), temperature), log_z


def emulator_sd(name: str, peak: Mapping[str, float],
                checks: Mapping[str, Mapping[str, Any]]) -> dict[str, float]:
    """Per case (``peak``: the case's peak |y|), the absolute error of a model's prediction
    from its emulators' errors (:func:`effect_error`) root-sum-squared over the emulators the
    prediction adds: the baseline's for the baseline, the effect's for one effect, both
    effects' and the baseline's for a superposed pair."""
    effects = model_for(name).effects
    used = effects if len(effects) == 1 else (*effects, space.BASELINE)
    return {case: p * math.sqrt(sum(effect_error(e, case, checks) ** 2 for e in used))
            for case, p in peak.items()}


def effect_error(effect: str, case: str, checks: Mapping[str, Mapping[str, Any]]) -> float:
    """An emulator's error (share of the peak): its leave-one-out RMS, the validation runs'
    where it has none, 0 without checks."""
    c = checks.get(f"{effect}/{case}")
    if c is None:
        return 0.0
    return c["loo_rms_rel"] if c.get("loo_rms_rel") is not None else c["rms_rel"]


def parsimonious(best: RankingRow | None, candidates: Sequence[RankingRow], margin: float
                 ) -> RankingRow | None:
    """``best``, or -- when it is a pair that beats its best resolved member by less than
    ``margin`` in BIC -- that member (0: off)."""
    if best is None or margin <= 0 or "+" not in best.model:
        return best
    members = [r for r in candidates if r.model in best.model.split("+") and r.resolved]
    single = min(members, key=lambda r: r.bic, default=None)
    return single if single is not None and single.bic - best.bic < margin else best


def alternatives(chosen: str, ranking: Sequence[RankingRow], margin: float
                 ) -> tuple[Alternative, ...]:
    """The single candidates other than ``chosen`` whose BIC is less than ``margin`` above its
    own, best first: model, BIC difference to ``chosen`` and whether it resolves the gap."""
    ref = next(r.bic for r in ranking if r.model == chosen)
    return tuple(Alternative(r.model, r.bic - ref, r.resolved) for r in ranking
                 if r.model not in (chosen, space.BASELINE) and "+" not in r.model
                 and r.bic - ref < margin)


def model_error(name: str, weights: Mapping[str, float],
                checks: Mapping[str, Mapping[str, Any]]) -> float:
    """A model's emulator error on the calibration cases (share of the peak), on the scale of
    the calibration gap it is compared with: per effect the mean-square leave-one-out error of
    the calibration cases (the validation runs' where a case has no leave-one-out) with the
    cases' ``weights`` in that gap (:func:`case_weights`; an emulator error in one channel can
    fake only its share of a gap over two), then root-sum-squared over the model's effects
    (0 for the baseline and for effects without checks)."""
    total = 0.0
    for effect in model_for(name).effects:
        errs = {case: effect_error(effect, case, checks)
                for case in weights if f"{effect}/{case}" in checks}
        w = sum(weights[case] for case in errs)
        total += sum(weights[case] * e ** 2 for case, e in errs.items()) / w if w else 0.0
    return math.sqrt(total)


def case_weights(cal: Sequence[Trial], res: Mapping[str, np.ndarray]) -> dict[str, float]:
    """Each calibration case's weight in ``total_rel_rms``: the sum of its residual samples'
    :func:`~cordsim.gap.where.sample_weights` (the weights of all cases sum to 1)."""
    weight = sample_weights(cal, res)
    out: dict[str, float] = {}
    for t in cal:
        out[t.case.key] = out.get(t.case.key, 0.0) + weight[t.case.channel] * res[t.name].size
    return out


def judge(verdicts: Mapping[str, ScopeVerdict], per_channel: Mapping[str, ChannelThreshold],
          gap_threshold: float, settings: DiagnosisSettings
          ) -> tuple[str, str, tuple[str, ...]]:
    """(cause, reason, the channels decided on) from a report's ``scopes`` (``verdicts``) and
    per-channel calibration gaps and noise floors: with ``gap_decision`` ``pooled`` the gap of
    all channels together decides; with ``per_channel`` only the channels whose own gap exceeds
    their own threshold (none of them: cause none), so that a channel without a gap does not
    dilute one in the other. ``settings``: the report's (noise_multiple, bic_margin,
    residual_fraction, gap_decision are read); ``gap_threshold`` apart, so that a sweep can vary
    it."""
    k = settings.noise_multiple
    limit = {c: applied_threshold(gap_threshold, k, v.noise_floor)
             for c, v in per_channel.items()}
    scope = tuple(sorted(per_channel))
    if settings.gap_decision == "per_channel":
        scope = tuple(c for c in scope if per_channel[c].gap > limit[c])
        if not scope:
            return space.BASELINE, "no channel's calibration gap above its threshold: " + ", ".join(
                f"{c} {v.gap:.4f} <= {limit[c]:.4f}" for c, v in per_channel.items()), scope
    v = verdicts["+".join(scope)]
    cause, reason = decide(v.gap, v.best, v.held,
                           applied_threshold(gap_threshold, k, v.noise_floor),
                           settings.bic_margin, settings.residual_fraction)
    return cause, (f"{'+'.join(scope)}: {reason}" if settings.gap_decision == "per_channel"
                   else reason), scope


def decide(gap_before: float, best: BestCandidate | None,
           held: tuple[float, float] | None, gap_threshold: float, bic_margin: float,
           residual_fraction: float) -> tuple[str, str]:
    """(cause, reason) from the baseline's calibration gap, the best resolved candidate (None: no
    candidate resolves the gap) and the held-out gaps (baseline, that candidate; None without
    held-out cases): the rule of the module docstring (the thresholds are
    :class:`~cordsim.gap.diagnosis.DiagnosisSettings`' fields)."""
    if gap_before <= gap_threshold:
        return space.BASELINE, f"calibration gap {gap_before:.4f} <= threshold {gap_threshold:.4f}"
    if best is None:
        return "unexplained", (f"calibration gap {gap_before:.4f}: no candidate removes more of it "
                               "than its emulator's error")
    name = best.model
    if best.delta_bic > -bic_margin:
        return "unexplained", (f"best candidate {name}: delta BIC {best.delta_bic:.1f} > "
                               f"-{bic_margin}")
    if best.calibration_rel_rms > max(gap_threshold, residual_fraction * gap_before):
        return "unexplained", (
            f"best candidate {name} leaves {best.calibration_rel_rms:.4f} of "
            f"{gap_before:.4f} (more than residual_fraction {residual_fraction} and "
            f"threshold {gap_threshold:.4f})")
    if held is not None and not held[1] < held[0]:
        return "unexplained", f"best candidate {name} does not shrink the held-out gap"
    return name, (f"delta BIC {best.delta_bic:.1f}, calibration gap {gap_before:.4f} -> "
                  f"{best.calibration_rel_rms:.4f}")


def noise_level(trials: Sequence[Trial]) -> dict[str, float]:
    """Per channel: the measurement noise sd estimated from the data alone (third differences,
    :func:`cordsim.gap.stats.noise_sd`, mean over trials) as a share of the channel's peak --
    the floor under any relative RMS gap."""
    out = {}
    for ch in sorted({t.case.channel for t in trials}):
        group = [t for t in trials if t.case.channel == ch]
        peak = max(float(np.max(np.abs(t.y))) for t in group)
        out[ch] = float(np.mean([stats.noise_sd(t.y) for t in group])) / peak
    return out


def noise_floor(trials: Sequence[Trial], cal: Sequence[Trial]) -> float:
    """The calibration gap that the noise alone leaves: per channel of the calibration trials
    ``cal``, the noise sd estimated from all ``trials`` of it (a property of the measurement,
    not of the fit: more samples, less scatter; from ~40 samples it scatters by ~25%) over the
    calibration trials' peak, pooled over the channels with equal weight as ``total_rel_rms``
    pools the misfit."""
    level = []
    for ch in sorted({t.case.channel for t in cal}):
        sd = float(np.mean([stats.noise_sd(t.y) for t in trials if t.case.channel == ch]))
        level.append(sd / max(float(np.max(np.abs(t.y))) for t in cal if t.case.channel == ch))
    return float(np.sqrt(np.mean(np.square(level))))


def applied_threshold(gap_threshold: float, noise_multiple: float, floor: float) -> float:
    """The gap below which the cause is ``none``: ``gap_threshold``, or ``noise_multiple``
    times the data's noise floor where that is larger."""
    return max(gap_threshold, noise_multiple * floor)


__all__ = ["alternatives", "applied_threshold", "case_weights", "decide", "effect_error",
           "emulator_sd", "judge", "model_error", "model_probabilities", "noise_floor",
           "noise_level", "parsimonious"]
