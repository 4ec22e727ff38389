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
from cordsim.solver import full_block as fb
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


#: elements per block of the ``full`` kernel (8 points each) and of the ``reduced`` kernel: the
#: law runs over a block at once (SIMD across points); large enough to amortise the vector loop's
#: run-time overlap checks, small enough that the block's scratch stays in L1/L2
FULL_BLOCK, REDUCED_BLOCK = 64, 64


@njit(nogil=True, cache=True)
def full_cycle(params, state, ctl, elems, first, last, mass_scale, hexes, X, x, v,
               dt_mat, dt_prev, gauss_xi, out):
    """One cycle of the ``full`` (2x2x2 + mean dilatation) element over ``elems[first:last]``
    (state point of element i, Gauss point g: i * 8 + g).

    Blocks of :data:`FULL_BLOCK` elements, each stage vectorised across the block
    (:mod:`cordsim.solver.full_block`): gather and modal transform, kinematics at the 8 Gauss
    points, F-bar, the law at all of the block's points in one call
    (:func:`cordsim.materials.dispatch.update_block`), element response (sound speed, bulk
    viscosity, step, rate, strain), nodal forces; then per element the status and the writes.
    An inverted element gets status INVERTED and no forces (its points see F = I, so the law
    stays finite; the engine stops the run).

    x: coordinates at t_n; v: velocities at t_{n-1/2}; dt_mat: time since the last material
    update (np.inf: fully relaxed); dt_prev: the step that moved x from t_{n-1} (work increment).
    """
    force, dtv, work, stored_a, hourglass = out.force, out.dt, out.work, out.stored, out.hourglass
    rate_max, strain_max, status = out.rate_max, out.strain_max, out.status
    nb_max = FULL_BLOCK
    nodal = np.empty((3, 8, 3, nb_max))
    modal = np.empty((3, 8, 3, nb_max))
    w = np.empty((fb.N_ROWS, nb_max))
    fn = np.empty((8, 3, nb_max))
    Fs = np.empty((3, 3, 8 * nb_max))
    res = np.empty((N_OUT, 8 * nb_max))
    for i0 in range(first, last, nb_max):
        nb = min(nb_max, last - i0)
        fb.gather(hexes, elems, i0, nb, X, x, v, force, mass_scale, dt_prev, nodal, w)
        fb.to_modes(nodal, nb, modal)
        for g in range(8):
            fb.gauss_point(modal, g, gauss_xi[g, 0], gauss_xi[g, 1], gauss_xi[g, 2], nb, w)
        fb.f_bar(w, nb, Fs)
        update_block(params, state, 8 * i0, 8 * nb, Fs, dt_mat, res)
        fb.element_response(res, nodal, nb, ctl.density, ctl.q1, ctl.q2, w)
        fb.nodal_forces(res, nb, w, fn)
        for k in range(nb):
            ge = elems[i0 + k]
            if w[fb.EL_BAD, k] != 0.0:
                status[ge] = INVERTED
                continue
            finite = math.isfinite(w[fb.EL_C, k])
            dot = w[fb.EL_OLD_DOT, k]
            for a in range(8):
                for d in range(3):
                    f = fn[a, d, k]
                    finite = finite and math.isfinite(f)
                    dot += f * nodal[2, a, d, k] * dt_prev
            if not finite:
                status[ge] = NOT_FINITE
                continue
            for a in range(8):
                for d in range(3):
                    force[ge, a, d] = fn[a, d, k]
            work[ge] += 0.5 * dot
            stored_a[ge] = w[fb.EL_STORED, k]
            hourglass[ge] = 0.0
            rate_max[ge] = max(rate_max[ge], w[fb.EL_RATE, k])
            strain_max[ge] = max(strain_max[ge], w[fb.EL_STRAIN, k])
            dtv[ge] = w[fb.EL_DT, k]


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
            qv, Qdt = fb.bulk_viscosity(ctl.density * mass_scale[ge], length, cs, div_v,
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
