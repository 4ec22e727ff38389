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

import math
from typing import NamedTuple

import numpy as np

from cordsim.materials.jit import point
from cordsim.materials.kernel import wave_speed
from cordsim.materials.params import ViscoelasticSpec
from cordsim.materials.tensor import push_forward


class QLVParams(NamedTuple):
    """Kernel parameters: the elastic law's parameters, Prony ``G`` (1) and ``beta`` (1/s) per
    term, the weight of the elastic deviatoric stress (1 or 1 - sum G) and the instantaneous
    factor on the deviatoric tangent (1 + sum G or 1)."""

    elastic: NamedTuple
    G: np.ndarray
    beta: np.ndarray
    equilibrium_scale: float
    shear_factor: float


class QLVState(NamedTuple):
    """Per integration point: the elastic isochoric PK2 stress of the previous step ``S_dev_prev``
    (n, 6) and the Prony histories ``H`` (n, n_terms, 6), Voigt, reference configuration."""

    S_dev_prev: np.ndarray
    H: np.ndarray


def make_params(elastic: NamedTuple, spec: ViscoelasticSpec) -> QLVParams:
    """Kernel parameters of the wrapper for one reading."""
    total = float(sum(spec.G))
    overstress = spec.reading == "overstress"
    return QLVParams(elastic=elastic, G=np.array(spec.G), beta=np.array(spec.beta),
                     equilibrium_scale=1.0 if overstress else 1.0 - total,
                     shear_factor=1.0 + total if overstress else 1.0)


def new_state(n_points: int, n_terms: int) -> QLVState:
    """Zero histories (the reference configuration is stress-free)."""
    return QLVState(S_dev_prev=np.zeros((n_points, 6)), H=np.zeros((n_points, n_terms, 6)))


@point
def prony_factors(beta: float, dt: float) -> tuple[float, float]:
    """(g, h) = (exp(-beta dt), (1 - exp(-beta dt)) / (beta dt)); h -> 1 as dt -> 0 and
    g = h = 0 at dt = inf. One exp per call (this runs per point and term every cycle): below
    x = beta dt = 1e-2, where 1 - g would cancel, h is its Taylor series to x^5 (truncation
    x^6 / 5040 < 2e-16); above, 1 - g loses at most eps / x < 2.3e-14 relative."""
    x = beta * dt
    g = math.exp(-x)
    if x < 1e-2:
        return g, 1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x * (1.0 / 120.0
                                                                          - x / 720.0))))
    return g, (1.0 - g) / x


@point
def qlv_update(p, state, q, F, dt, sigma, split):
    """The QLV contract kernel body around an elastic law: ``split`` is the output of the law's
    ``pk2_split(p.elastic, F, p.shear_factor)``; updates row ``q`` of ``state``, writes the
    Cauchy stress into ``sigma`` and returns (c, w)."""
    S_iso, S_vol, m, w_vol, w_iso = split
    H, prev = state.H[q], state.S_dev_prev[q]
    # scalars, not loops over the tuples: this runs per point every cycle, and written out the
    # compiler keeps the six components in registers (2.5x faster than the indexed loops)
    d0, d1, d2 = S_iso[0] - prev[0], S_iso[1] - prev[1], S_iso[2] - prev[2]
    d3, d4, d5 = S_iso[3] - prev[3], S_iso[4] - prev[4], S_iso[5] - prev[5]
    e = p.equilibrium_scale
    t0, t1, t2 = S_vol[0] + e * S_iso[0], S_vol[1] + e * S_iso[1], S_vol[2] + e * S_iso[2]
    t3, t4, t5 = S_vol[3] + e * S_iso[3], S_vol[4] + e * S_iso[4], S_vol[5] + e * S_iso[5]
    for i in range(p.G.shape[0]):
        g, h = prony_factors(p.beta[i], dt)
        G = p.G[i]
        h0, h1, h2 = g * H[i, 0] + h * d0, g * H[i, 1] + h * d1, g * H[i, 2] + h * d2
        h3, h4, h5 = g * H[i, 3] + h * d3, g * H[i, 4] + h * d4, g * H[i, 5] + h * d5
        H[i, 0], H[i, 1], H[i, 2], H[i, 3], H[i, 4], H[i, 5] = h0, h1, h2, h3, h4, h5
        t0, t1, t2, t3, t4, t5 = (t0 + G * h0, t1 + G * h1, t2 + G * h2, t3 + G * h3,
                                  t4 + G * h4, t5 + G * h5)
    prev[0], prev[1], prev[2], prev[3], prev[4], prev[5] = S_iso
    push_forward(F, (t0, t1, t2, t3, t4, t5), sigma)
    return wave_speed(m, p.elastic.density), w_vol + p.equilibrium_scale * w_iso
