"""Modified (decoupled) Ogden law, paper Eq. 1, for N terms (the paper uses one).

W = sum_p mu_p / alpha_p (l1*^a_p + l2*^a_p + l3*^a_p - 3) + U(J),  l* = J^(-1/3) l,
mu0 = sum_p mu_p alpha_p / 2,  K = 2 mu0 (1 + nu) / (3 (1 - 2 nu)),
U = K/2 (J - 1)^2 (``bulk_form: paper``, Eq. 1) or U = K (J - 1 - ln J) (``lsdyna``, MAT_077_O).

Stresses come from the principal stretches l_k (eigenvalues of C = F^T F, the same as those of
b = F F^T): the principal Kirchhoff stresses are tau_k = sum_p mu_p (l*_k^a - (1/3) sum_j l*_j^a)
+ J U'(J), and the PK2 stress in the reference frame, S = sum_k tau_k / l_k^2 N_k N_k^T, is formed
as a matrix function of C from the eigenvalues alone (:func:`pk2_split`), then pushed forward by
the kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from cordsim.materials import vecmath
from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.jit import point
from cordsim.materials.law import Law, contract, elastic, shear_factor
from cordsim.materials.moduli import bulk_from_shear
from cordsim.materials.params import DENSITY, Choice, Param
from cordsim.materials.tensor import det3, right_cauchy_green, sym_inverse, sym_square


@dataclass(frozen=True)
class OgdenSpec:
    """One-term modified Ogden law, SI."""

    mu: float
    alpha: float
    nu: float
    density: float
    bulk_form: str = "paper"


class OgdenParams(NamedTuple):
    """Kernel parameters (SI): Ogden terms ``mu`` and ``alpha`` (tuples, one entry per term, so
    the loop over terms unrolls at compile time), bulk modulus K, reference density, and the bulk
    form (``lsdyna_bulk``: K (J-1-ln J) instead of K/2 (J-1)^2)."""

    mu: tuple[float, ...]
    alpha: tuple[float, ...]
    K: float
    density: float
    lsdyna_bulk: bool


def make_params(spec: OgdenSpec) -> OgdenParams:
    """Kernel parameters from the validated spec (K from mu0 = mu alpha / 2 and nu, Eq. 1)."""
    mu0 = spec.mu * spec.alpha / 2.0
    return OgdenParams(mu=(float(spec.mu),), alpha=(float(spec.alpha),),
                       K=bulk_from_shear(mu0, spec.nu), density=spec.density,
                       lsdyna_bulk=spec.bulk_form == "lsdyna")


def small_strain_moduli(p: OgdenParams) -> tuple[float, float]:
    """(K, mu0) for the initial wave speed."""
    return p.K, sum(m * a for m, a in zip(p.mu, p.alpha)) / 2.0


@point
def _power_divided_difference(c_i, g_i, delta, beta):
    """Divided difference g[c_i, c_i + delta] of g(c) = k c^beta, given g_i = g(c_i), without
    cancellation: g(c_i + delta) - g_i = g_i expm1(beta log1p(delta / c_i)); the limit
    beta g_i / c_i = g'(c_i) at delta = 0 (repeated eigenvalue)."""
    if delta == 0.0:
        return beta * g_i / c_i
    return g_i * vecmath.expm1(beta * vecmath.log1p(delta / c_i)) / delta


@point
def _exp_from_expm1(e, x):
    """exp(x) given e = expm1(x): e + 1 is exact to 2 ulp while e > -1/2; below, where e + 1
    would keep only the digits of 1 + e (l*^a of a strongly compressed direction), exp anew."""
    return e + 1.0 if e > -0.5 else vecmath.exp(x)


@point
def pk2_split(p, F, shear_factor):
    """PK2 split of the modified Ogden law (see :mod:`cordsim.materials.kernel` for the contract).

    Eigenvalues only, no eigenvectors. With c_k = l_k^2 (eigenvalues of C = F^T F) the isochoric
    PK2 stress is S_iso = sum_k tau_k / c_k N_k N_k^T, tau_k = sum_p mu_p (l*_k^a - 1 - s/3),
    s = sum_j (l*_j^a - 1). Per term, l*_k^a / c_k = g(c_k) with g(c) = k c^(a/2 - 1),
    k = J_e^(-a/3), a smooth scalar function of c_k alone, so sum_k g(c_k) N_k N_k^T = g(C), the
    matrix function, which equals the quadratic that interpolates g at the three eigenvalues
    (Sylvester), in Newton form g(C) = g[c0] I + g[c0,c1] A + g[c0,c1,c2] A (A - (c1 - c0) I),
    A = C - c0 I; the rest is -(1 + s/3) C^-1. The divided differences are formed without
    cancellation (expm1/log1p, and the exact limits at repeated eigenvalues), and a node error
    of the trigonometric eigenvalues moves an interpolant of a smooth g only to second order, so
    nearly equal stretches need no special care. S_vol = J U'(J) C^-1 needs no eigen-solve. This
    replaced an eigenvector construction that cost more than the rest of the law.

    Acoustic modulus (the current tangent, so it grows as alpha = 12.58 stiffens): for a
    longitudinal wave along principal direction k, rho0 c^2 = l_k^2 d^2W/dl_k^2 (the principal
    component of the first elasticity tensor, pushed forward: A_kkkk l_k^2 / J over rho0 / J).
    Since tau_k = l_k dW/dl_k, l_k^2 W_kk = d tau_k / d ln l_k - tau_k. For the isochoric part
    d tau_k / d ln l_k = sum_p mu_p alpha_p (l*_k^a / 3 + sum_j l*_j^a / 9) (d ln l*_j / d ln l_k
    = delta_jk - 1/3); for the volumetric part l_k^2 U_kk = J^2 U''(J): K J^2 (paper) or K
    (lsdyna). The largest over k is returned; at F = I it is K + 4/3 mu0."""
    J = det3(F)
    if not J > 0.0:  # inverted point: NaN everywhere (the push-forward also flags it)
        nan = math.nan
        nan6 = (nan, nan, nan, nan, nan, nan)
        return nan6, nan6, nan, nan, nan
    C = right_cauchy_green(F)
    c0, c1, c2 = eigvals_sym3(C)
    # ln l*_k^2 = ln c_k - (1/3) sum_j ln c_j: J of the isochoric part from the same eigenvalues
    # makes sum_k ln l*_k = 0 hold to round-off, and expm1 keeps e_k accurate, so w and tau stay
    # accurate at small strain where l*^a - 1/3 sum l*^a cancels; the volumetric part uses det F
    ln0, ln1, ln2 = vecmath.log(c0), vecmath.log(c1), vecmath.log(c2)
    mean = (ln0 + ln1 + ln2) / 3.0
    b0, b1, b2 = ln0 - mean, ln1 - mean, ln2 - mean
    d01, d12, d02 = c1 - c0, c2 - c1, c2 - c0
    g0_sum = g01_sum = g012_sum = 0.0  # divided differences of sum_p mu_p g_p(c)
    inv_sum = 0.0  # sum_p mu_p (1 + s_p / 3), the factor on -C^-1
    m0 = m1 = m2 = 0.0  # isochoric l_k^2 W_kk
    w_iso = 0.0
    for t in range(len(p.mu)):
        mu, half_a = p.mu[t], 0.5 * p.alpha[t]
        e0, e1, e2 = (vecmath.expm1(half_a * b0), vecmath.expm1(half_a * b1),
                      vecmath.expm1(half_a * b2))
        s = e0 + e1 + e2  # sum_k l*_k^a - 3
        beta = half_a - 1.0
        g0, g1 = _exp_from_expm1(e0, half_a * b0) / c0, _exp_from_expm1(e1, half_a * b1) / c1
        g01 = _power_divided_difference(c0, g0, d01, beta)
        g12 = _power_divided_difference(c1, g1, d12, beta)
        g012 = (g12 - g01) / d02 if d02 > 0.0 else 0.5 * beta * (beta - 1.0) * g0 / (c0 * c0)
        g0_sum += mu * g0
        g01_sum += mu * g01
        g012_sum += mu * g012
        inv_sum += mu * (1.0 + s / 3.0)
        t0, t1, t2 = mu * (e0 - s / 3.0), mu * (e1 - s / 3.0), mu * (e2 - s / 3.0)
        d = 2.0 * mu * half_a * (s + 3.0) / 9.0
        m0 += 2.0 * mu * half_a * (e0 + 1.0) / 3.0 + d - t0
        m1 += 2.0 * mu * half_a * (e1 + 1.0) / 3.0 + d - t1
        m2 += 2.0 * mu * half_a * (e2 + 1.0) / 3.0 + d - t2
        w_iso += mu / (2.0 * half_a) * s
    if p.lsdyna_bulk:
        w_vol, J_p, m_vol = p.K * (J - 1.0 - vecmath.log(J)), p.K * (J - 1.0), p.K
    else:
        w_vol, J_p, m_vol = 0.5 * p.K * (J - 1.0) * (J - 1.0), p.K * J * (J - 1.0), p.K * J * J
    A = (C[0] - c0, C[1] - c0, C[2] - c0, C[3], C[4], C[5])
    A2 = sym_square(A)
    Ci = sym_inverse(C)
    S_iso = (g0_sum + g01_sum * A[0] + g012_sum * (A2[0] - d01 * A[0]) - inv_sum * Ci[0],
             g0_sum + g01_sum * A[1] + g012_sum * (A2[1] - d01 * A[1]) - inv_sum * Ci[1],
             g0_sum + g01_sum * A[2] + g012_sum * (A2[2] - d01 * A[2]) - inv_sum * Ci[2],
             g01_sum * A[3] + g012_sum * (A2[3] - d01 * A[3]) - inv_sum * Ci[3],
             g01_sum * A[4] + g012_sum * (A2[4] - d01 * A[4]) - inv_sum * Ci[4],
             g01_sum * A[5] + g012_sum * (A2[5] - d01 * A[5]) - inv_sum * Ci[5])
    S_vol = (J_p * Ci[0], J_p * Ci[1], J_p * Ci[2], J_p * Ci[3], J_p * Ci[4], J_p * Ci[5])
    return S_iso, S_vol, m_vol + shear_factor * max(m0, m1, m2), w_vol, w_iso


@point
def kernel(p, state, q, F, dt):
    """Contract kernel (docs/architecture.md) of the bare, QLV-wrapped or effect-variant law."""
    return contract(p, state, q, F, dt, pk2_split(elastic(p), F, shear_factor(p)))


LAW = Law(
    name="ogden",
    parameters=(
        Param("mu_Pa", "Pa", 0.0, math.inf, False, False,
              "Ogden coefficient mu (mu0 = mu alpha / 2)"),
        Param("alpha", "1", 0.0, 50.0, False, True, "Ogden exponent alpha"),
        Param("nu", "1", 0.0, 0.5, True, False, "Poisson's ratio, sets K (paper Eq. 1)"),
        DENSITY,
    ),
    choices=(
        Choice("bulk_form", ("paper", "lsdyna"), "paper: K/2 (J-1)^2 (Eq. 1); lsdyna: K (J-1-ln J)"),
    ),
    spec=OgdenSpec, make_params=make_params, small_strain_moduli=small_strain_moduli, kernel=kernel)
