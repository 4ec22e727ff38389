"""Linear elastic law for large deformation: St. Venant-Kirchhoff.

In this total Lagrangian code "linear elastic" (the comparison pia, E = 39.3 MPa) is taken as
St. Venant-Kirchhoff, S = lambda tr(E) I + 2 G E with the Green-Lagrange strain E = (C - I)/2 and
sigma = F S F^T / J: Hooke's law at small strain, objective at any rotation. (Like every SVK law
it softens in strong compression: the uniaxial nominal stress peaks at a stretch of 1/sqrt(3).)
Split for the viscoelastic wrapper: S_vol = K tr(E) I, S_iso = 2 G dev(E) (K = lambda + 2G/3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.jit import point
from cordsim.materials.law import Law, contract, elastic, shear_factor
from cordsim.materials.moduli import bulk_from_shear, shear_from_young
from cordsim.materials.params import DENSITY, Param
from cordsim.materials.tensor import right_cauchy_green


@dataclass(frozen=True)
class LinearElasticSpec:
    """St. Venant-Kirchhoff law from E and nu, SI."""

    E: float
    nu: float
    density: float


class LinearElasticParams(NamedTuple):
    """Kernel parameters (SI): bulk modulus K, shear modulus G, reference density."""

    K: float
    G: float
    density: float


def make_params(spec: LinearElasticSpec) -> LinearElasticParams:
    """Kernel parameters from the validated spec (the E, nu -> K, G conversion happens here)."""
    G = shear_from_young(spec.E, spec.nu)
    return LinearElasticParams(K=bulk_from_shear(G, spec.nu), G=G, density=spec.density)


def small_strain_moduli(p: LinearElasticParams) -> tuple[float, float]:
    """(K, initial shear modulus) for the initial wave speed."""
    return p.K, p.G


@point
def pk2_split(p, F, shear_factor):
    """PK2 split of St. Venant-Kirchhoff (see :mod:`cordsim.materials.kernel` for the contract).

    Acoustic modulus: with principal stretches l_k of C, W_kk = S_k + l_k^2 (lambda + 2G), so the
    longitudinal modulus along a principal direction is l_k^2 S_k + l_k^4 (K + 4/3 G)."""
    C = right_cauchy_green(F)
    tr_E = 0.5 * (C[0] + C[1] + C[2] - 3.0)
    # dev(E) = C/2 - (1/2 + tr E / 3) I; w_iso = G dev(E) : dev(E) (shear slots twice)
    d = (0.5 * C[0] - 0.5 - tr_E / 3.0, 0.5 * C[1] - 0.5 - tr_E / 3.0, 0.5 * C[2] - 0.5 - tr_E / 3.0,
         0.5 * C[3], 0.5 * C[4], 0.5 * C[5])
    w_iso = p.G * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
                   + 2.0 * (d[3] * d[3] + d[4] * d[4] + d[5] * d[5]))
    S_iso = (2.0 * p.G * d[0], 2.0 * p.G * d[1], 2.0 * p.G * d[2],
             2.0 * p.G * d[3], 2.0 * p.G * d[4], 2.0 * p.G * d[5])
    p_vol = p.K * tr_E
    S_vol = (p_vol, p_vol, p_vol, 0.0, 0.0, 0.0)
    m = 0.0
    for lam2 in eigvals_sym3(C):
        s_dev = p.G * (lam2 - 1.0 - 2.0 * tr_E / 3.0)
        m_k = lam2 * (p_vol + shear_factor * s_dev) + lam2 * lam2 * (
            p.K + shear_factor * 4.0 / 3.0 * p.G)
        m = max(m, m_k)
    return S_iso, S_vol, m, 0.5 * p.K * tr_E * tr_E, w_iso


@point
def kernel(p, state, q, F, dt):
    """Contract kernel (docs/architecture.md) of the bare, QLV-wrapped or effect-variant law."""
    return contract(p, state, q, F, dt, pk2_split(elastic(p), F, shear_factor(p)))


LAW = Law(
    name="linear_elastic",
    parameters=(
        Param("E_Pa", "Pa", 0.0, math.inf, False, False, "Young's modulus"),
        Param("nu", "1", -1.0, 0.5, False, False, "Poisson's ratio"),
        DENSITY,
    ),
    choices=(),
    spec=LinearElasticSpec, make_params=make_params, small_strain_moduli=small_strain_moduli,
    kernel=kernel)
