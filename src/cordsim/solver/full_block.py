"""Kinematics and nodal forces of the ``full`` hex8 element (2x2x2 Gauss points, F-bar) for a
block of elements at once, vectorised across the block's elements.

Every block array is flat, row-major with the element of the block (the lane, k < nb) last and a
row stride :data:`S` fixed at compile time (:func:`ix`, :func:`nx`), and every per-lane loop has
a body of plain arithmetic on scalars, so LLVM turns it into SIMD code the way it does the
material laws (:mod:`cordsim.materials.dispatch`; docs/performance.md): in
:data:`cordsim.materials.jit.block` functions (no NRT, NumPy error model), elementary functions
from :mod:`cordsim.materials.vecmath`. Two rules keep the vector loops fast, each measured
(docs/performance.md, item 11): the fixed stride lets LLVM treat all rows of an array as one
address range, so a vectorised loop needs one run-time overlap check per pair of arrays (with a
run-time row stride every row is a range of its own, and the hundreds of pairwise checks cost
more than the loop); and no vectorised loop reads and writes the same element row (sums over the
Gauss points are taken in separate passes or in registers). The quantities are therefore
compile-time row offsets into a few flat arrays (:data:`PT_JXINV`, :data:`EL_L` ...), not named
arrays (a NamedTuple of views): each view would bring a base pointer and a run-time row stride of
its own, and with them the pairwise run-time overlap checks that the first rule removes. The
arithmetic of each lane is that of one element processed on its own (same operations, same
order), so the result does not depend on which elements share a block.

The kinematics run in the trilinear modal basis (:data:`cordsim.solver.hex8.MODES`): nodal
coordinates and velocities are transformed once per element into 8 modes, after which each Gauss
point's dX/dxi, dx/dxi and dv/dxi cost 27 multiply-adds each, and the nodal forces are gathered
back from 7 modal sums (f_a = sum_g sum_k dN_a/dxi_k P_gk, P_g = dv_g (dx/dxi)^-1 sigma_g).

Arrays (rows of :data:`S` lanes): ``nodal`` (:data:`NODAL_ROWS`): X, x, v at the 8 nodes, row
(f 8 + a) 3 + i; ``modal`` (the same rows): their modal coefficients (mode 0, the mean, is not
needed); ``w`` (:data:`N_ROWS`): per Gauss point g the rows ``N_PT g + PT_*``, then the element
rows ``EL_*``; ``fn`` (24): nodal forces, row 3 a + d.
"""

from __future__ import annotations

import math

import numpy as np

from cordsim.materials import vecmath
from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.jit import block, point
from cordsim.solver.hex8 import FACES, GAUSS_XI, MODES

#: lanes per block and the row stride of every block array (a compile-time constant; 64 was
#: the fastest of 16 / 32 / 64 / 128 elements, docs/performance.md)
S = 64

#: the working precision of the block arrays; the float32 twin (:mod:`cordsim.precision`) has
#: np.float32, and gathers the coordinates relative to each element's first node, so that
#: float32 holds their differences (which alone the gradients, volumes and lengths read) to 7
#: digits rather than their distance from the origin
REAL = np.float64
RELATIVE = REAL is not np.float64

#: rows of Gauss point g (from N_PT g): (dx/dxi)^-1 (9, row-major), J = det F, the reference
#: weight det(dX/dxi), F (9, row-major), L det(dx/dxi) (9, row-major), det(dx/dxi)
PT_JXINV, PT_J, PT_W, PT_F, PT_LDV, PT_DV = 0, 9, 10, 11, 20, 29
N_PT = 30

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
#: rows of ``nodal`` and ``modal``: 3 fields x 8 nodes (modes) x 3 components
NODAL_ROWS = 72


def state_points(n_elements: int) -> int:
    """Material-state points of a part of ``n_elements`` ``full`` elements: 8 per element,
    in whole blocks of :data:`S` elements (:func:`point_index`)."""
    return 8 * S * -(-n_elements // S)


def point_index(slots: np.ndarray) -> np.ndarray:
    """Material-state points (n, 8) of the elements at positions ``slots`` of a part's element
    list, Gauss point g in column g: 8 S (i // S) + g S + i % S. Within a block of S slots the
    points are Gauss-point major, the order in which :func:`f_bar` writes them and
    :func:`element_response` and :func:`nodal_forces` read the law's results: contiguous
    vector accesses, where the element-major order 8 i + g made them stride-8 scatters and
    gathers (docs/performance.md, item 13)."""
    slots = np.asarray(slots, dtype=np.int64)
    return ((8 * S) * (slots // S) + slots % S)[:, None] + S * np.arange(8)[None, :]


@point
def ix(row, k):
    """Index of lane ``k`` of row ``row`` in a flat block array (unsigned, so that the address is
    affine in k: no negative-index wrap-around). Inside a lane loop ``row`` must be a
    compile-time constant; a run-time row is a base computed before the loop, ``base = ix(row,
    0)``, and the loop indexes ``base + np.uint64(offset * S) + uk`` written out (LLVM left loops
    scalar that had to bound an unsigned product of a run-time row, and one that took the same
    sum from a helper)."""
    return np.uint64(row * S) + np.uint64(k)


@point
def nx(f, a, i, k):
    """Index of lane ``k`` of field ``f`` (0: X, 1: x, 2: v), node or mode ``a``, component ``i``
    in ``nodal`` or ``modal``."""
    return ix((f * 8 + a) * 3 + i, k)


@block
def gather(geometry, nodes, step, elems, i0, nb, force, nodal, w):
    """Nodal X, x, v of elements ``elems[i0 : i0 + nb]`` into ``nodal``, and the old work term
    f^n . v dt (``force``: f^n by element) and the mass-scaling factor into ``w`` (the
    vectorised stages read only block arrays: an indirect read would leave LLVM unable to bound
    their accesses); coordinates relative to the element's first node where :data:`RELATIVE`.
    ``geometry``, ``nodes``, ``step``: :class:`cordsim.solver.elements.Geometry`,
    :class:`~cordsim.solver.elements.NodalState`, :class:`~cordsim.solver.elements.StepControls`.
    """
    hexes, X = geometry.hexes, geometry.X
    x, v = nodes
    mass_scale, dt_prev = step.mass_scale, step.dt_prev
    for k in range(nb):
        ge = elems[i0 + k]
        w[ix(EL_MASS_SCALE, k)] = mass_scale[ge]
        dot = 0.0
        n0 = hexes[ge, 0]
        for a in range(8):
            nd = hexes[ge, a]
            for i in range(3):
                nodal[nx(0, a, i, k)] = X[nd, i] - (X[n0, i] if RELATIVE else 0.0)
                nodal[nx(1, a, i, k)] = x[nd, i] - (x[n0, i] if RELATIVE else 0.0)
                nodal[nx(2, a, i, k)] = v[nd, i]
                dot += force[ge, a, i] * v[nd, i] * dt_prev
        w[ix(EL_OLD_DOT, k)] = dot


@point
def _mode(nodal, base, m, k):
    """1/8 sum_a MODES[m, a] nodal[f, a, i] of lane ``k`` (``base``: row (8 f) 3 + i), a = 0..7
    in order."""
    def term(a):
        return 0.125 * MODES[m, a] * nodal[base + np.uint64(3 * a * S) + np.uint64(k)]
    return (0.0 + term(0) + term(1) + term(2) + term(3) + term(4) + term(5) + term(6)
            + term(7))


@block
def to_modes(nodal, nb, modal):
    """modal[f, m, i] = 1/8 sum_a MODES[m, a] nodal[f, a, i] for the modes m = 1..7 (exact
    scaling: MODES is +-1)."""
    for f in range(3):
        for m in range(1, 8):
            for i in range(3):
                base, out = nx(f, 0, i, 0), nx(f, m, i, 0)
                for k in range(nb):
                    modal[out + np.uint64(k)] = _mode(nodal, base, m, k)


@point
def _natural_gradient(modal, f, k, p, q, r):
    """du_i/dxi_j (row-major 9-tuple) of field ``f`` at the natural point (p, q, r):
    d/dxi = c1 + c6 eta + c5 zeta + c7 eta zeta, and cyclically (hex8.MODES order)."""
    def row(i):
        c1, c2, c3 = modal[nx(f, 1, i, k)], modal[nx(f, 2, i, k)], modal[nx(f, 3, i, k)]
        c4, c5 = modal[nx(f, 4, i, k)], modal[nx(f, 5, i, k)]
        c6, c7 = modal[nx(f, 6, i, k)], modal[nx(f, 7, i, k)]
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
    rows (:data:`PT_JXINV` ...)."""
    row = ix(N_PT * g, 0)
    for k in range(nb):
        uk = np.uint64(k)
        w0, J0inv = det_inverse(_natural_gradient(modal, 0, k, p, q, r))
        jx = _natural_gradient(modal, 1, k, p, q, r)
        dv, jxinv = det_inverse(jx)  # det(dx/dxi): the current volume weight of the point
        F = _product(jx, J0inv)
        L = _product(_natural_gradient(modal, 2, k, p, q, r), jxinv)
        for n in range(9):
            w[row + np.uint64((PT_JXINV + n) * S) + uk] = jxinv[n]
            w[row + np.uint64((PT_F + n) * S) + uk] = F[n]
            w[row + np.uint64((PT_LDV + n) * S) + uk] = L[n] * dv
        w[row + np.uint64(PT_J * S) + uk] = dv / w0
        w[row + np.uint64(PT_W * S) + uk] = w0
        w[row + np.uint64(PT_DV * S) + uk] = dv


@point
def _point_sum(w, base, k):
    """sum_g w[N_PT g + row] of lane ``k`` (``base``: the row's), g = 0..7 in order."""
    def term(g):
        return w[base + np.uint64(N_PT * g * S) + np.uint64(k)]
    return (0.0 + term(0) + term(1) + term(2) + term(3) + term(4) + term(5) + term(6)
            + term(7))


@point
def _weighted_sum(w, base, k):
    """sum_g w[N_PT g + row] det(dX/dxi)_g of lane ``k`` (``base``: the row's), g = 0..7 in
    order."""
    def term(g):
        return w[base + np.uint64(N_PT * g * S) + np.uint64(k)] * w[ix(N_PT * g + PT_W, k)]
    return (0.0 + term(0) + term(1) + term(2) + term(3) + term(4) + term(5) + term(6)
            + term(7))


@point
def _flag_inverted(w, k):
    """1.0 if some Gauss point of lane ``k`` has J <= 0 (or NaN), else 0.0."""
    def ok(g):
        return w[ix(N_PT * g + PT_J, k)] > 0.0
    return 0.0 if (ok(0) and ok(1) and ok(2) and ok(3) and ok(4) and ok(5) and ok(6)
                   and ok(7)) else 1.0


@block
def element_sums(nb, w):
    """Per element of the block, over its Gauss points: the volume-weighted sums of L and F,
    the current and reference volumes and the inverted flag (some J <= 0 or NaN)."""
    for n in range(9):
        ldv, f, el_l, el_fm = ix(PT_LDV + n, 0), ix(PT_F + n, 0), ix(EL_L + n, 0), ix(EL_FM + n, 0)
        for k in range(nb):
            uk = np.uint64(k)
            w[el_l + uk] = _point_sum(w, ldv, k)
            w[el_fm + uk] = _weighted_sum(w, f, k)
    for k in range(nb):
        w[ix(EL_V, k)] = _point_sum(w, ix(PT_DV, 0), k)
        w[ix(EL_V0, k)] = _point_sum(w, ix(PT_W, 0), k)
        w[ix(EL_BAD, k)] = _flag_inverted(w, k)


@block
def f_bar(w, nb, Fs):
    """F_bar = (J_mean / J)^(1/3) F of point g of lane k into column g S + k of ``Fs``, flat:
    entry n of the row-major F at ``n 8 S + g S + k`` (J_mean = V / V0; an inverted element gets
    F = I, so the law stays finite). The block's points are Gauss-point major, as the material
    state is (:func:`point_index`), so these stores are contiguous vector stores."""
    for g in range(8):
        row = ix(N_PT * g, 0)
        col = np.uint64(g * S)
        for k in range(nb):
            uk = np.uint64(k)
            ratio = w[ix(EL_V, k)] / w[ix(EL_V0, k)] / w[row + np.uint64(PT_J * S) + uk]
            s = vecmath.exp(vecmath.log(ratio) / 3.0)
            bad = w[ix(EL_BAD, k)] != 0.0
            for n in range(9):
                f = s * w[row + np.uint64((PT_F + n) * S) + uk]
                Fs[np.uint64(n * 8 * S) + col + uk] = (1.0 if n % 4 == 0 else 0.0) if bad else f


@point
def length_scale(nodal, k, volume):
    """L_e = V / A_max over the 6 current faces (quad area from the diagonals)."""
    amax = 0.0
    for f in range(6):
        p0, p1, p2, p3 = FACES[f, 0], FACES[f, 1], FACES[f, 2], FACES[f, 3]
        d1x = nodal[nx(1, p2, 0, k)] - nodal[nx(1, p0, 0, k)]
        d1y = nodal[nx(1, p2, 1, k)] - nodal[nx(1, p0, 1, k)]
        d1z = nodal[nx(1, p2, 2, k)] - nodal[nx(1, p0, 2, k)]
        d2x = nodal[nx(1, p3, 0, k)] - nodal[nx(1, p1, 0, k)]
        d2y = nodal[nx(1, p3, 1, k)] - nodal[nx(1, p1, 1, k)]
        d2z = nodal[nx(1, p3, 2, k)] - nodal[nx(1, p1, 2, k)]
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
        ms = w[ix(EL_MASS_SCALE, k)]
        cmax = 0.0
        stored = 0.0
        for g in range(8):
            j = np.uint64(g * S) + np.uint64(k)  # unsigned: affine (no negative-index wrap-around)
            cmax = max(cmax, res[6, j])
            stored += res[7, j] * w[ix(N_PT * g + PT_W, k)]
        V, V0 = w[ix(EL_V, k)], w[ix(EL_V0, k)]
        L = (w[ix(EL_L, k)] / V, w[ix(EL_L + 1, k)] / V, w[ix(EL_L + 2, k)] / V,
             w[ix(EL_L + 3, k)] / V, w[ix(EL_L + 4, k)] / V, w[ix(EL_L + 5, k)] / V,
             w[ix(EL_L + 6, k)] / V, w[ix(EL_L + 7, k)] / V, w[ix(EL_L + 8, k)] / V)
        Fm = (w[ix(EL_FM, k)] / V0, w[ix(EL_FM + 1, k)] / V0, w[ix(EL_FM + 2, k)] / V0,
              w[ix(EL_FM + 3, k)] / V0, w[ix(EL_FM + 4, k)] / V0, w[ix(EL_FM + 5, k)] / V0,
              w[ix(EL_FM + 6, k)] / V0, w[ix(EL_FM + 7, k)] / V0, w[ix(EL_FM + 8, k)] / V0)
        div_v = L[0] + L[4] + L[8]
        length = length_scale(nodal, k, V)
        cs = cmax / math.sqrt(ms)
        rho = density * ms
        qv, Qdt = bulk_viscosity(rho, length, cs, div_v, q1, q2)
        w[ix(EL_C, k)] = cmax
        w[ix(EL_STORED, k)] = stored
        w[ix(EL_QV, k)] = qv
        w[ix(EL_DT, k)] = length / (Qdt + math.sqrt(Qdt * Qdt + cs * cs))
        w[ix(EL_RATE, k)] = effective_rate(L)
        w[ix(EL_STRAIN, k)] = principal_strain(Fm)


@point
def _stress_row(w, row, e, k, dv, s0, s1, s2, s3, s4, s5):
    """Row ``e`` (natural direction) of P = dv (dx/dxi)^-1 sigma at the point whose rows start at
    ``row``, lane ``k``."""
    j0 = w[ix(row + PT_JXINV + 3 * e, k)] * dv
    j1 = w[ix(row + PT_JXINV + 3 * e + 1, k)] * dv
    j2 = w[ix(row + PT_JXINV + 3 * e + 2, k)] * dv
    return j0 * s0 + j1 * s3 + j2 * s5, j0 * s3 + j1 * s1 + j2 * s4, j0 * s5 + j1 * s4 + j2 * s2


@point
def _modal_terms(P0, P1, P2, p, q, r):
    """One column of a point's P (rows P0, P1, P2) as its terms of the modal sums Q_1..Q_7."""
    return (P0, P1, P2, r * P1 + q * P2, r * P0 + p * P2, q * P0 + p * P1,
            q * r * P0 + p * r * P1 + p * q * P2)


@point
def _add_point(res, w, g, k, Q):
    """The modal sums ``Q`` (21-tuple, Q[3 (m - 1) + d]) plus Gauss point ``g``'s terms, P_g =
    dv (dx/dxi)^-1 (sigma_g - q I)."""
    p, q, r = GAUSS_XI[g, 0], GAUSS_XI[g, 1], GAUSS_XI[g, 2]
    row = N_PT * g
    dv = w[ix(row + PT_J, k)] * w[ix(row + PT_W, k)]
    qv = w[ix(EL_QV, k)]
    j = np.uint64(g * S) + np.uint64(k)
    s0, s1, s2 = res[0, j] - qv, res[1, j] - qv, res[2, j] - qv
    s3, s4, s5 = res[3, j], res[4, j], res[5, j]
    a0, a1, a2 = _stress_row(w, row, 0, k, dv, s0, s1, s2, s3, s4, s5)
    b0, b1, b2 = _stress_row(w, row, 1, k, dv, s0, s1, s2, s3, s4, s5)
    c0, c1, c2 = _stress_row(w, row, 2, k, dv, s0, s1, s2, s3, s4, s5)
    t0 = _modal_terms(a0, b0, c0, p, q, r)
    t1 = _modal_terms(a1, b1, c1, p, q, r)
    t2 = _modal_terms(a2, b2, c2, p, q, r)
    return (Q[0] + t0[0], Q[1] + t1[0], Q[2] + t2[0], Q[3] + t0[1], Q[4] + t1[1], Q[5] + t2[1],
            Q[6] + t0[2], Q[7] + t1[2], Q[8] + t2[2], Q[9] + t0[3], Q[10] + t1[3],
            Q[11] + t2[3], Q[12] + t0[4], Q[13] + t1[4], Q[14] + t2[4], Q[15] + t0[5],
            Q[16] + t1[5], Q[17] + t2[5], Q[18] + t0[6], Q[19] + t1[6], Q[20] + t2[6])


@point
def _store_modal_sums(w, k, Q):
    """Q into the rows EL_Q.. of lane ``k`` (written out: a loop indexing the tuple compiles to
    a switch, which keeps the lane loop scalar)."""
    w[ix(EL_Q, k)], w[ix(EL_Q + 1, k)], w[ix(EL_Q + 2, k)] = Q[0], Q[1], Q[2]
    w[ix(EL_Q + 3, k)], w[ix(EL_Q + 4, k)], w[ix(EL_Q + 5, k)] = Q[3], Q[4], Q[5]
    w[ix(EL_Q + 6, k)], w[ix(EL_Q + 7, k)], w[ix(EL_Q + 8, k)] = Q[6], Q[7], Q[8]
    w[ix(EL_Q + 9, k)], w[ix(EL_Q + 10, k)], w[ix(EL_Q + 11, k)] = Q[9], Q[10], Q[11]
    w[ix(EL_Q + 12, k)], w[ix(EL_Q + 13, k)], w[ix(EL_Q + 14, k)] = Q[12], Q[13], Q[14]
    w[ix(EL_Q + 15, k)], w[ix(EL_Q + 16, k)], w[ix(EL_Q + 17, k)] = Q[15], Q[16], Q[17]
    w[ix(EL_Q + 18, k)], w[ix(EL_Q + 19, k)], w[ix(EL_Q + 20, k)] = Q[18], Q[19], Q[20]


@point
def _node_force(w, a, base, k):
    """f_ad = 1/8 sum_m MODES[m, a] Q[m, d] of lane ``k`` (``base``: the row of Q[1, d]),
    m = 1..7 in order."""
    def term(m):
        return MODES[m, a] * w[base + np.uint64(3 * (m - 1) * S) + np.uint64(k)]
    return 0.125 * (0.0 + term(1) + term(2) + term(3) + term(4) + term(5) + term(6) + term(7))


@block
def nodal_forces(res, nb, w, fn):
    """Internal nodal forces of the block's elements into ``fn``: the 8 points' P_g summed into
    the 7 modal sums Q in registers (the points written out: a loop over them inside the lane
    loop would keep it scalar), then f_a = 1/8 sum_m MODES[m, a] Q_m."""
    for k in range(nb):
        Q = (0.0,) * 21
        Q = _add_point(res, w, 0, k, Q)
        Q = _add_point(res, w, 1, k, Q)
        Q = _add_point(res, w, 2, k, Q)
        Q = _add_point(res, w, 3, k, Q)
        Q = _add_point(res, w, 4, k, Q)
        Q = _add_point(res, w, 5, k, Q)
        Q = _add_point(res, w, 6, k, Q)
        Q = _add_point(res, w, 7, k, Q)
        _store_modal_sums(w, k, Q)
    for a in range(8):
        for d in range(3):
            base, out = ix(EL_Q + d, 0), ix(3 * a + d, 0)
            for k in range(nb):
                fn[out + np.uint64(k)] = _node_force(w, a, base, k)
