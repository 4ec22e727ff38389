"""Conversions between isotropic elastic constants, written once for every law."""

from __future__ import annotations

import math


def bulk_from_shear(shear: float, nu: float) -> float:
    """Bulk modulus K = 2 G (1 + nu) / (3 (1 - 2 nu)) from the shear modulus and Poisson's ratio
    (the paper's Eq. 1 relation with G = mu0)."""
    return 2.0 * shear * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu))


def shear_from_young(young: float, nu: float) -> float:
    """Shear modulus G = E / (2 (1 + nu))."""
    return young / (2.0 * (1.0 + nu))


def dilatational_wave_speed(K: float, mu0: float, density: float, shear_factor: float) -> float:
    """Small-strain dilatational wave speed sqrt((K + 4/3 f mu0) / rho): f scales only the shear
    modulus (the instantaneous viscoelastic factor, 1 for an elastic law; the bulk part does not
    relax)."""
    return math.sqrt((K + 4.0 / 3.0 * shear_factor * mu0) / density)
