"""A compressible neo-Hookean law defined outside the package, as a newcomer would add one: this
module and one line, ``register_law(neo_hookean_law.LAW)`` (tests/test_materials_law_record.py).

W = mu/2 (I1bar - 3) + K/2 (J - 1)^2, I1bar = J^(-2/3) tr C, K = 2 mu (1 + nu) / (3 (1 - 2 nu)):
S_iso = mu J^(-2/3) (I - I1/3 C^-1), S_vol = K J (J - 1) C^-1. Acoustic modulus along principal
direction k (as in cordsim.materials.ogden): l_k^2 W_kk = mu (5/9 I1bar - 1/3 l*_k^2) for the
isochoric part, K J^2 for the volumetric one; the largest is at the smallest stretch, and at
F = I it is K + 4/3 mu.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.jit import point
from cordsim.materials.law import Law, contract, elastic, shear_factor
from cordsim.materials.moduli import bulk_from_shear
from cordsim.materials.params import DENSITY, Param
from cordsim.materials.tensor import det3, right_cauchy_green, sym_inverse


@dataclass(frozen=True)
class NeoHookeanSpec:
    """Shear modulus (Pa), Poisson's ratio, density (kg/m^3)."""

    mu: float
    nu: float
    density: float


class NeoHookeanParams(NamedTuple):
    """Kernel parameters (SI): shear modulus, bulk modulus, reference density."""

    mu: float
    K: float
    density: float


def make_params(spec: NeoHookeanSpec) -> NeoHookeanParams:
    return NeoHookeanParams(mu=spec.mu, K=bulk_from_shear(spec.mu, spec.nu), density=spec.density)


def small_strain_moduli(p: NeoHookeanParams) -> tuple[float, float]:
    return p.K, p.mu


@point
def pk2_split(p, F, shear_factor):
    """PK2 split (cordsim.materials.kernel's contract)."""
    J = det3(F)
    C = right_cauchy_green(F)
    Ci = sym_inverse(C)
    I1 = C[0] + C[1] + C[2]
    scale = J ** (-2.0 / 3.0)
    a, b = p.mu * scale, p.mu * scale * I1 / 3.0
    S_iso = (a - b * Ci[0], a - b * Ci[1], a - b * Ci[2], -b * Ci[3], -b * Ci[4], -b * Ci[5])
    s = p.K * J * (J - 1.0)
    S_vol = (s * Ci[0], s * Ci[1], s * Ci[2], s * Ci[3], s * Ci[4], s * Ci[5])
    smallest = eigvals_sym3(C)[0]
    m = p.K * J * J + shear_factor * p.mu * scale * (5.0 / 9.0 * I1 - smallest / 3.0)
    return S_iso, S_vol, m, 0.5 * p.K * (J - 1.0) ** 2, 0.5 * p.mu * (scale * I1 - 3.0)


@point
def kernel(p, state, q, F, dt):
    return contract(p, state, q, F, dt, pk2_split(elastic(p), F, shear_factor(p)))


LAW = Law(
    name="compressible_neo_hookean",
    parameters=(Param("mu_Pa", "Pa", 0.0, math.inf, False, False, "shear modulus"),
                Param("nu", "1", -1.0, 0.5, False, False, "Poisson's ratio, sets K"),
                DENSITY),
    choices=(),
    spec=NeoHookeanSpec, make_params=make_params, small_strain_moduli=small_strain_moduli,
    kernel=kernel)
