"""Quasi-linear viscoelasticity (paper Eqs. 2-5): a Prony-series wrapper around any elastic law.

Only the deviatoric (isochoric) part of the stress relaxes; the volumetric part stays elastic.
Objectivity: the recursion acts on the isochoric second Piola-Kirchhoff stress S_iso of the
elastic law, a reference-configuration tensor that a superposed rotation leaves unchanged (FEBio's
choice); the total PK2 stress is then pushed forward, sigma = F S F^T / J. (For Ogden S_iso is
deviatoric in the material sense, S_iso : C = 0; for St. Venant-Kirchhoff it is 2 G dev E.) Per Prony term i, with exact exponential
integration of the hereditary integral for S_iso linear in time over the step:

    g_i = exp(-beta_i dt),  h_i = (1 - g_i) / (beta_i dt),
    H_i <- g_i H_i + h_i (S_iso^{n+1} - S_iso^n).

Two readings of the paper, by name:
``overstress``  S = S_vol + S_iso + sum G_i H_i            (instantaneous 1 + sum G_i, long-term 1)
``normalized``  S = S_vol + (1 - sum G_i) S_iso + sum G_i H_i  (instantaneous 1, long-term 1 - sum G_i)
``dt = np.inf`` means fully relaxed (g = h = 0: the histories vanish). The returned wave speed uses
the instantaneous factor on the deviatoric tangent; ``w`` is the equilibrium (long-term) elastic
energy, so the solver's "stress power minus w" is the energy held or dissipated by the Prony terms.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba.extending import overload

from cordsim.materials import vecmath
from cordsim.materials.jit import point, shared
from cordsim.materials.kernel import wave_speed
from cordsim.materials.params import ViscoelasticSpec
from cordsim.materials.tensor import push_forward


class QLVParams(NamedTuple):
    """Kernel parameters: the elastic law's parameters, Prony ``G`` (1) and ``beta`` (1/s) per
    term (tuples: the number of terms is part of the compiled type, so the loop over terms
    unrolls and the loop over points vectorises), the weight of the elastic deviatoric stress
    (1 or 1 - sum G) and the instantaneous factor on the deviatoric tangent (1 + sum G or 1)."""

    elastic: NamedTuple
    G: tuple[float, ...]
    beta: tuple[float, ...]
    equilibrium_scale: float
    shear_factor: float


class QLVState(NamedTuple):
    """``history`` (1 + n_terms, 6, n): slot :data:`PREVIOUS` the elastic isochoric PK2 stress of
    the previous step, slot 1 + i the history H_i of Prony term i; Voigt, reference
    configuration. The point index is last, so a block of consecutive points reads each
    component as one contiguous run (vector loads), and it is one array because LLVM's run-time
    overlap checks of a vectorised loop, which it needs for every array the loop writes, pass
    for the rows of one array but failed (silently falling back to scalar code, 4x slower) for
    two separately allocated ones."""

    history: np.ndarray


def make_params(elastic: NamedTuple, spec: ViscoelasticSpec) -> QLVParams:
    """Kernel parameters of the wrapper for one reading."""
    total = float(sum(spec.G))
    overstress = spec.reading == "overstress"
    return QLVParams(elastic=elastic, G=tuple(map(float, spec.G)),
                     beta=tuple(map(float, spec.beta)),
                     equilibrium_scale=1.0 if overstress else 1.0 - total,
                     shear_factor=1.0 + total if overstress else 1.0)


#: slot of the previous step's elastic isochoric stress in ``QLVState.history``
PREVIOUS = 0


def new_history(n_points: int, n_terms: int, precision: str = "float64") -> np.ndarray:
    """Zero QLV history array (the reference configuration is stress-free), stored in
    ``precision`` (``float32``: half the memory; each update is computed in float64 and
    rounded once when stored)."""
    return np.zeros((1 + n_terms, 6, n_points), dtype=np.dtype(precision))


def new_state(n_points: int, n_terms: int, precision: str = "float64") -> QLVState:
    """Zero histories (the reference configuration is stress-free)."""
    return QLVState(history=new_history(n_points, n_terms, precision))


@point
def prony_factors(beta: float, dt: float) -> tuple[float, float]:
    """(g, h) = (exp(-beta dt), (1 - exp(-beta dt)) / (beta dt)); h -> 1 as dt -> 0 and
    g = h = 0 at dt = inf. One exp per call (this runs per point and term every cycle): below
    x = beta dt = 1e-2, where 1 - g would cancel, h is its Taylor series to x^5 (truncation
    x^6 / 5040 < 2e-16); above, 1 - g loses at most eps / x < 2.3e-14 relative."""
    x = beta * dt
    g = vecmath.exp(-x)
    if x < 1e-2:
        return g, 1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x * (1.0 / 120.0
                                                                          - x / 720.0))))
    return g, (1.0 - g) / x


def _prony_terms(G, beta, H, q, dt, d, t):
    """Advance the Prony histories at point ``q`` by the increment ``d`` of the elastic isochoric
    stress and return ``t`` + sum_i G_i H_i (for njit, below; ``t`` alone without terms)."""


@overload(_prony_terms, inline="always")
def _prony_terms_impl(G, beta, H, q, dt, d, t):
    if len(G.types) == 0:  # an elastic base law in a variant: nothing to advance
        return lambda G, beta, H, q, dt, d, t: t

    def impl(G, beta, H, q, dt, d, t):
        d0, d1, d2, d3, d4, d5 = d
        t0, t1, t2, t3, t4, t5 = t
        for i in range(len(G)):
            g, h = prony_factors(beta[i], dt)  # loop-invariant: hoisted out of a block loop
            s = 1 + i
            h0, h1, h2 = g * H[s, 0, q] + h * d0, g * H[s, 1, q] + h * d1, g * H[s, 2, q] + h * d2
            h3, h4, h5 = g * H[s, 3, q] + h * d3, g * H[s, 4, q] + h * d4, g * H[s, 5, q] + h * d5
            H[s, 0, q], H[s, 1, q], H[s, 2, q] = h0, h1, h2
            H[s, 3, q], H[s, 4, q], H[s, 5, q] = h3, h4, h5
            w = G[i]
            t0, t1, t2 = t0 + w * h0, t1 + w * h1, t2 + w * h2
            t3, t4, t5 = t3 + w * h3, t4 + w * h4, t5 + w * h5
        return t0, t1, t2, t3, t4, t5
    return impl


@shared
def qlv_update(p, state, q, F, dt, split):
    """The QLV contract kernel body around an elastic law: ``split`` is the output of the law's
    ``pk2_split(p.elastic, F, p.shear_factor)``; updates point ``q`` of ``state`` and returns
    (sigma, c, w)."""
    S_iso, S_vol, m, w_vol, w_iso = split
    H = state.history
    # scalars, not loops over the tuples: this runs per point every cycle, and written out the
    # compiler keeps the six components in registers (2.5x faster than the indexed loops)
    prev = PREVIOUS
    d = (S_iso[0] - H[prev, 0, q], S_iso[1] - H[prev, 1, q], S_iso[2] - H[prev, 2, q],
         S_iso[3] - H[prev, 3, q], S_iso[4] - H[prev, 4, q], S_iso[5] - H[prev, 5, q])
    e = p.equilibrium_scale
    t = (S_vol[0] + e * S_iso[0], S_vol[1] + e * S_iso[1], S_vol[2] + e * S_iso[2],
         S_vol[3] + e * S_iso[3], S_vol[4] + e * S_iso[4], S_vol[5] + e * S_iso[5])
    t = _prony_terms(p.G, p.beta, H, q, dt, d, t)
    H[prev, 0, q], H[prev, 1, q], H[prev, 2, q] = S_iso[0], S_iso[1], S_iso[2]
    H[prev, 3, q], H[prev, 4, q], H[prev, 5, q] = S_iso[3], S_iso[4], S_iso[5]
    return push_forward(F, t), wave_speed(m, p.elastic.density), w_vol + e * w_iso
