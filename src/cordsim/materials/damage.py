"""Ogden-Roxburgh pseudo-elastic softening of the isochoric stress (the ``cord_damage`` effect).

Ogden & Roxburgh (1999, Proc R Soc A 455:2861): with W the isochoric elastic energy of the base
law, per unit reference volume, and W_max its maximum over the history of the point,

    eta = 1 - (1/r) erf((W_max - W) / (m + beta W_max)),    S_iso <- eta S_iso,

so loading on the primary path (W = W_max, eta = 1) is the base law exactly, and unloading is
softer, down to eta = 1 - (1/r) erf(W_max / (m + beta W_max)) at W = 0. The parameters are
``softening`` = 1/r (0 turns the effect off), ``m`` (Pa) and ``beta``. Acting on the elastic
S_iso before the QLV recursion, the Prony terms relax the softened stress. No permanent set.

Energy: the returned isochoric energy is what an unloading at fixed W_max gives back,
int_0^W eta dW' = W - (c/r) (Gi(W_max/c) - Gi((W_max - W)/c)), c = m + beta W_max,
Gi(z) = z erf z + (exp(-z^2) - 1)/sqrt(pi) (the integral of erf), so the solver's "stress power
minus stored energy" counts the energy the softening will dissipate.

Wave speed: the unloading tangent adds the rank-one term (d eta / dW) tau_iso (x) tau_iso to
eta times the base tangent, with d eta / dW = (2 / (r c sqrt(pi))) exp(-((W_max - W)/c)^2); its
longitudinal part along any direction is at most (d eta / dW) tr(tau_iso^2), which is added to the
base law's acoustic modulus (itself an upper bound of eta times it), so the bound stays safe.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

from cordsim.materials import vecmath
from cordsim.materials.params import DamageSpec
from cordsim.materials.tensor import right_cauchy_green

_SQRT_PI = math.sqrt(math.pi)


class DamageParams(NamedTuple):
    """Kernel parameters: 1/r, m (Pa), beta."""

    softening: float
    energy_scale: float
    beta: float


def make_params(spec: DamageSpec) -> DamageParams | None:
    """Kernel parameters from the validated spec; None (no effect) when softening = 0."""
    if spec.softening == 0.0:
        return None
    return DamageParams(spec.softening, spec.energy_scale, spec.beta)


@njit(cache=True, inline="always")
def erf_integral(z: float) -> float:
    """Gi(z) = int_0^z erf(t) dt = z erf z + (exp(-z^2) - 1) / sqrt(pi)."""
    return z * vecmath.erf(z) + vecmath.expm1(-z * z) / _SQRT_PI


@njit(cache=True, inline="always")
def kirchhoff_square_trace(F, S) -> float:
    """tr(tau^2) = tr(S C S C) of the Kirchhoff stress tau = F S F^T (S: PK2 Voigt, C = F^T F)."""
    C = right_cauchy_green(F)
    s = ((S[0], S[3], S[5]), (S[3], S[1], S[4]), (S[5], S[4], S[2]))
    c = ((C[0], C[3], C[5]), (C[3], C[1], C[4]), (C[5], C[4], C[2]))
    tr = 0.0
    for i in range(3):
        for j in range(3):  # (S C)_ij (S C)_ji
            tr += ((s[i][0] * c[0][j] + s[i][1] * c[1][j] + s[i][2] * c[2][j])
                   * (s[j][0] * c[0][i] + s[j][1] * c[1][i] + s[j][2] * c[2][i]))
    return tr


@njit(cache=True, inline="always")
def soften(p, W_max, q, F, S_iso, m, w_iso, shear_factor):
    """Apply the softening at point ``q``: updates ``W_max[0, q]`` and returns (eta S_iso,
    acoustic modulus bound, recoverable isochoric energy). ``shear_factor`` is the instantaneous
    viscoelastic factor that scales the isochoric tangent (1 for an elastic base law)."""
    w_max = max(W_max[0, q], w_iso)
    W_max[0, q] = w_max
    c = p.energy_scale + p.beta * w_max
    y = (w_max - w_iso) / c
    eta = 1.0 - p.softening * vecmath.erf(y)
    d_eta = p.softening * 2.0 / (c * _SQRT_PI) * vecmath.exp(-y * y)
    m_out = m + shear_factor * d_eta * kirchhoff_square_trace(F, S_iso)
    w_out = w_iso - p.softening * c * (erf_integral(w_max / c) - erf_integral(y))
    S = (eta * S_iso[0], eta * S_iso[1], eta * S_iso[2],
         eta * S_iso[3], eta * S_iso[4], eta * S_iso[5])
    return S, m_out, w_out
