"""Pellet trajectory phases and trial averages by the paper's method (Mattucci and Cronin 2015).

A trial is the pellet displacement d(t) from first contact: it rises nearly linearly (loading),
rounds over at maximum deformation (rebound) and falls back nearly linearly (unloading). The
paper fits loading and unloading with straight lines and rebound with a cubic, and averages the
trials pointwise. It gives no numerical rule for the phase boundaries, so this module defines
them as the least-squares breakpoints of that same model:

    (a, b) = argmin  SSE_line(samples < a) + SSE_cubic(a <= samples < b) + SSE_line(samples >= b)

over sample indices with at least ``min_points`` samples per phase (3 / 5 / 3) and the sample of
maximum displacement inside the rebound. Using every sample of every phase, rather than a
threshold on a differentiated signal, keeps the boundaries stable under digitisation and
sampling noise. A boundary time is the midpoint between the last sample of one phase and the
first of the next (resolution: half a sampling step). The unloading ends where its fitted line
returns to the contact displacement (the loading line at the first sample), extrapolated past the
record if need be; a trial whose unloading line never returns ends at its last sample.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial

from cordsim.analysis._checks import as_1d, increasing, same_length
from cordsim.analysis.curves import common_time_base

PHASES = ("loading", "rebound", "unloading")
#: least samples per phase: a line through 3 points and a cubic through 5 both leave a residual
MIN_POINTS = (3, 5, 3)


@dataclass(frozen=True)
class PhaseSplit:
    """One trial split into phases: boundary times (s), fits and durations (s)."""

    t_start: float
    t_load_end: float
    t_rebound_end: float
    t_end: float
    returned: bool
    loading: Polynomial
    rebound: Polynomial
    unloading: Polynomial
    rms_residual: float

    @property
    def durations(self) -> dict[str, float]:
        """Duration of each phase, s."""
        return {
            "loading": self.t_load_end - self.t_start,
            "rebound": self.t_rebound_end - self.t_load_end,
            "unloading": self.t_end - self.t_rebound_end,
        }

    def evaluate(self, t) -> np.ndarray:
        """The fitted piecewise trajectory at times ``t`` (each phase's own polynomial)."""
        t = np.asarray(t, dtype=float)
        return np.where(
            t < self.t_load_end,
            self.loading(t),
            np.where(t < self.t_rebound_end, self.rebound(t), self.unloading(t)),
        )


def _sse(t: np.ndarray, y: np.ndarray, deg: int) -> float:
    """Residual sum of squares of the least-squares polynomial of degree ``deg``."""
    fit = Polynomial.fit(t, y, deg)
    return float(np.sum((fit(t) - y) ** 2))


def _best_breaks(t, y, a_range, b_range, line_pre, line_post) -> tuple[float, int, int]:
    """(total SSE, a, b) minimising the three-phase residual over the candidate breakpoints."""
    best = (np.inf, -1, -1)
    for a in a_range:
        for b in b_range:
            if b - a < MIN_POINTS[1]:
                continue
            sse = line_pre[a] + _sse(t[a:b], y[a:b], 3) + line_post[b]
            if sse < best[0]:
                best = (sse, a, b)
    return best


def split_phases(t, displacement) -> PhaseSplit:
    """Split one trial (times from first contact, s; pellet displacement, m) into its phases."""
    t = as_1d("t", t, min_length=sum(MIN_POINTS))
    y = as_1d("displacement", displacement, min_length=sum(MIN_POINTS))
    same_length(t=t, displacement=y)
    increasing("t", t)
    n = len(t)
    peak = int(np.argmax(y))
    n_load, n_reb, n_unl = MIN_POINTS
    if not (n_load + 1 <= peak <= n - n_unl - 2):
        raise ValueError(
            f"displacement: maximum at sample {peak} of {n} leaves no room for a loading phase"
            f" (>= {n_load} samples) and an unloading phase (>= {n_unl} samples); pass the whole"
            " trial from first contact to the return of the pellet"
        )
    # SSE of the loading line on samples [0, a) and of the unloading line on [b, n)
    line_pre = np.full(n + 1, np.inf)
    line_post = np.full(n + 1, np.inf)
    for k in range(n_load, n + 1):
        line_pre[k] = _sse(t[:k], y[:k], 1)
    for k in range(0, n - n_unl + 1):
        line_post[k] = _sse(t[k:], y[k:], 1)
    a_all = np.arange(n_load, peak + 1)  # first rebound sample: the peak is in the rebound
    b_all = np.arange(peak + 1, n - n_unl + 1)  # first unloading sample
    # coarse search on every stride-th candidate, then every candidate within a stride of it
    # (stride 1, an exhaustive search, up to 40 candidates per breakpoint)
    stride = max(1, max(len(a_all), len(b_all)) // 40)
    _, a0, b0 = _best_breaks(t, y, a_all[::stride], b_all[::stride], line_pre, line_post)
    a_near = a_all[np.abs(a_all - a0) <= stride]
    b_near = b_all[np.abs(b_all - b0) <= stride]
    sse, a, b = _best_breaks(t, y, a_near, b_near, line_pre, line_post)
    if not np.isfinite(sse):
        raise ValueError(f"t, displacement: too few samples ({n}) for the three phases")

    loading = Polynomial.fit(t[:a], y[:a], 1)
    rebound = Polynomial.fit(t[a:b], y[a:b], 3)
    unloading = Polynomial.fit(t[b:], y[b:], 1)
    t_load_end = 0.5 * (t[a - 1] + t[a])
    t_rebound_end = 0.5 * (t[b - 1] + t[b])
    slope = unloading.deriv()(t[-1])
    returned = bool(slope < 0)
    if returned:
        contact = loading(t[0])
        t_end = float(t[-1] + (contact - unloading(t[-1])) / slope)
    else:
        t_end = float(t[-1])
    return PhaseSplit(
        t_start=float(t[0]),
        t_load_end=float(t_load_end),
        t_rebound_end=float(t_rebound_end),
        t_end=t_end,
        returned=returned,
        loading=loading,
        rebound=rebound,
        unloading=unloading,
        rms_residual=float(np.sqrt(sse / n)),
    )


@dataclass(frozen=True)
class TrialAverage:
    """Pointwise average of several trials on their common time base.

    ``mean``/``std``: of the fitted piecewise trajectories (the paper's average); ``raw_mean``: of
    the trials themselves, for checking the fits; ``durations_mean``/``durations_std``: per phase.
    """

    t: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    raw_mean: np.ndarray
    splits: tuple[PhaseSplit, ...]
    durations_mean: dict[str, float]
    durations_std: dict[str, float]


def average_trials(
    trials: Sequence[tuple[np.ndarray, np.ndarray]], dt: float | None = None
) -> TrialAverage:
    """Split each (t, displacement) trial into phases, fit, and average pointwise."""
    splits = tuple(split_phases(t, d) for t, d in trials)
    base = common_time_base(trials, dt=dt)
    fitted = np.vstack([s.evaluate(base.t) for s in splits])
    ddof = 1 if len(splits) > 1 else 0
    durations = {p: np.array([s.durations[p] for s in splits]) for p in PHASES}
    return TrialAverage(
        t=base.t,
        mean=fitted.mean(axis=0),
        std=fitted.std(axis=0, ddof=ddof),
        raw_mean=base.values.mean(axis=0),
        splits=splits,
        durations_mean={p: float(d.mean()) for p, d in durations.items()},
        durations_std={p: float(d.std(ddof=ddof)) for p, d in durations.items()},
    )


def duration_difference(
    simulated: dict[str, float], experimental: dict[str, float]
) -> dict[str, dict[str, float]]:
    """Per phase: simulated minus experimental duration (s) and its ratio to the experimental.

    The paper's "unloading 60% (5.2 ms) shorter" is ``relative = -0.60, difference_s = -5.2e-3``.
    """
    out = {}
    for p in PHASES:
        if p not in simulated or p not in experimental:
            raise ValueError(f"durations: phase {p!r} missing; need all of {PHASES}")
        if not experimental[p] > 0:
            raise ValueError(f"experimental[{p!r}] = {experimental[p]}: must be > 0 s")
        diff = simulated[p] - experimental[p]
        out[p] = {"difference_s": diff, "relative": diff / experimental[p]}
    return out


def until_return(t: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The trajectory up to the first sample at or below zero after its peak (inclusive)."""
    peak = int(np.argmax(d))
    back = np.flatnonzero(d[peak:] <= 0.0)
    k = peak + int(back[0]) + 1 if back.size else d.size
    return t[:k], d[:k]
