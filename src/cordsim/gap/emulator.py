"""Emulator of a channel over the parameter space, fitted on library runs, validated on fresh ones.

For one effect and case the library gives n curves Y (n, m) on a fixed grid at unit-cube points
U (n, d). The emulator is a thin-plate-spline radial basis interpolant with a linear polynomial
tail (:class:`scipy.interpolate.RBFInterpolator`) of the whole curve: smooth, exact on the
runs (up to ``smoothing``), linear far from them, and cheap enough (tens of centres) for the
thousands of evaluations a fit makes. Thin-plate splines need no length scale to tune, which a
library of a few dozen runs could not pin down. With fewer than d + 2 runs (too few for the
linear tail) it falls back to a linear radial basis with a constant tail, which still
interpolates the runs; with no dimension it is the mean curve. ``kind`` says which.

:func:`validate` compares the emulator with runs it never saw and reports the RMS error as a share
of the channel's peak, the number that bounds what a diagnosis through it can resolve. With
``windows`` only each run's leading samples count: for an impact run, the contact up to the
pellet's return, where the trials are (after it the pellet flies freely and a small error in
its rebound speed grows without bound, on samples no trial has).
:func:`cross_validate` gives the same figures from the library alone (leave one run out, refit,
predict it): an estimate over every training point rather than a few validation runs, slightly
pessimistic because each refit has one run fewer.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import RBFInterpolator

from cordsim.gap.space import Dimension, to_unit


@dataclass
class Emulator:
    """Curve on ``x`` at a parameter point: ``predict(values)`` (flat mapping) or
    ``predict_unit(u)`` (unit-cube coordinates)."""

    dims: tuple[Dimension, ...]
    x: np.ndarray
    mean: np.ndarray
    rbf: RBFInterpolator | None
    kind: str

    def predict_unit(self, u: np.ndarray) -> np.ndarray:
        u = np.atleast_2d(np.asarray(u, dtype=float))
        if self.rbf is None:
            return np.repeat(self.mean[None], u.shape[0], axis=0)
        return self.rbf(u) + self.mean

    def predict(self, values) -> np.ndarray:
        return self.predict_unit(to_unit(self.dims, values))[0]


def fit(dims: Sequence[Dimension], x: np.ndarray, points: Sequence[dict], Y: np.ndarray,
        smoothing: float = 0.0) -> Emulator:
    """Emulator from the library runs (``points`` flat mappings, ``Y`` their curves on ``x``)."""
    Y = np.asarray(Y, dtype=float)
    if Y.ndim != 2 or Y.shape[0] != len(points) or Y.shape[1] != len(x):
        raise ValueError(f"library curves {Y.shape}: need ({len(points)}, {len(x)})")
    U = np.vstack([to_unit(dims, p) for p in points]) if dims else np.zeros((len(points), 0))
    mean = Y.mean(axis=0)
    if not dims:
        return Emulator((), np.asarray(x), mean, None, "mean")
    kernel, degree = (("thin_plate_spline", 1) if len(points) >= len(dims) + 2
                      else ("linear", 0))
    rbf = RBFInterpolator(U, Y - mean, kernel=kernel, degree=degree, smoothing=smoothing)
    return Emulator(tuple(dims), np.asarray(x), mean, rbf, kernel)


@dataclass(frozen=True)
class Validation:
    """Emulator error on fresh runs: RMS and max |error| as shares of the runs' peak |y|."""

    n_runs: int
    rms_rel: float
    max_rel: float
    per_run_rms_rel: tuple[float, ...]


def validate(em: Emulator, points: Sequence[dict], Y: np.ndarray,
             windows: Sequence[int] | None = None) -> Validation:
    """Error of ``em`` on runs that are not in its library (over each run's first
    ``windows[i]`` samples; all without ``windows``)."""
    Y = np.atleast_2d(np.asarray(Y, dtype=float))
    return _errors(np.vstack([em.predict(p) for p in points]), Y, windows)


def cross_validate(dims: Sequence[Dimension], x: np.ndarray, points: Sequence[dict],
                   Y: np.ndarray, smoothing: float = 0.0,
                   windows: Sequence[int] | None = None) -> Validation:
    """Leave-one-out error of the emulator of these runs: each run predicted by the emulator of
    the others (at least two runs; ``windows`` as in :func:`validate`)."""
    Y = np.asarray(Y, dtype=float)
    if len(points) < 2:
        raise ValueError(f"cross_validate: {len(points)} run(s); need >= 2")
    keep = np.ones(len(points), dtype=bool)
    pred = []
    for i in range(len(points)):
        keep[i] = False
        others = [p for p, k in zip(points, keep) if k]
        pred.append(fit(dims, x, others, Y[keep], smoothing).predict(points[i]))
        keep[i] = True
    return _errors(np.vstack(pred), Y, windows)


def _errors(pred: np.ndarray, Y: np.ndarray, windows: Sequence[int] | None) -> Validation:
    """RMS and max error of predictions ``pred`` of curves ``Y`` (n, m) over each run's window,
    shares of the windows' peak |Y|."""
    keep = (np.ones(Y.shape, dtype=bool) if windows is None
            else np.arange(Y.shape[1])[None, :] < np.asarray(windows)[:, None])
    peak = float(np.max(np.abs(Y[keep])))
    err = np.where(keep, pred - Y, 0.0) / peak
    per = np.sqrt(np.sum(err**2, axis=1) / np.sum(keep, axis=1))
    return Validation(len(Y), float(np.sqrt(np.sum(err**2) / np.sum(keep))),
                      float(np.max(np.abs(err))), tuple(map(float, per)))
