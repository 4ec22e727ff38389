"""Closed-form eigenvalues of a symmetric 3x3 matrix (the principal stretches of C = F^T F).

The trigonometric form of Cardano's solution (Smith 1961): with q = tr(A)/3 and B = (A - q I)/p,
p = sqrt(tr((A - q I)^2)/6), the eigenvalues are q + 2 p cos(phi + 2 k pi/3), phi =
acos(det(B)/2)/3. Their spacing loses about half the digits when two are nearly equal; the
laws use them only where that is harmless (the Ogden stress is a matrix function of C
interpolated at these values, :func:`cordsim.materials.ogden.pk2_split`; no eigenvectors are
formed anywhere).
"""

from __future__ import annotations

import math

from cordsim.materials import vecmath
from cordsim.materials.jit import point


Vec3 = tuple[float, float, float]
Voigt = tuple[float, float, float, float, float, float]

_SQRT3 = math.sqrt(3.0)


@point
def eigvals_sym3(a: Voigt) -> Vec3:
    """Eigenvalues, ascending, of the symmetric matrix with Voigt entries ``a``
    (xx, yy, zz, xy, yz, zx)."""
    a00, a11, a22, a01, a12, a02 = a
    q = (a00 + a11 + a22) / 3.0
    b00, b11, b22 = a00 - q, a11 - q, a22 - q
    off = a01 * a01 + a12 * a12 + a02 * a02
    p = math.sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * off) / 6.0)
    if p == 0.0:  # a multiple of I (a select once vectorised: the general branch gives NaN)
        return q, q, q
    r = 1.0 / p
    b00, b11, b22 = b00 * r, b11 * r, b22 * r
    b01, b12, b02 = a01 * r, a12 * r, a02 * r
    half_det = 0.5 * (
        b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02)
    )
    half_det = min(1.0, max(-1.0, half_det))
    cos_phi, sin_phi = vecmath.cos_sin(vecmath.acos(half_det) / 3.0)
    largest = q + 2.0 * p * cos_phi
    # cos(phi + 2 pi / 3) = -cos(phi) / 2 - sin(phi) sqrt(3) / 2
    smallest = q - p * (cos_phi + _SQRT3 * sin_phi)
    middle = 3.0 * q - largest - smallest
    return smallest, middle, largest
