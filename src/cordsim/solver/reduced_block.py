"""Kinematics and nodal forces of the ``reduced`` hex8 element (one point, Flanagan-Belytschko
mean gradient, stiffness-form hourglass control) for a block of elements at once, vectorised
across the block the way :mod:`cordsim.solver.full_block` does the ``full`` element: in every
array the lane (the element of the block, k < nb) runs fastest, each per-lane loop is plain
arithmetic on scalars, and a lane's arithmetic is that of its element processed on its own (same
operations, same order), so results do not depend on which elements share a block.

The block arrays are flat with the compile-time row stride of the ``full`` element's
(:func:`cordsim.solver.full_block.ix`; why, in that module's docstring). The element's rows live
in the work array of :func:`cordsim.solver.full_block.gather` (which fills its old-work and
mass-scaling rows), from row :data:`R0` on.
"""

from __future__ import annotations

import math

import numpy as np

from cordsim.materials.dispatch import OUT_C, OUT_W
from cordsim.materials.jit import block, point
from cordsim.solver import full_block as fb

#: rows from R0: reference mean gradient B (24, row 3 a + s), hourglass vectors gamma (32, row
#: 4 a + m), reference volume, hourglass stiffness, J = det F, F^-1 (9, row-major), current
#: gradients gx = B F^-1 (24, row 3 a + s), velocity gradient L (9), hourglass displacements q
#: (12, row 3 m + r), current volume, the stress less the bulk viscosity pressure (6, Voigt),
#: then the element results: sound speed, stored and hourglass energy, strain rate, strain,
#: stable step
R0 = fb.N_ROWS
R_B, R_GAMMA, R_V0, R_KHG, R_J, R_FINV = R0, R0 + 24, R0 + 56, R0 + 57, R0 + 58, R0 + 59
R_GX, R_L, R_QH, R_V, R_SIG = R0 + 68, R0 + 92, R0 + 101, R0 + 113, R0 + 114
R_C, R_STORED, R_HG, R_RATE, R_STRAIN, R_DT = (R0 + 120, R0 + 121, R0 + 122, R0 + 123, R0 + 124,
                                               R0 + 125)
#: rows of the reduced kernel's work array
N_ROWS = R0 + 126

# The sums over the 8 nodes are written out (from 0.0, in node order: the scalar kernel's
# accumulation), and every loop nested in a loop over lanes either unrolls from compile-time
# trip counts or sits outside it: LLVM vectorises only innermost loops, and left a lane loop with
# a nested node loop scalar.


@block
def gather_reference(geometry, elems, i0, nb, w):
    """The reference data of elements ``elems[i0 : i0 + nb]`` (``geometry``, a
    :class:`cordsim.solver.elements.Geometry`) into the block's rows: an indirect read left in a
    vectorised stage would keep it scalar."""
    B, V0, gamma, hg_stiffness = geometry.B, geometry.V0, geometry.gamma, geometry.hg_stiffness
    for k in range(nb):
        ge = elems[i0 + k]
        for a in range(8):
            for s in range(3):
                w[fb.ix(R_B + 3 * a + s, k)] = B[ge, a, s]
            for m in range(4):
                w[fb.ix(R_GAMMA + 4 * a + m, k)] = gamma[ge, a, m]
        w[fb.ix(R_V0, k)] = V0[ge]
        w[fb.ix(R_KHG, k)] = hg_stiffness[ge]


@point
def _nodal_sum(nodal, f, r, w, row, s, k):
    """sum_a nodal[f, a, r] w[row + 3 a + s] of lane ``k``, a = 0..7 in order."""
    def term(a):
        return nodal[fb.nx(f, a, r, k)] * w[fb.ix(row + 3 * a + s, k)]
    return (0.0 + term(0) + term(1) + term(2) + term(3) + term(4) + term(5) + term(6)
            + term(7))


@point
def _nodal_sum9(nodal, f, w, row, k):
    """The row-major 3 x 3 of :func:`_nodal_sum` over r, s."""
    return (_nodal_sum(nodal, f, 0, w, row, 0, k), _nodal_sum(nodal, f, 0, w, row, 1, k),
            _nodal_sum(nodal, f, 0, w, row, 2, k), _nodal_sum(nodal, f, 1, w, row, 0, k),
            _nodal_sum(nodal, f, 1, w, row, 1, k), _nodal_sum(nodal, f, 1, w, row, 2, k),
            _nodal_sum(nodal, f, 2, w, row, 0, k), _nodal_sum(nodal, f, 2, w, row, 1, k),
            _nodal_sum(nodal, f, 2, w, row, 2, k))


@block
def kinematics(nodal, nb, w, Fs):
    """F = sum_a x_a B_a^T, J = det F, the current gradients gx_a = B_a F^-1 and the velocity
    gradient L = sum_a v_a gx_a^T of every lane; the law's F into ``Fs`` (the identity for an
    inverted element, J <= 0 or NaN, so the law stays finite)."""
    for k in range(nb):
        F = _nodal_sum9(nodal, 1, w, R_B, k)
        J, Finv = fb.det_inverse(F)
        w[fb.ix(R_J, k)] = J
        bad = not J > 0.0
        for n in range(9):
            Fs[n // 3, n % 3, k] = (1.0 if n % 4 == 0 else 0.0) if bad else F[n]
            w[fb.ix(R_FINV + n, k)] = Finv[n]
    for a in range(8):
        b, gx = fb.ix(R_B + 3 * a, 0), fb.ix(R_GX + 3 * a, 0)
        for k in range(nb):
            uk = np.uint64(k)
            b0, b1 = w[b + uk], w[b + np.uint64(fb.S) + uk]
            b2 = w[b + np.uint64(2 * fb.S) + uk]
            for s in range(3):
                w[gx + np.uint64(s * fb.S) + uk] = (b0 * w[fb.ix(R_FINV + s, k)]
                                                    + b1 * w[fb.ix(R_FINV + 3 + s, k)]
                                                    + b2 * w[fb.ix(R_FINV + 6 + s, k)])
    for k in range(nb):
        L = _nodal_sum9(nodal, 2, w, R_GX, k)
        for n in range(9):
            w[fb.ix(R_L + n, k)] = L[n]


@point
def _hourglass_mode(nodal, w, gamma, r, k):
    """q_mr = sum_a gamma_am (x_ar - X_ar) of lane ``k`` (``gamma``: the row of gamma_0m),
    a = 0..7 in order."""
    def term(a):
        return (w[gamma + np.uint64(4 * a * fb.S) + np.uint64(k)]
                * (nodal[fb.nx(1, a, r, k)] - nodal[fb.nx(0, a, r, k)]))
    return (0.0 + term(0) + term(1) + term(2) + term(3) + term(4) + term(5) + term(6)
            + term(7))


@point
def _square(w, n, k):
    """q_n^2 of lane ``k`` (n = 3 m + r)."""
    return w[fb.ix(R_QH + n, k)] * w[fb.ix(R_QH + n, k)]


@block
def hourglass(nodal, nb, w):
    """The hourglass displacements q_m = sum_a gamma_am (x_a - X_a) of every lane and their
    spring energy 0.5 k |q|^2 (total Lagrangian: exact for the linear spring)."""
    for m in range(4):
        gamma, q = fb.ix(R_GAMMA + m, 0), fb.ix(R_QH + 3 * m, 0)
        for k in range(nb):
            for r in range(3):
                mode = _hourglass_mode(nodal, w, gamma, r, k)
                w[q + np.uint64(r * fb.S) + np.uint64(k)] = mode
    for k in range(nb):
        energy = (0.0 + _square(w, 0, k) + _square(w, 1, k) + _square(w, 2, k) + _square(w, 3, k)
                  + _square(w, 4, k) + _square(w, 5, k) + _square(w, 6, k) + _square(w, 7, k)
                  + _square(w, 8, k) + _square(w, 9, k) + _square(w, 10, k)
                  + _square(w, 11, k))
        w[fb.ix(R_HG, k)] = 0.5 * w[fb.ix(R_KHG, k)] * energy


@block
def response(res, nodal, nb, density, q1, q2, w, Fs):
    """Per lane, from the law's results ``res`` (dispatch.update_block rows): sound speed, stored
    energy, bulk viscosity (LS-DYNA, in compression), the stress less its pressure, stable step,
    strain rate and max principal strain."""
    for k in range(nb):
        ms = w[fb.ix(fb.EL_MASS_SCALE, k)]
        c = res[OUT_C, k]
        V = w[fb.ix(R_J, k)] * w[fb.ix(R_V0, k)]
        L = (w[fb.ix(R_L, k)], w[fb.ix(R_L + 1, k)], w[fb.ix(R_L + 2, k)],
             w[fb.ix(R_L + 3, k)], w[fb.ix(R_L + 4, k)], w[fb.ix(R_L + 5, k)],
             w[fb.ix(R_L + 6, k)], w[fb.ix(R_L + 7, k)], w[fb.ix(R_L + 8, k)])
        length = fb.length_scale(nodal, k, V)
        cs = c / math.sqrt(ms)
        qv, Qdt = fb.bulk_viscosity(density * ms, length, cs, L[0] + L[4] + L[8], q1, q2)
        for n in range(6):
            w[fb.ix(R_SIG + n, k)] = res[n, k] - qv if n < 3 else res[n, k]
        Fk = (Fs[0, 0, k], Fs[0, 1, k], Fs[0, 2, k], Fs[1, 0, k], Fs[1, 1, k], Fs[1, 2, k],
              Fs[2, 0, k], Fs[2, 1, k], Fs[2, 2, k])
        w[fb.ix(R_V, k)] = V
        w[fb.ix(R_C, k)] = c
        w[fb.ix(R_STORED, k)] = res[OUT_W, k] * w[fb.ix(R_V0, k)]
        w[fb.ix(R_RATE, k)] = fb.effective_rate(L)
        w[fb.ix(R_STRAIN, k)] = fb.principal_strain(Fk)
        w[fb.ix(R_DT, k)] = length / (Qdt + math.sqrt(Qdt * Qdt + cs * cs))


@point
def _node_force(w, a, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn):
    """f_a = V (sigma - q I) gx_a + k sum_m gamma_am q_m of lane ``k`` into the rows 3 a + d of
    ``fn``."""
    g0, g1 = w[fb.ix(R_GX + 3 * a, k)], w[fb.ix(R_GX + 3 * a + 1, k)]
    g2 = w[fb.ix(R_GX + 3 * a + 2, k)]
    f0 = (s0 * g0 + s3 * g1 + s5 * g2) * V
    f1 = (s3 * g0 + s1 * g1 + s4 * g2) * V
    f2 = (s5 * g0 + s4 * g1 + s2 * g2) * V
    for m in range(4):
        gk = k_hg * w[fb.ix(R_GAMMA + 4 * a + m, k)]
        f0 += gk * w[fb.ix(R_QH + 3 * m, k)]
        f1 += gk * w[fb.ix(R_QH + 3 * m + 1, k)]
        f2 += gk * w[fb.ix(R_QH + 3 * m + 2, k)]
    fn[fb.ix(3 * a + 0, k)], fn[fb.ix(3 * a + 1, k)], fn[fb.ix(3 * a + 2, k)] = f0, f1, f2


@block
def nodal_forces(nb, w, fn):
    """The nodal forces of every lane into ``fn`` (:func:`_node_force`, the 8 nodes written out
    so that the lane loop is innermost and loads the stress once)."""
    for k in range(nb):
        s0, s1, s2 = w[fb.ix(R_SIG, k)], w[fb.ix(R_SIG + 1, k)], w[fb.ix(R_SIG + 2, k)]
        s3, s4, s5 = w[fb.ix(R_SIG + 3, k)], w[fb.ix(R_SIG + 4, k)], w[fb.ix(R_SIG + 5, k)]
        V, k_hg = w[fb.ix(R_V, k)], w[fb.ix(R_KHG, k)]
        _node_force(w, 0, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
        _node_force(w, 1, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
        _node_force(w, 2, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
        _node_force(w, 3, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
        _node_force(w, 4, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
        _node_force(w, 5, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
        _node_force(w, 6, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
        _node_force(w, 7, k, s0, s1, s2, s3, s4, s5, V, k_hg, fn)
