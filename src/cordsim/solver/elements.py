"""Per-cycle hex8 element kernels: kinematics, one material call per integration point, bulk
viscosity, internal nodal forces, stable step, energies and per-element response maxima.

``full``: 2x2x2 Gauss points with element-mean dilatation (F-bar): the law sees
F_bar = (J_mean / J)^(1/3) F, so nu = 0.499 does not lock. The nodal force is
f_a = sum_g sigma_g . grad_x N_a  J_g w_g det J0_g, which for the (element-constant) pressure of
an isochoric/volumetric split law is exactly the mean-dilatation B-bar force p dV/dx_a.
``reduced``: one point with the Flanagan-Belytschko mean gradient plus stiffness-form hourglass
control (total Lagrangian: a linear spring on the hourglass modes of the displacement, so its
energy 0.5 k |q|^2 is exact).

Both kernels call the material through :func:`cordsim.materials.dispatch.update_block`, a block
of points at a time, which Numba resolves from the parameter type to the law's kernel while
compiling: the element loop never knows which law it calls, and it is cached on disk per law. A call processes the part's elements ``first:last``; the engine
runs slices on several threads (the kernels release the GIL). Each element writes only its own
rows, so results do not depend on the thread count. (Not ``prange``: Numba 0.68 parfors reject a
namedtuple holding arrays, such as the QLV parameters, and drop writes into arrays reached through
a tuple.) Per element e the kernels write into an :class:`ElementArrays` (global element id).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from cordsim.materials.dispatch import N_OUT, OUT_C, OUT_W, update_block
from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.tensor import right_cauchy_green
from cordsim.solver.tensor3 import inv3

#: status codes written per element
OK, INVERTED, NOT_FINITE = 0, 1, 2


class ElementArrays(NamedTuple):
    """Per-element outputs of one cycle (and running accumulators), global element index."""

    force: np.ndarray        # (ne, 8, 3) internal nodal force, N
    dt: np.ndarray           # (ne,) element stable step without the safety factor, s
    work: np.ndarray         # (ne,) accumulated internal work (stress + hourglass), J
    stored: np.ndarray       # (ne,) elastic stored energy from the law's w, J
    hourglass: np.ndarray    # (ne,) hourglass spring energy, J
    rate_max: np.ndarray     # (ne,) time max of effective (von Mises) strain rate, 1/s
    strain_max: np.ndarray   # (ne,) time max of max principal engineering strain, -
    status: np.ndarray       # (ne,) int8: OK, INVERTED, NOT_FINITE


class ElementControls(NamedTuple):
    """Per-part numerical controls passed to the kernels (SI)."""

    density: float           # kg/m^3 (physical)
    q1: float                # quadratic bulk viscosity coefficient
    q2: float                # linear bulk viscosity coefficient


def new_element_arrays(ne: int) -> ElementArrays:
    """Zeroed per-element arrays for ``ne`` elements."""
    return ElementArrays(np.zeros((ne, 8, 3)), np.full(ne, np.inf), np.zeros(ne), np.zeros(ne),
                         np.zeros(ne), np.zeros(ne), np.zeros(ne), np.zeros(ne, np.int8))


@njit(inline="always", cache=True)
def _length_scale(xe, faces, volume):
    """L_e = V / A_max over the 6 current faces (quad area from the diagonals)."""
    amax = 0.0
    for f in range(6):
        p0, p1, p2, p3 = faces[f, 0], faces[f, 1], faces[f, 2], faces[f, 3]
        d1x, d1y, d1z = xe[p2, 0] - xe[p0, 0], xe[p2, 1] - xe[p0, 1], xe[p2, 2] - xe[p0, 2]
        d2x, d2y, d2z = xe[p3, 0] - xe[p1, 0], xe[p3, 1] - xe[p1, 1], xe[p3, 2] - xe[p1, 2]
        cx, cy, cz = d1y * d2z - d1z * d2y, d1z * d2x - d1x * d2z, d1x * d2y - d1y * d2x
        amax = max(amax, 0.5 * math.sqrt(cx * cx + cy * cy + cz * cz))
    return volume / amax


@njit(inline="always", cache=True)
def _bulk_viscosity(rho, length, c, div_v, q1, q2):
    """LS-DYNA bulk viscosity in compression: pressure q and the step-limiting speed term Q."""
    if div_v >= 0.0:
        return 0.0, 0.0
    q = rho * length * (q1 * length * div_v * div_v - q2 * c * div_v)
    return q, q1 * length * abs(div_v) + q2 * c


@njit(inline="always", cache=True)
def _effective_rate(L):
    """sqrt(2/3 D':D') of the velocity gradient L (equals the axial rate in isochoric uniaxial)."""
    tr = (L[0, 0] + L[1, 1] + L[2, 2]) / 3.0
    s = 0.0
    for i in range(3):
        for j in range(3):
            d = 0.5 * (L[i, j] + L[j, i]) - (tr if i == j else 0.0)
            s += d * d
    return math.sqrt(2.0 / 3.0 * s)


@njit(inline="always", cache=True)
def _principal_strain(Fm):
    """Max principal engineering strain lambda_max - 1 from C = F^T F."""
    return math.sqrt(eigvals_sym3(right_cauchy_green(Fm))[2]) - 1.0


@njit(inline="always", cache=True)
def _finish(force, dtv, work, stored_a, hourglass, rate_max, strain_max, ge, fnew, ve, dt_prev,
            old_dot, stored, hg, rate, strain, dt_e):
    """Common tail: trapezoidal work increment, store force, energies and maxima."""
    dot = old_dot
    for a in range(8):
        for i in range(3):
            dot += fnew[a, i] * ve[a, i] * dt_prev
            force[ge, a, i] = fnew[a, i]
    work[ge] += 0.5 * dot
    stored_a[ge] = stored
    hourglass[ge] = hg
    rate_max[ge] = max(rate_max[ge], rate)
    strain_max[ge] = max(strain_max[ge], strain)
    dtv[ge] = dt_e


@njit(inline="always", cache=True)
def _gather(hexes, ge, nodal, out):
    """Copy the 8 nodal rows of element ``ge`` from ``nodal`` (n_nodes, 3) into ``out`` (8, 3)."""
    for a in range(8):
        nd = hexes[ge, a]
        for k in range(3):
            out[a, k] = nodal[nd, k]


@njit(inline="always", cache=True)
def _old_work(force, ge, ve, dt_prev):
    """f^n . dx for the trapezoidal rule, read before the force row is overwritten."""
    s = 0.0
    for a in range(8):
        for i in range(3):
            s += force[ge, a, i] * ve[a, i] * dt_prev
    return s


@njit(inline="always", cache=True)
def _modal(modes, ue, c):
    """Modal coefficients c (8, 3) of the nodal field ``ue`` (8, 3): c_m = 1/8 sum_a phi_m(a) u_a
    (``modes`` = hex8.MODES)."""
    for m in range(8):
        for i in range(3):
            acc = 0.0
            for a in range(8):
                acc += modes[m, a] * ue[a, i]
            c[m, i] = 0.125 * acc


@njit(inline="always", cache=True)
def _natural_gradient(c, p, q, r, out):
    """out[i, k] = du_i / dxi_k at the natural point (p, q, r) from the modal coefficients c:
    d/dxi = c1 + c6 eta + c5 zeta + c7 eta zeta, and cyclically (hex8.MODES order)."""
    for i in range(3):
        out[i, 0] = c[1, i] + c[6, i] * q + c[5, i] * r + c[7, i] * q * r
        out[i, 1] = c[2, i] + c[6, i] * p + c[4, i] * r + c[7, i] * p * r
        out[i, 2] = c[3, i] + c[5, i] * p + c[4, i] * q + c[7, i] * p * q


#: elements per block of the ``full`` kernel (8 points each) and of the ``reduced`` kernel: the
#: law runs over a block at once (SIMD across points); large enough to amortise the vector loop's
#: run-time overlap checks, small enough that the block's scratch stays in L1/L2
FULL_BLOCK, REDUCED_BLOCK = 16, 64


@njit(nogil=True, cache=True)
def full_cycle(params, state, ctl, elems, first, last, mass_scale, hexes, X, x, v,
               dt_mat, dt_prev, gauss_xi, modes, faces, out):
    """One cycle of the ``full`` (2x2x2 + mean dilatation) element over ``elems[first:last]``
    (state point of element i, Gauss point g: i * 8 + g).

    Blocks of :data:`FULL_BLOCK` elements: the kinematics of every element of the block, then
    the law at all of its points in one call (:func:`cordsim.materials.dispatch.update_block`,
    vectorised across points), then the forces. The kinematics run in the trilinear modal basis
    (:data:`cordsim.solver.hex8.MODES`): the coordinates and velocities are transformed once per
    element, after which each Gauss point's dX/dxi, dx/dxi and dv/dxi cost 27 multiply-adds each,
    and the nodal forces are gathered back from 7 modal sums (f_a = sum_g sum_k dN_a/dxi_k P_gk,
    P_g = dv_g (dx/dxi)^-1 sigma_g), instead of forming the 8 x 3 shape-function gradients at
    every point. An inverted element gets status INVERTED and no forces (its points see F = I,
    so the law stays finite; the engine stops the run).

    x: coordinates at t_n; v: velocities at t_{n-1/2}; dt_mat: time since the last material
    update (np.inf: fully relaxed); dt_prev: the step that moved x from t_{n-1} (work increment).
    """
    force, dtv, work, stored_a, hourglass = out.force, out.dt, out.work, out.stored, out.hourglass
    rate_max, strain_max, status = out.rate_max, out.strain_max, out.status
    nb_max = FULL_BLOCK
    xe0 = np.empty((8, 3))
    cX = np.empty((8, 3))
    cx = np.empty((8, 3))
    cv = np.empty((8, 3))
    J0 = np.empty((3, 3))
    J0inv = np.empty((3, 3))
    jx = np.empty((3, 3))
    vxi = np.empty((3, 3))
    F = np.empty((8, 3, 3))
    P = np.empty((3, 3))
    Q = np.empty((8, 3))
    fnew = np.empty((8, 3))
    # per element of the block
    xe = np.empty((nb_max, 8, 3))
    ve = np.empty((nb_max, 8, 3))
    jxinv = np.empty((nb_max, 8, 3, 3))
    Jg = np.empty((nb_max, 8))
    wg = np.empty((nb_max, 8))
    Lm = np.empty((nb_max, 3, 3))
    Fm = np.empty((nb_max, 3, 3))
    vol = np.empty(nb_max)
    vol0 = np.empty(nb_max)
    old_dot = np.empty(nb_max)
    bad = np.empty(nb_max, np.bool_)
    # per point of the block: F-bar in, law results out
    Fs = np.empty((3, 3, 8 * nb_max))
    res = np.empty((N_OUT, 8 * nb_max))
    for i0 in range(first, last, nb_max):
        nb = min(nb_max, last - i0)
        for k in range(nb):
            ge = elems[i0 + k]
            _gather(hexes, ge, X, xe0)
            _gather(hexes, ge, x, xe[k])
            _gather(hexes, ge, v, ve[k])
            old_dot[k] = _old_work(force, ge, ve[k], dt_prev)
            _modal(modes, xe0, cX)
            _modal(modes, xe[k], cx)
            _modal(modes, ve[k], cv)
            Lm[k] = 0.0
            Fm[k] = 0.0
            V0 = 0.0
            V = 0.0
            bad[k] = False
            for g in range(8):
                p, q, r = gauss_xi[g, 0], gauss_xi[g, 1], gauss_xi[g, 2]
                _natural_gradient(cX, p, q, r, J0)
                wg[k, g] = inv3(J0, J0inv)
                _natural_gradient(cx, p, q, r, jx)
                dv = inv3(jx, jxinv[k, g])  # det(dx/dxi): the current volume weight of the point
                Jg[k, g] = dv / wg[k, g]
                if not Jg[k, g] > 0.0:
                    bad[k] = True
                    break
                for a in range(3):
                    for b in range(3):
                        F[g, a, b] = jx[a, 0] * J0inv[0, b] + jx[a, 1] * J0inv[1, b] + \
                            jx[a, 2] * J0inv[2, b]
                _natural_gradient(cv, p, q, r, vxi)
                for a in range(3):
                    for b in range(3):
                        Lm[k, a, b] += (vxi[a, 0] * jxinv[k, g, 0, b] + vxi[a, 1] * jxinv[k, g, 1, b]
                                        + vxi[a, 2] * jxinv[k, g, 2, b]) * dv
                        Fm[k, a, b] += F[g, a, b] * wg[k, g]
                V0 += wg[k, g]
                V += dv
            vol[k], vol0[k] = V, V0
            for g in range(8):
                scale = 1.0 if bad[k] else (V / V0 / Jg[k, g]) ** (1.0 / 3.0)
                for a in range(3):
                    for b in range(3):
                        if bad[k]:
                            Fs[a, b, 8 * k + g] = 1.0 if a == b else 0.0
                        else:
                            Fs[a, b, 8 * k + g] = scale * F[g, a, b]
        update_block(params, state, 8 * i0, 8 * nb, Fs, dt_mat, res)
        for k in range(nb):
            ge = elems[i0 + k]
            if bad[k]:
                status[ge] = INVERTED
                continue
            V = vol[k]
            cmax = 0.0
            stored = 0.0
            for g in range(8):
                cmax = max(cmax, res[OUT_C, 8 * k + g])
                stored += res[OUT_W, 8 * k + g] * wg[k, g]
            Lk, Fmk = Lm[k], Fm[k]
            for a in range(3):
                for b in range(3):
                    Lk[a, b] /= V
                    Fmk[a, b] /= vol0[k]
            div_v = Lk[0, 0] + Lk[1, 1] + Lk[2, 2]
            length = _length_scale(xe[k], faces, V)
            cs = cmax / math.sqrt(mass_scale[ge])
            qv, Qdt = _bulk_viscosity(ctl.density * mass_scale[ge], length, cs, div_v,
                                      ctl.q1, ctl.q2)
            Q[:] = 0.0
            for g in range(8):
                p, q, r = gauss_xi[g, 0], gauss_xi[g, 1], gauss_xi[g, 2]
                dv = Jg[k, g] * wg[k, g]
                j = 8 * k + g
                s0, s1, s2 = res[0, j] - qv, res[1, j] - qv, res[2, j] - qv
                s3, s4, s5 = res[3, j], res[4, j], res[5, j]
                for d in range(3):
                    j0, j1, j2 = (jxinv[k, g, d, 0] * dv, jxinv[k, g, d, 1] * dv,
                                  jxinv[k, g, d, 2] * dv)
                    P[d, 0] = j0 * s0 + j1 * s3 + j2 * s5
                    P[d, 1] = j0 * s3 + j1 * s1 + j2 * s4
                    P[d, 2] = j0 * s5 + j1 * s4 + j2 * s2
                for d in range(3):
                    P0, P1, P2 = P[0, d], P[1, d], P[2, d]
                    Q[1, d] += P0
                    Q[2, d] += P1
                    Q[3, d] += P2
                    Q[4, d] += r * P1 + q * P2
                    Q[5, d] += r * P0 + p * P2
                    Q[6, d] += q * P0 + p * P1
                    Q[7, d] += q * r * P0 + p * r * P1 + p * q * P2
            for a in range(8):
                for d in range(3):
                    acc = 0.0
                    for m in range(1, 8):
                        acc += modes[m, a] * Q[m, d]
                    fnew[a, d] = 0.125 * acc
            if not (math.isfinite(cmax) and math.isfinite(fnew.sum())):
                status[ge] = NOT_FINITE
                continue
            dt_e = length / (Qdt + math.sqrt(Qdt * Qdt + cs * cs))
            _finish(force, dtv, work, stored_a, hourglass, rate_max, strain_max, ge, fnew, ve[k],
                    dt_prev, old_dot[k], stored, 0.0, _effective_rate(Lk),
                    _principal_strain(Fmk), dt_e)


@njit(nogil=True, cache=True)
def reduced_cycle(params, state, ctl, elems, first, last, mass_scale, hexes, X, x, v,
                  dt_mat,
                  dt_prev, B, V0, gamma, hg_stiffness, faces, out):
    """One cycle of the ``reduced`` element (1 point + FB stiffness hourglass) over
    ``elems[first:last]`` (state point of element i: i), in blocks of :data:`REDUCED_BLOCK`
    elements: kinematics, the law at the block's points in one call, forces (as
    :func:`full_cycle`).

    B, V0, gamma: reference mean gradient, volume and hourglass vectors (global element index);
    hg_stiffness: per-element hourglass spring constant, N/m. Other arguments as
    :func:`full_cycle`.
    """
    force, dtv, work, stored_a, hourglass = out.force, out.dt, out.work, out.stored, out.hourglass
    rate_max, strain_max, status = out.rate_max, out.strain_max, out.status
    nb_max = REDUCED_BLOCK
    F = np.empty((3, 3))
    Finv = np.empty((3, 3))
    qh = np.empty((4, 3))
    fnew = np.empty((8, 3))
    xe = np.empty((nb_max, 8, 3))
    ve = np.empty((nb_max, 8, 3))
    gx = np.empty((nb_max, 8, 3))
    L = np.empty((nb_max, 3, 3))
    Jb = np.empty(nb_max)
    old_dot = np.empty(nb_max)
    Fs = np.empty((3, 3, nb_max))
    res = np.empty((N_OUT, nb_max))
    for i0 in range(first, last, nb_max):
        nb = min(nb_max, last - i0)
        for k in range(nb):
            ge = elems[i0 + k]
            _gather(hexes, ge, x, xe[k])
            _gather(hexes, ge, v, ve[k])
            old_dot[k] = _old_work(force, ge, ve[k], dt_prev)
            for r in range(3):
                for s in range(3):
                    acc = 0.0
                    for a in range(8):
                        acc += xe[k, a, r] * B[ge, a, s]
                    F[r, s] = acc
            J = inv3(F, Finv)
            Jb[k] = J
            for a in range(3):
                for b in range(3):
                    Fs[a, b, k] = F[a, b] if J > 0.0 else (1.0 if a == b else 0.0)
            for a in range(8):
                for s in range(3):
                    gx[k, a, s] = B[ge, a, 0] * Finv[0, s] + B[ge, a, 1] * Finv[1, s] + \
                        B[ge, a, 2] * Finv[2, s]
            for r in range(3):
                for s in range(3):
                    acc = 0.0
                    for a in range(8):
                        acc += ve[k, a, r] * gx[k, a, s]
                    L[k, r, s] = acc
        update_block(params, state, i0, nb, Fs, dt_mat, res)
        for k in range(nb):
            ge = elems[i0 + k]
            J = Jb[k]
            if not J > 0.0:
                status[ge] = INVERTED
                continue
            c, w = res[OUT_C, k], res[OUT_W, k]
            V = J * V0[ge]
            div_v = L[k, 0, 0] + L[k, 1, 1] + L[k, 2, 2]
            length = _length_scale(xe[k], faces, V)
            cs = c / math.sqrt(mass_scale[ge])
            qv, Qdt = _bulk_viscosity(ctl.density * mass_scale[ge], length, cs, div_v,
                                      ctl.q1, ctl.q2)
            s0, s1, s2 = res[0, k] - qv, res[1, k] - qv, res[2, k] - qv
            s3, s4, s5 = res[3, k], res[4, k], res[5, k]
            # hourglass generalized displacements q_k = sum_a gamma_ak (x_a - X_a)
            qh[:] = 0.0
            for a in range(8):
                nd = hexes[ge, a]
                for m in range(4):
                    gk = gamma[ge, a, m]
                    for r in range(3):
                        qh[m, r] += gk * (xe[k, a, r] - X[nd, r])
            k_hg = hg_stiffness[ge]
            for a in range(8):
                g0, g1, g2 = gx[k, a, 0], gx[k, a, 1], gx[k, a, 2]
                fnew[a, 0] = (s0 * g0 + s3 * g1 + s5 * g2) * V
                fnew[a, 1] = (s3 * g0 + s1 * g1 + s4 * g2) * V
                fnew[a, 2] = (s5 * g0 + s4 * g1 + s2 * g2) * V
                for m in range(4):
                    gk = k_hg * gamma[ge, a, m]
                    for r in range(3):
                        fnew[a, r] += gk * qh[m, r]
            if not (math.isfinite(c) and math.isfinite(fnew.sum())):
                status[ge] = NOT_FINITE
                continue
            hg = 0.5 * k_hg * (qh * qh).sum()
            dt_e = length / (Qdt + math.sqrt(Qdt * Qdt + cs * cs))
            Fk = Fs[:, :, k]
            _finish(force, dtv, work, stored_a, hourglass, rate_max, strain_max, ge, fnew, ve[k],
                    dt_prev, old_dot[k], w * V0[ge], hg, _effective_rate(L[k]),
                    _principal_strain(Fk), dt_e)


#: the same kernels without the disk cache, for laws whose parameter type is not the package's
#: (cordsim.materials.dispatch.cacheable: such a type would make the cache index unreadable)
full_cycle_uncached = njit(nogil=True)(full_cycle.py_func)
reduced_cycle_uncached = njit(nogil=True)(reduced_cycle.py_func)
