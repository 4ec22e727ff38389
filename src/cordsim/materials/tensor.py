"""Small tensor helpers shared by the laws: Voigt assembly, determinant, push-forward.

Voigt order is LS-DYNA's ``xx, yy, zz, xy, yz, zx`` (docs/architecture.md); symmetric tensors are
stored without engineering factors (stress-like). Inside the kernels small vectors and symmetric
tensors are tuples (3 or 6 floats), so a point update allocates no arrays. A deformation gradient
``F`` is indexed ``F[i][j]``: a nested 3-tuple in the solver's block loops (values, no memory
reads, so the loops vectorise) or a (3, 3) array from Python.
"""

from __future__ import annotations

import math

from cordsim.materials.eigen import Voigt
from cordsim.materials.jit import point

#: Voigt slot -> (row, column)
VOIGT = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (2, 0))


@point
def det3(F) -> float:
    """Determinant of a 3 x 3 matrix ``F[i][j]``."""
    return (F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1])
            - F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0])
            + F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]))


@point
def right_cauchy_green(F) -> Voigt:
    """C = F^T F in Voigt form."""
    def col(i, j):
        return F[0][i] * F[0][j] + F[1][i] * F[1][j] + F[2][i] * F[2][j]
    return col(0, 0), col(1, 1), col(2, 2), col(0, 1), col(1, 2), col(2, 0)


@point
def sym_square(a: Voigt) -> Voigt:
    """A A of the symmetric matrix with Voigt entries ``a``."""
    a00, a11, a22, a01, a12, a02 = a
    return (a00 * a00 + a01 * a01 + a02 * a02, a01 * a01 + a11 * a11 + a12 * a12,
            a02 * a02 + a12 * a12 + a22 * a22, a00 * a01 + a01 * a11 + a02 * a12,
            a01 * a02 + a11 * a12 + a12 * a22, a00 * a02 + a01 * a12 + a02 * a22)


@point
def sym_inverse(a: Voigt) -> Voigt:
    """Inverse of the symmetric matrix with Voigt entries ``a`` (adjugate over determinant)."""
    a00, a11, a22, a01, a12, a02 = a
    i00, i11, i22 = a11 * a22 - a12 * a12, a00 * a22 - a02 * a02, a00 * a11 - a01 * a01
    i01, i12, i02 = a02 * a12 - a01 * a22, a01 * a02 - a00 * a12, a01 * a12 - a02 * a11
    r = 1.0 / (a00 * i00 + a01 * i01 + a02 * i02)
    return i00 * r, i11 * r, i22 * r, i01 * r, i12 * r, i02 * r


@point
def push_forward(F, S: Voigt) -> Voigt:
    """Cauchy stress F S F^T / det F (Voigt) from the second Piola-Kirchhoff ``S``.

    An inverted point (det F <= 0) gets NaN stress, for every law, so the solver's NaN check stops
    the run there instead of integrating a finite but meaningless stress."""
    J = det3(F)
    inv_J = 1.0 / J if J > 0.0 else math.nan

    def component(i, j):
        # (F S)_i. row, then dotted with F_j.
        a0 = F[i][0] * S[0] + F[i][1] * S[3] + F[i][2] * S[5]
        a1 = F[i][0] * S[3] + F[i][1] * S[1] + F[i][2] * S[4]
        a2 = F[i][0] * S[5] + F[i][1] * S[4] + F[i][2] * S[2]
        return inv_J * (a0 * F[j][0] + a1 * F[j][1] + a2 * F[j][2])
    return (component(0, 0), component(1, 1), component(2, 2), component(0, 1), component(1, 2),
            component(2, 0))
