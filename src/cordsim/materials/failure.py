"""Pia tearing as continuum damage beyond a failure strain (the ``pia_failure`` effect).

The damage driver is kappa, the largest maximum principal engineering strain the point has seen
(lambda_max - 1 from C = F^T F, the measure of the solver's ``max_principal_strain`` and of the
paper's Fig. 13), so the softening is irreversible. The stress scale

    s(kappa) = 1 - (1 - residual) clip((kappa - failure_strain) / band_strain, 0, 1)

multiplies the isochoric stress always and the volumetric stress when it is tensile (positive
trace: J > 1 for Ogden, tr E > 0 for St. Venant-Kirchhoff): a torn membrane carries neither shear
nor tension but still resists being compressed. Below the failure
strain s = 1 (the base law exactly); after ``failure_strain + band_strain`` the stress is the
``residual`` fraction, also on unloading and reloading (no recovery). No element is eroded.

Wave speed: with s frozen the tangent is s times the base tangent; while kappa grows inside the
band the extra term -s' sigma (x) d kappa is a softening (negative) one. Either way the base
law's acoustic modulus bounds it from above, so it is returned unchanged (a safe bound).
Energy: s times the base energy (recoverable at the frozen s); the rest is dissipated.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.params import FailureSpec
from cordsim.materials.tensor import right_cauchy_green


class FailureParams(NamedTuple):
    """Kernel parameters: onset strain, band, residual fraction."""

    failure_strain: float
    band_strain: float
    residual: float


def make_params(spec: FailureSpec) -> FailureParams | None:
    """Kernel parameters from the validated spec; None (no effect) when residual = 1."""
    if spec.residual == 1.0:
        return None
    return FailureParams(spec.failure_strain, spec.band_strain, spec.residual)


@njit(cache=True, inline="always")
def stress_scale(p, kappa: float) -> float:
    """s(kappa): 1 below the failure strain, down to ``residual`` across the band."""
    x = min(max((kappa - p.failure_strain) / p.band_strain, 0.0), 1.0)
    return 1.0 - (1.0 - p.residual) * x


@njit(cache=True, inline="always")
def degrade(p, kappa, q, F, S_iso, S_vol, w_vol, w_iso):
    """Apply the tearing at point ``q``: updates ``kappa[0, q]`` and returns the scaled
    (S_iso, S_vol, w_vol, w_iso)."""
    strain = math.sqrt(eigvals_sym3(right_cauchy_green(F))[2]) - 1.0
    k = max(kappa[0, q], strain)
    kappa[0, q] = k
    s = stress_scale(p, k)
    v = s if S_vol[0] + S_vol[1] + S_vol[2] > 0.0 else 1.0
    return ((s * S_iso[0], s * S_iso[1], s * S_iso[2], s * S_iso[3], s * S_iso[4], s * S_iso[5]),
            (v * S_vol[0], v * S_vol[1], v * S_vol[2], v * S_vol[3], v * S_vol[4], v * S_vol[5]),
            v * w_vol, s * w_iso)
