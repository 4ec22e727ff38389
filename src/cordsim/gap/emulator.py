"""Emulator of a channel over the parameter space, fitted on library runs, validated on fresh ones.

For one effect and case the library gives n curves Y (n, m) on a fixed grid at unit-cube points
U (n, d). The emulator is a thin-plate-spline radial basis interpolant with a linear polynomial
tail (:class:`scipy.interpolate.RBFInterpolator`) of the whole curve: smooth, exact on the
runs (up to ``smoothing``), linear far from them, and cheap enough (tens of centres) for the
thousands of evaluations a fit makes. Thin-plate splines need no length scale to tune, which a
library of a few dozen runs could not pin down. With fewer than d + 2 runs (too few for the
linear tail) it falls back to a linear radial basis with a constant tail, which still
interpolates the runs; with no dimension it is the mean curve. ``kind`` says which.

With ``anisotropic`` the unit cube is stretched per dimension before the spline sees it
(``scales``: one factor per dimension, the first fixed at 1, as the spline is invariant to a
common factor; all 1 without it): an anisotropic spline, the radial-basis analogue of a
Gaussian process's per-dimension length scales. A response that turns sharply along one
parameter -- pia tearing switches on where the pia's peak strain reaches the failure strain --
is interpolated badly by an isotropic spline, which spreads that turn over the other
dimensions. The factors are chosen on a log2 grid (1/8 .. 8) by
coordinate descent from the isotropic spline, minimising the runs' leave-one-out RMS error over
their windows, which Rippa's (1999) identity gives from one solve of the spline's system; with
fewer than d + 3 runs (a leave-one-out spline would fall back to the linear kernel) the spline
stays isotropic. The choice is part of the fit, so :func:`cross_validate` repeats it for every
left-out run: its error is that of the whole procedure, selection included.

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
from scipy.spatial.distance import cdist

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
    scales: np.ndarray

    def predict_unit(self, u: np.ndarray) -> np.ndarray:
        u = np.atleast_2d(np.asarray(u, dtype=float))
        if self.rbf is None:
            return np.repeat(self.mean[None], u.shape[0], axis=0)
        return self.rbf(u * self.scales) + self.mean

    def predict(self, values) -> np.ndarray:
        return self.predict_unit(to_unit(self.dims, values))[0]


#: the per-dimension factors tried (powers of two) and the coordinate-descent sweeps at most
SCALE_GRID = 2.0 ** np.arange(-3, 4)
SCALE_SWEEPS = 3


def fit(dims: Sequence[Dimension], x: np.ndarray, points: Sequence[dict], Y: np.ndarray,
        smoothing: float = 0.0, windows: Sequence[int] | None = None,
        anisotropic: bool = False) -> Emulator:
    """Emulator from the library runs (``points`` flat mappings, ``Y`` their curves on ``x``;
    ``anisotropic``: choose per-dimension scales; ``windows``: each run's samples that choose
    them, as in :func:`validate`)."""
    Y = np.asarray(Y, dtype=float)
    if Y.ndim != 2 or Y.shape[0] != len(points) or Y.shape[1] != len(x):
        raise ValueError(f"library curves {Y.shape}: need ({len(points)}, {len(x)})")
    U = np.vstack([to_unit(dims, p) for p in points]) if dims else np.zeros((len(points), 0))
    mean = Y.mean(axis=0)
    if not dims:
        return Emulator((), np.asarray(x), mean, None, "mean", np.ones(0))
    kernel, degree = (("thin_plate_spline", 1) if len(points) >= len(dims) + 2
                      else ("linear", 0))
    scales = (choose_scales(U, Y, smoothing, windows)
              if anisotropic and len(points) >= len(dims) + 3 else np.ones(len(dims)))
    rbf = RBFInterpolator(U * scales, Y - mean, kernel=kernel, degree=degree,
                          smoothing=smoothing)
    return Emulator(tuple(dims), np.asarray(x), mean, rbf, kernel, scales)


def loo_residuals(U: np.ndarray, Y: np.ndarray, smoothing: float = 0.0) -> np.ndarray:
    """Y minus the prediction at each run of the thin-plate spline (linear tail) of the other
    runs, all at once: Rippa's identity, residual_i = c_i / (M^-1)_ii for the spline's
    coefficients c and system matrix M (smoothing included; the mean that :func:`fit` removes
    is absorbed by the tail)."""
    n, d = U.shape
    r = cdist(U, U)
    K = np.where(r > 0, r**2 * np.log(np.where(r > 0, r, 1.0)), 0.0) + smoothing * np.eye(n)
    P = np.hstack([np.ones((n, 1)), U])
    M = np.block([[K, P], [P.T, np.zeros((d + 1, d + 1))]])
    inv = np.linalg.inv(M)[:n, :n]
    return (inv @ Y) / np.diag(inv)[:, None]


def choose_scales(U: np.ndarray, Y: np.ndarray, smoothing: float = 0.0,
                  windows: Sequence[int] | None = None) -> np.ndarray:
    """Per-dimension factors on the unit coordinates (the first 1) that minimise the
    leave-one-out RMS error over ``windows``: coordinate descent over :data:`SCALE_GRID` from
    all ones, a change kept only when it lowers the error."""
    keep = (np.ones(Y.shape, dtype=bool) if windows is None
            else np.arange(Y.shape[1])[None, :] < np.asarray(windows)[:, None])

    def error(s: np.ndarray) -> float:
        return float(np.sum(np.where(keep, loo_residuals(U * s, Y, smoothing), 0.0) ** 2))

    scales = np.ones(U.shape[1])
    best = error(scales)
    for _ in range(SCALE_SWEEPS):
        improved = False
        for k in range(1, U.shape[1]):
            for factor in SCALE_GRID:
                trial = scales.copy()
                trial[k] = factor
                e = error(trial)
                if e < best * (1 - 1e-9):
                    scales, best, improved = trial, e, True
        if not improved:
            break
    return scales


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
                   windows: Sequence[int] | None = None, anisotropic: bool = False
                   ) -> Validation:
    """Leave-one-out error of the emulator of these runs: each run predicted by the emulator of
    the others, its scales (``anisotropic``) chosen on those others (at least two runs;
    ``windows`` as in :func:`validate`)."""
    Y = np.asarray(Y, dtype=float)
    if len(points) < 2:
        raise ValueError(f"cross_validate: {len(points)} run(s); need >= 2")
    keep = np.ones(len(points), dtype=bool)
    pred = []
    for i in range(len(points)):
        keep[i] = False
        others = [p for p, k in zip(points, keep) if k]
        wins = None if windows is None else [w for w, k in zip(windows, keep) if k]
        pred.append(fit(dims, x, others, Y[keep], smoothing, wins, anisotropic)
                    .predict(points[i]))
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
