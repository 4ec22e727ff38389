"""Where the gap lies: the misfit of a fitted model split by channel, case and phase, with ratings.

The discrepancy measure is the mean square of the residuals, each channel's residuals divided by
that channel's peak |y| (so millimetres and newtons add up), averaged over the channels with
equal weight: how densely a channel is sampled (4,500 Hz trajectories, indentation curves every
1% of compression) must not decide how much it counts, or a channel with many samples and no
gap dilutes a gap in the other. A phase's share is its part of that total, so the shares of all
phases of all channels sum to 1. For each case the report adds the ratings
the field uses (CORA with size and shape weighted equally, ISO/TS 18571, both averaged over the
trials), the phase durations of experiment and model (impact: the paper's method) and the peak
values, each with the 95% interval of its mean over the trials (:func:`mean_interval`).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

import numpy as np
from scipy.stats import t as student_t

from cordsim.analysis import cora, iso18571, split_phases, until_return
from cordsim.gap.diagnosis import (DURATION_PHASES, CaseMeasures, CaseMetrics, ChannelGap,
                                   GapSplit, PhaseGap)
from cordsim.gap.fit import FitResult, Predictor, shift_curve
from cordsim.gap.trials import Trial, by_case, phase_masks

log = logging.getLogger(__name__)


def model_at(pred: Predictor, fit: FitResult, trial: Trial) -> np.ndarray:
    """The fitted model's curve at the trial's abscissae (its timing offset applied)."""
    x, y = pred.curve(trial.case.key, fit.values_for(trial.name))
    if trial.case.channel == "impact":
        return shift_curve(trial, x, y, fit.taus.get(trial.name, 0.0))
    return np.interp(trial.x, x, y)


def _durations(t: np.ndarray, d: np.ndarray) -> dict[str, float] | None:
    try:
        return split_phases(*until_return(t, d)).durations
    except ValueError as err:
        log.warning("no phase durations: %s", err)
        return None


def _uniform(x: np.ndarray, *ys: np.ndarray) -> tuple[np.ndarray, ...]:
    xu = np.linspace(x[0], x[-1], x.size)
    return (xu, *(np.interp(xu, x, y) for y in ys))


def _ratings(trial: Trial, model: np.ndarray) -> dict[str, float]:
    x, ref, cmp_ = _uniform(trial.x, trial.y, model)
    out = {"cora": float(cora(x, ref, cmp_).paper_rating) if np.any(cmp_) else 0.0}
    try:
        dt = None if trial.case.channel == "indentation" else 1e-4
        out["iso18571"] = float(iso18571(x, ref, cmp_, dt=dt).overall)
    except ValueError as err:
        log.warning("%s: no ISO 18571 rating (%s)", trial.name, err)
        out["iso18571"] = float("nan")
    return out


def case_metrics(pred: Predictor, fit: FitResult, trials: Sequence[Trial]
                 ) -> dict[str, CaseMetrics]:
    """Per case: mean CORA and ISO 18571 ratings, peak values and (impact) phase durations of
    experiment and model, each the mean over the case's trials, and the half-width of each
    mean's 95% interval (:func:`mean_interval`)."""
    out = {}
    for case, group in sorted(by_case(trials).items()):
        rows = []
        for tr in group:
            m = model_at(pred, fit, tr)
            row = {**_ratings(tr, m), "peak_experiment": float(np.max(tr.y)),
                   "peak_model": float(np.max(m))}
            if tr.case.channel == "impact":
                for who, d in (("experiment", tr.y), ("model", m)):
                    dur = _durations(tr.x, d)
                    for phase in DURATION_PHASES:
                        row[f"{phase}_duration_{who}_s"] = (dur or {}).get(phase, float("nan"))
            rows.append(row)
        mean = {k: float(np.nanmean([r[k] for r in rows])) if any(
            np.isfinite(r[k]) for r in rows) else None for k in rows[0]}
        half = {k: mean_interval([r[k] for r in rows]) for k in rows[0]}
        # the rows' keys are the measures' names in the report's JSON form
        out[case] = CaseMetrics(CaseMeasures.from_dict(mean), CaseMeasures.from_dict(half),
                                len(group))
    return out


def mean_interval(values: Sequence[float]) -> float | None:
    """Half-width of the 95% interval of the mean of ``values`` over the trials (Student t,
    n - 1 degrees of freedom, the finite values only): the specimen-to-specimen scatter the mean
    carries; ``None`` with fewer than two."""
    v = np.asarray([x for x in values if np.isfinite(x)], dtype=float)
    if v.size < 2:
        return None
    return float(student_t.ppf(0.975, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size))


def sample_weights(trials: Sequence[Trial], res: Mapping[str, np.ndarray]) -> dict[str, float]:
    """Channel -> the weight of each of its residual samples in the discrepancy: 1 / (the
    channel's residual samples x the number of channels), so that every channel weighs the same
    however densely it is sampled, and the weights of all samples sum to 1."""
    n: dict[str, int] = {}
    for tr in trials:
        n[tr.case.channel] = n.get(tr.case.channel, 0) + res[tr.name].size
    return {ch: 1.0 / (max(k, 1) * len(n)) for ch, k in n.items()}


def gap_split(trials: Sequence[Trial], res: Mapping[str, np.ndarray],
              split_compression: float) -> GapSplit:
    """Share of the total (peak-normalised, :func:`sample_weights`) mean-square misfit and
    relative RMS, per channel and phase; ``total_rel_rms`` over everything."""
    peak = {c: max(float(np.max(np.abs(t.y))) for t in trials if t.case.channel == c)
            for c in {t.case.channel for t in trials}}
    sse: dict[str, dict[str, float]] = {}
    count: dict[str, dict[str, int]] = {}
    for tr in trials:
        r = res[tr.name] / peak[tr.case.channel]
        for phase, mask in phase_masks(tr, split_compression).items():
            sel = r[mask[: r.size]]
            sse.setdefault(tr.case.channel, {}).setdefault(phase, 0.0)
            count.setdefault(tr.case.channel, {}).setdefault(phase, 0)
            sse[tr.case.channel][phase] += float(np.dot(sel, sel))
            count[tr.case.channel][phase] += sel.size
    weight = sample_weights(trials, res)
    total = sum(weight[ch] * v for ch in sse for v in sse[ch].values())
    channels = {}
    for ch in sorted(sse):
        ch_sse, ch_n = sum(sse[ch].values()), sum(count[ch].values())
        channels[ch] = ChannelGap(
            share=weight[ch] * ch_sse / total if total > 0 else 0.0,
            rel_rms=float(np.sqrt(ch_sse / max(ch_n, 1))),
            phases={p: PhaseGap(share=weight[ch] * v / total if total > 0 else 0.0,
                                rel_rms=float(np.sqrt(v / max(count[ch][p], 1))))
                    for p, v in sse[ch].items()})
    return GapSplit(float(np.sqrt(total)), channels)
