"""Model evidence and posterior model probabilities of the gap diagnosis.

A model m (the baseline, one candidate, a pair) with coordinates theta (its parameters and
nuisances in the unit cube, each impact trial's timing offset in [-1, 1]) has the evidence

    Z_m = integral of L(theta) pi(theta) d theta,

approximated by Laplace's method at the fit's optimum theta^ (a Gaussian in theta):

    ln Z_m ~ ln L(theta^) + ln pi(theta^) + (k / 2) ln 2 pi - (1 / 2) ln det H,

H = J^T J, the Fisher information of the whitened, unit-variance residuals (Gauss-Newton: the
Hessian of -ln L for a least-squares likelihood). The prior pi is uniform over the library's
bounds of every coordinate, in the coordinate the library samples (linear, or logarithmic for a
range of a decade or more: :mod:`cordsim.gap.space`), so ln pi = -sum ln w_i over the widths
w_i of the coordinates. Two corrections keep the approximation inside the box: a direction the
data do not pin within the box (an eigenvalue of H, in box-normalised coordinates, below 2 pi)
gets an Occam factor of 1 (its posterior cannot be wider than its prior), and a coordinate
whose optimum lies on a bound and that the data pin keeps half of the Gaussian's mass (ln 2).

The likelihood is the AR(1) likelihood of :mod:`cordsim.gap.stats` with one noise model shared
by every model: per channel, the innovation sd s_c and each trial's coefficient phi_t of the
fit with the smallest innovation sd (the reference: the noise no model fits below; every model
is judged against the same noise, as Mallows' C_p uses the largest model's variance; a model's
own phi would let a smooth misfit pass for correlated noise), and the model's emulator error
e (its emulators' leave-one-out RMS, absolute) added in quadrature as a stationary error with
that correlation, (1 - phi^2) e^2 in innovation variance:
s_(m,t)^2 = s_c^2 + (1 - phi_t^2) e_(m,t)^2. A model whose emulators are 2% wrong cannot then
be preferred for a misfit difference of 1%.

Posterior model probabilities p_m = P_m Z_m^(1/T) / sum_n P_n Z_n^(1/T) with the prior P over
models of :func:`model_prior`: equal prior on the number of effects a model adds (0, 1, and 2
where pairs are fitted), split equally among the models of each size. T >= 1 tempers the
evidence (a generalised posterior, learning rate 1/T): the likelihood holds the emulators'
errors as stationary noise and the specimens within their bounds, and the data break both (an
emulator's error is a smooth curve, a specimen lies beyond its bounds), so the untempered
probabilities are overconfident; T = 1 is the plain posterior.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from cordsim.gap import stats
from cordsim.gap.fit import FitResult, model_for
from cordsim.gap.trials import Trial

LOG_2PI = math.log(2.0 * math.pi)


def laplace_log_evidence(loglik_max: float, information: np.ndarray, widths: Sequence[float],
                         at_bound: Sequence[bool] | None = None) -> float:
    """ln Z by Laplace's method with a uniform prior over a box of ``widths`` (the module
    docstring): ``loglik_max`` the maximum log-likelihood, ``information`` the Hessian of -ln L
    there (k, k), ``at_bound`` which coordinates lie on a bound of the box."""
    w = np.asarray(widths, dtype=float)
    if w.size == 0:
        return float(loglik_max)
    h = np.asarray(information, dtype=float) * np.outer(w, w)  # box-normalised coordinates
    eig = np.maximum(np.linalg.eigvalsh(0.5 * (h + h.T)), 2.0 * math.pi)
    occam = 0.5 * float(np.sum(LOG_2PI - np.log(eig)))
    pinned = np.diag(h) > 2.0 * math.pi
    halved = int(np.sum(np.asarray(at_bound, dtype=bool) & pinned)) if at_bound is not None else 0
    return float(loglik_max + occam - halved * math.log(2.0))


def fit_log_evidence(fit: FitResult, trials: Sequence[Trial], noise_sd: Mapping[str, float],
                     phis: Mapping[str, float], emulator_sd: Mapping[str, float]) -> float:
    """ln Z of a fitted model on ``trials`` (a subset of its calibration trials): AR(1)
    likelihood of its residuals with the shared noise (innovation sd ``noise_sd[channel]``,
    coefficient ``phis[trial name]``) and the emulator error ``emulator_sd[case]`` (absolute)
    in quadrature, and the Fisher information of the whitened residuals under that noise."""
    sens = fit.sensitivity
    k = 0 if sens is None else len(sens.names)
    loglik, info = 0.0, np.zeros((k, k))
    for t in trials:
        r = fit.residuals[t.name]
        phi = phis[t.name]
        sd = math.sqrt(noise_sd[t.case.channel] ** 2
                       + (1.0 - phi * phi) * emulator_sd.get(t.case.key, 0.0) ** 2)
        loglik += stats.ar1_loglik(r, phi, sd)
        if sens is not None:
            jw = stats.whiten(sens.jacobian[t.name], phi) / sd
            info += jw.T @ jw
    if sens is None:
        return loglik
    return laplace_log_evidence(loglik, info, sens.widths, sens.at_bound)


def model_prior(names: Sequence[str]) -> dict[str, float]:
    """Equal prior on the number of effects a model adds, split equally among the models of
    each size (baseline, singles, pairs: 1/3 each where all three are fitted)."""
    size = {n: len(model_for(n).effects) for n in names}
    sizes = sorted(set(size.values()))
    count = {s: sum(1 for v in size.values() if v == s) for s in sizes}
    return {n: 1.0 / (len(sizes) * count[s]) for n, s in size.items()}


def posterior(log_evidence: Mapping[str, float], prior: Mapping[str, float],
              temperature: float = 1.0) -> dict[str, float]:
    """Posterior model probabilities from log evidences and a prior over the same models, the
    evidence tempered: p_m proportional to P_m Z_m^(1 / ``temperature``) (the module
    docstring)."""
    logp = {n: math.log(prior[n]) + z / temperature for n, z in log_evidence.items()}
    top = max(logp.values())
    weight = {n: math.exp(v - top) for n, v in logp.items()}
    total = sum(weight.values())
    return {n: w / total for n, w in weight.items()}


__all__ = ["fit_log_evidence", "laplace_log_evidence", "model_prior", "posterior"]
