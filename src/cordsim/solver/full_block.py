"""Kinematics and nodal forces of the ``full`` hex8 element (2x2x2 Gauss points, F-bar) for a
block of elements at once, vectorised across the block's elements.

Every array here has the element of the block (the lane, k < nb) as its last index, and every
per-lane loop has a body of plain arithmetic on scalars, so LLVM turns it into SIMD code the way
it does the material laws (:mod:`cordsim.materials.dispatch`; docs/performance.md): in
:data:`cordsim.materials.jit.block` functions (no NRT, NumPy error model), elementary functions
from :mod:`cordsim.materials.vecmath`, one array per kind of output. The arithmetic of each lane
is that of one element processed on its own (same operations, same order), so the result does not
depend on which elements share a block.

The kinematics run in the trilinear modal basis (:data:`cordsim.solver.hex8.MODES`): nodal
coordinates and velocities are transformed once per element into 8 modes, after which each Gauss
point's dX/dxi, dx/dxi and dv/dxi cost 27 multiply-adds each, and the nodal forces are gathered
back from 7 modal sums (f_a = sum_g sum_k dN_a/dxi_k P_gk, P_g = dv_g (dx/dxi)^-1 sigma_g).

Arrays (B = the block capacity):
``nodal`` (3, 8, 3, B): X, x, v at the 8 nodes; ``modal`` (3, 8, 3, B): their modal coefficients;
``w`` (N_ROWS, B): the work rows, per Gauss point g rows ``N_PT g + PT_*``, then per element rows
``EL_*`` (one array: LLVM's run-time overlap checks of a vectorised loop failed, and the scalar
fallback ran, with the point and element rows in two arrays); ``fn`` (8, 3, B): nodal forces.
"""

from __future__ import annotations

import math

import numpy as np

from cordsim.materials import vecmath
from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.jit import block, point
from cordsim.solver.hex8 import FACES, GAUSS_XI, MODES

#: rows of Gauss point g (from N_PT g): (dx/dxi)^-1 (9, row-major), J = det F, the reference
#: weight det(dX/dxi), F (9, row-major)
PT_JXINV, PT_J, PT_W, PT_F = 0, 9, 10, 11
N_PT = 20

#: element rows: element-mean velocity gradient (9), deformation gradient (9), current and
#: reference volume, inverted flag, the f^n . dx work term, modal force sums Q[m, d] (m = 1..7,
#: 21 rows from EL_Q + 3 (m - 1) + d), largest sound speed, stored energy, bulk viscosity
#: pressure, stable step, effective strain rate, max principal strain, mass-scaling factor
_E = 8 * N_PT
EL_L, EL_FM, EL_V, EL_V0, EL_BAD, EL_OLD_DOT, EL_Q = (_E, _E + 9, _E + 18, _E + 19, _E + 20,
                                                     _E + 21, _E + 22)
EL_C, EL_STORED, EL_QV, EL_DT, EL_RATE, EL_STRAIN, EL_MASS_SCALE = (
    _E + 43, _E + 44, _E + 45, _E + 46, _E + 47, _E + 48, _E + 49)
#: rows of the block's work array ``w``: 8 x N_PT point rows, then the element rows
N_ROWS = _E + 50


@block
def gather(hexes, elems, i0, nb, X, x, v, force, mass_scale, dt_prev, nodal, w):
    """Nodal X, x, v of elements ``elems[i0 : i0 + nb]`` into ``nodal``, the old work term
    f^n . v dt and the mass-scaling factor into ``el``, and the per-element accumulators
    zeroed (the vectorised stages read only block arrays: an indirect read would leave LLVM
    unable to bound their accesses)."""
    for k in range(nb):
        ge = elems[i0 + k]
        w[EL_MASS_SCALE, k] = mass_scale[ge]
        dot = 0.0
        for a in range(8):
            nd = hexes[ge, a]
            for i in range(3):
                nodal[0, a, i, k] = X[nd, i]
                nodal[1, a, i, k] = x[nd, i]
                nodal[2, a, i, k] = v[nd, i]
                dot += force[ge, a, i] * v[nd, i] * dt_prev
        w[EL_OLD_DOT, k] = dot
    for r in range(EL_L, EL_OLD_DOT):
        for k in range(nb):
            w[r, k] = 0.0
    for r in range(EL_Q, EL_Q + 21):
        for k in range(nb):
            w[r, k] = 0.0


@block
def to_modes(nodal, nb, modal):
    """modal[f, m, i] = 1/8 sum_a MODES[m, a] nodal[f, a, i] (exact scaling: MODES is +-1)."""
    for f in range(3):
        for m in range(8):
            for i in range(3):
                for k in range(nb):
                    modal[f, m, i, k] = 0.0
                for a in range(8):
                    w = 0.125 * MODES[m, a]
                    for k in range(nb):
                        modal[f, m, i, k] += w * nodal[f, a, i, k]


@point
def _natural_gradient(modal, f, k, p, q, r):
    """du_i/dxi_j (row-major 9-tuple) of field ``f`` at the natural point (p, q, r):
    d/dxi = c1 + c6 eta + c5 zeta + c7 eta zeta, and cyclically (hex8.MODES order)."""
    def row(i):
        c1, c2, c3 = modal[f, 1, i, k], modal[f, 2, i, k], modal[f, 3, i, k]
        c4, c5, c6, c7 = modal[f, 4, i, k], modal[f, 5, i, k], modal[f, 6, i, k], modal[f, 7, i, k]
        return (c1 + c6 * q + c5 * r + c7 * q * r, c2 + c6 * p + c4 * r + c7 * p * r,
                c3 + c5 * p + c4 * q + c7 * p * q)
    a, b, c = row(0), row(1), row(2)
    return a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]


@point
def det_inverse(A):
    """(det A, inverse of A) of a row-major 9-tuple."""
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = A
    d = (a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20)
         + a02 * (a10 * a21 - a11 * a20))
    s = 1.0 / d
    return d, ((a11 * a22 - a12 * a21) * s, (a02 * a21 - a01 * a22) * s,
               (a01 * a12 - a02 * a11) * s, (a12 * a20 - a10 * a22) * s,
               (a00 * a22 - a02 * a20) * s, (a02 * a10 - a00 * a12) * s,
               (a10 * a21 - a11 * a20) * s, (a01 * a20 - a00 * a21) * s,
               (a00 * a11 - a01 * a10) * s)


@point
def _product(A, B):
    """A B of row-major 9-tuples."""
    def entry(i, j):
        return A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j]
    return (entry(0, 0), entry(0, 1), entry(0, 2), entry(1, 0), entry(1, 1), entry(1, 2),
            entry(2, 0), entry(2, 1), entry(2, 2))


@block
def gauss_point(modal, g, p, q, r, nb, w):
    """Kinematics at Gauss point ``g`` = (p, q, r) of every element of the block: the point's
    rows, and the volume-weighted sums of L and F, the volumes and the inverted flag
    (J <= 0 or NaN) in ``el``."""
    for k in range(nb):
        w0, J0inv = det_inverse(_natural_gradient(modal, 0, k, p, q, r))
        jx = _natural_gradient(modal, 1, k, p, q, r)
        dv, jxinv = det_inverse(jx)  # det(dx/dxi): the current volume weight of the point
        J = dv / w0
        F = _product(jx, J0inv)
        L = _product(_natural_gradient(modal, 2, k, p, q, r), jxinv)
        for n in range(9):
            w[N_PT * g + PT_JXINV + n, k] = jxinv[n]
            w[N_PT * g + PT_F + n, k] = F[n]
            w[EL_L + n, k] += L[n] * dv
            w[EL_FM + n, k] += F[n] * w0
        w[N_PT * g + PT_J, k] = J
        w[N_PT * g + PT_W, k] = w0
        w[EL_V, k] += dv
        w[EL_V0, k] += w0
        w[EL_BAD, k] = w[EL_BAD, k] if J > 0.0 else 1.0


@block
def f_bar(w, nb, Fs):
    """F_bar = (J_mean / J)^(1/3) F of point g of element k into ``Fs[:, :, 8 k + g]``
    (J_mean = V / V0; an inverted element gets F = I, so the law stays finite)."""
    for g in range(8):
        for k in range(nb):
            # loads first, then selects: a load under a condition leaves LLVM unable to bound it
            bad = w[EL_BAD, k] != 0.0
            ratio = w[EL_V, k] / w[EL_V0, k] / w[N_PT * g + PT_J, k]
            s = vecmath.exp(vecmath.log(ratio) / 3.0)
            F = (w[N_PT * g + PT_F, k], w[N_PT * g + PT_F + 1, k], w[N_PT * g + PT_F + 2, k],
                 w[N_PT * g + PT_F + 3, k], w[N_PT * g + PT_F + 4, k], w[N_PT * g + PT_F + 5, k],
                 w[N_PT * g + PT_F + 6, k], w[N_PT * g + PT_F + 7, k], w[N_PT * g + PT_F + 8, k])
            j = np.uint64(8) * np.uint64(k) + np.uint64(g)  # unsigned: affine, no wrap-around
            for n in range(9):
                Fs[n // 3, n % 3, j] = (1.0 if n % 4 == 0 else 0.0) if bad else s * F[n]


@point
def length_scale(nodal, k, volume):
    """L_e = V / A_max over the 6 current faces (quad area from the diagonals)."""
    amax = 0.0
    for f in range(6):
        p0, p1, p2, p3 = FACES[f, 0], FACES[f, 1], FACES[f, 2], FACES[f, 3]
        d1x = nodal[1, p2, 0, k] - nodal[1, p0, 0, k]
        d1y = nodal[1, p2, 1, k] - nodal[1, p0, 1, k]
        d1z = nodal[1, p2, 2, k] - nodal[1, p0, 2, k]
        d2x = nodal[1, p3, 0, k] - nodal[1, p1, 0, k]
        d2y = nodal[1, p3, 1, k] - nodal[1, p1, 1, k]
        d2z = nodal[1, p3, 2, k] - nodal[1, p1, 2, k]
        cx, cy, cz = d1y * d2z - d1z * d2y, d1z * d2x - d1x * d2z, d1x * d2y - d1y * d2x
        amax = max(amax, 0.5 * math.sqrt(cx * cx + cy * cy + cz * cz))
    return volume / amax


@point
def bulk_viscosity(rho, length, c, div_v, q1, q2):
    """LS-DYNA bulk viscosity in compression: pressure q and the step-limiting speed term Q
    (both 0 in expansion; selects, so it vectorises). Shared with the ``reduced`` kernel."""
    compressing = div_v < 0.0
    q = rho * length * (q1 * length * div_v * div_v - q2 * c * div_v)
    return (q if compressing else 0.0), (q1 * length * abs(div_v) + q2 * c if compressing else 0.0)


@point
def effective_rate(L):
    """sqrt(2/3 D':D') of the velocity gradient L (row-major 9-tuple)."""
    tr = (L[0] + L[4] + L[8]) / 3.0
    s = 0.0
    for i in range(3):
        for j in range(3):
            d = 0.5 * (L[3 * i + j] + L[3 * j + i]) - (tr if i == j else 0.0)
            s += d * d
    return math.sqrt(2.0 / 3.0 * s)


@point
def principal_strain(F):
    """Max principal engineering strain lambda_max - 1 of F (row-major 9-tuple)."""
    def col(i, j):
        return F[i] * F[j] + F[3 + i] * F[3 + j] + F[6 + i] * F[6 + j]
    C = (col(0, 0), col(1, 1), col(2, 2), col(0, 1), col(1, 2), col(2, 0))
    return math.sqrt(eigvals_sym3(C)[2]) - 1.0


@block
def element_response(res, nodal, nb, density, q1, q2, w):
    """Per element of the block, from the law's results ``res`` (dispatch.update_block rows):
    the largest sound speed, stored energy, mean L and F, bulk viscosity (LS-DYNA, in
    compression), stable step, effective strain rate and max principal strain, into ``el``."""
    for k in range(nb):
        ms = w[EL_MASS_SCALE, k]
        cmax = 0.0
        stored = 0.0
        for g in range(8):
            j = np.uint64(8 * k + g)  # unsigned: affine address (no negative-index wrap-around)
            cmax = max(cmax, res[6, j])
            stored += res[7, j] * w[N_PT * g + PT_W, k]
        V, V0 = w[EL_V, k], w[EL_V0, k]
        L = (w[EL_L, k] / V, w[EL_L + 1, k] / V, w[EL_L + 2, k] / V,
             w[EL_L + 3, k] / V, w[EL_L + 4, k] / V, w[EL_L + 5, k] / V,
             w[EL_L + 6, k] / V, w[EL_L + 7, k] / V, w[EL_L + 8, k] / V)
        Fm = (w[EL_FM, k] / V0, w[EL_FM + 1, k] / V0, w[EL_FM + 2, k] / V0,
              w[EL_FM + 3, k] / V0, w[EL_FM + 4, k] / V0, w[EL_FM + 5, k] / V0,
              w[EL_FM + 6, k] / V0, w[EL_FM + 7, k] / V0, w[EL_FM + 8, k] / V0)
        div_v = L[0] + L[4] + L[8]
        length = length_scale(nodal, k, V)
        cs = cmax / math.sqrt(ms)
        rho = density * ms
        qv, Qdt = bulk_viscosity(rho, length, cs, div_v, q1, q2)
        w[EL_C, k] = cmax
        w[EL_STORED, k] = stored
        w[EL_QV, k] = qv
        w[EL_DT, k] = length / (Qdt + math.sqrt(Qdt * Qdt + cs * cs))
        w[EL_RATE, k] = effective_rate(L)
        w[EL_STRAIN, k] = principal_strain(Fm)


@point
def _stress_row(w, g, e, k, dv, s0, s1, s2, s3, s4, s5):
    """Row ``e`` (natural direction) of P = dv (dx/dxi)^-1 sigma at point ``g`` of element ``k``."""
    j0 = w[N_PT * g + PT_JXINV + 3 * e, k] * dv
    j1 = w[N_PT * g + PT_JXINV + 3 * e + 1, k] * dv
    j2 = w[N_PT * g + PT_JXINV + 3 * e + 2, k] * dv
    return j0 * s0 + j1 * s3 + j2 * s5, j0 * s3 + j1 * s1 + j2 * s4, j0 * s5 + j1 * s4 + j2 * s2


@point
def _add_modal(w, k, d, P0, P1, P2, p, q, r):
    """Add column ``d`` of a point's P (rows P0, P1, P2) to the modal sums Q_1..Q_7."""
    w[EL_Q + d, k] += P0
    w[EL_Q + 3 + d, k] += P1
    w[EL_Q + 6 + d, k] += P2
    w[EL_Q + 9 + d, k] += r * P1 + q * P2
    w[EL_Q + 12 + d, k] += r * P0 + p * P2
    w[EL_Q + 15 + d, k] += q * P0 + p * P1
    w[EL_Q + 18 + d, k] += q * r * P0 + p * r * P1 + p * q * P2


@block
def nodal_forces(res, nb, w, fn):
    """Internal nodal forces of the block's elements into ``fn``: P_g = dv (dx/dxi)^-1 (sigma_g
    - q I) summed into the 7 modal sums Q, then f_a = 1/8 sum_m MODES[m, a] Q_m."""
    for g in range(8):
        p, q, r = GAUSS_XI[g, 0], GAUSS_XI[g, 1], GAUSS_XI[g, 2]
        for k in range(nb):
            dv = w[N_PT * g + PT_J, k] * w[N_PT * g + PT_W, k]
            qv = w[EL_QV, k]
            j = np.uint64(8 * k + g)
            s0, s1, s2 = res[0, j] - qv, res[1, j] - qv, res[2, j] - qv
            s3, s4, s5 = res[3, j], res[4, j], res[5, j]
            a0, a1, a2 = _stress_row(w, g, 0, k, dv, s0, s1, s2, s3, s4, s5)
            b0, b1, b2 = _stress_row(w, g, 1, k, dv, s0, s1, s2, s3, s4, s5)
            c0, c1, c2 = _stress_row(w, g, 2, k, dv, s0, s1, s2, s3, s4, s5)
            _add_modal(w, k, 0, a0, b0, c0, p, q, r)
            _add_modal(w, k, 1, a1, b1, c1, p, q, r)
            _add_modal(w, k, 2, a2, b2, c2, p, q, r)
    for a in range(8):
        for d in range(3):
            for k in range(nb):
                acc = 0.0
                for m in range(1, 8):
                    acc += MODES[m, a] * w[EL_Q + 3 * (m - 1) + d, k]
                fn[a, d, k] = 0.125 * acc
