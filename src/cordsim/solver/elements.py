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
compiling: the element loop never knows which law it calls, and it is cached on disk per law.
A call processes the part's elements ``first:last``; the engine runs slices on several threads
(the kernels release the GIL). Each element writes only its own
rows, so results do not depend on the thread count. (Not ``prange``: Numba 0.68 parfors reject a
namedtuple holding arrays, such as the QLV parameters, and drop writes into arrays reached through
a tuple.) Per element e the kernels write into an :class:`ElementArrays` (global element id).

A kernel takes its inputs as a few named tuples: the part's slice (:class:`PartSlice`), the
model's reference geometry (:class:`Geometry`), the nodal state (:class:`NodalState`) and the
cycle's steps (:class:`StepControls`). The kernels and the gather stages take the arrays and
scalars out of them before their loops, and the vectorised stages take plain arrays and scalars:
their loops compile to the same code whichever tuple carried them.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from cordsim.materials.dispatch import N_OUT, update_block
from cordsim.solver import full_block as fb
from cordsim.solver import reduced_block as rb

#: status codes written per element
OK, INVERTED, NOT_FINITE = 0, 1, 2

#: the working precision of the block arrays and of the law's arguments (np.float32 in the
#: twin of :mod:`cordsim.precision`); the element arrays, the nodal state and the steps stay
#: float64, and the kernels convert at the block's edges
REAL = np.float64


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


class PartSlice(NamedTuple):
    """The elements one kernel call processes: ``elems[first:last]`` of a part, with its law."""

    params: NamedTuple       # the law's parameters (cordsim.materials.dispatch.register)
    state: tuple             # the part's material state, point index last (state_points)
    controls: ElementControls
    elems: np.ndarray        # (n,) int64 global ids of the part's elements, in state order
    first: int
    last: int


class Geometry(NamedTuple):
    """The model's reference geometry and per-element constants (global node and element id)."""

    hexes: np.ndarray        # (ne, 8) int64 node ids of each element
    X: np.ndarray            # (nn, 3) reference coordinates, m
    B: np.ndarray            # (ne, 8, 3) reference mean gradient (reduced element), 1/m
    V0: np.ndarray           # (ne,) reference volume, m^3
    gamma: np.ndarray        # (ne, 8, 4) hourglass vectors (reduced; may be empty without one)
    hg_stiffness: np.ndarray  # (ne,) hourglass spring constant (reduced element), N/m
    gauss_xi: np.ndarray     # (8, 3) natural coordinates of the Gauss points (hex8.GAUSS_XI)


class NodalState(NamedTuple):
    """The nodal state a cycle starts from (global node id)."""

    x: np.ndarray            # (nn, 3) coordinates at t_n, m
    v: np.ndarray            # (nn, 3) velocities at t_{n-1/2}, m/s


class StepControls(NamedTuple):
    """The cycle's steps and the mass scaling (global element id)."""

    dt_mat: float            # time since the last material update, s (np.inf: fully relaxed)
    dt_prev: float           # the step that moved x from t_{n-1}, s (work increment)
    mass_scale: np.ndarray   # (ne,) density factor of mass scaling


class ElementResult(NamedTuple):
    """One element's scalars of a cycle, from its lane of the block arrays (:func:`_store`)."""

    old_dot: float           # f^n . v dt, the old force's share of the work increment, J
    sound_speed: float       # the law's sound speed (the largest of the points), m/s
    stored: float            # elastic stored energy, J
    hourglass: float         # hourglass spring energy, J
    rate: float              # effective strain rate, 1/s
    strain: float            # max principal engineering strain, -
    dt: float                # stable step without the safety factor, s


def new_element_arrays(ne: int) -> ElementArrays:
    """Zeroed per-element arrays for ``ne`` elements."""
    return ElementArrays(np.zeros((ne, 8, 3)), np.full(ne, np.inf), np.zeros(ne), np.zeros(ne),
                         np.zeros(ne), np.zeros(ne), np.zeros(ne), np.zeros(ne, np.int8))


def state_points(formulation: str, n_elements: int) -> int:
    """Material-state points a part of ``n_elements`` needs (``full``: whole blocks of 8-point
    elements, :func:`cordsim.solver.full_block.state_points`; ``reduced``: one per element)."""
    return fb.state_points(n_elements) if formulation == "full" else n_elements


def point_rows(formulation: str, slots: np.ndarray) -> np.ndarray:
    """Material-state points (n, points per element) of the elements at positions ``slots`` of
    a part's element list: the order the kernels keep the state in."""
    slots = np.asarray(slots, dtype=np.int64)
    return fb.point_index(slots) if formulation == "full" else slots[:, None]


@njit(inline="always", cache=True)
def _store(out, ge, fn, nodal, k, dt_prev, result):
    """Common tail of both kernels for element ``ge`` (lane ``k`` of the block arrays ``fn`` and
    ``nodal``, :mod:`cordsim.solver.full_block`; its scalars ``result``, an
    :class:`ElementResult`): status NOT_FINITE if the sound speed or a force is not finite, else
    the force row, the trapezoidal work increment (f^n . v dt plus f^{n+1} . v dt), energies,
    maxima and the element step."""
    finite = math.isfinite(result.sound_speed)
    dot = result.old_dot
    for a in range(8):
        for d in range(3):
            f = fn[fb.ix(3 * a + d, k)]
            finite = finite and math.isfinite(f)
            dot += f * nodal[fb.nx(2, a, d, k)] * dt_prev
    if not finite:
        out.status[ge] = NOT_FINITE
        return
    for a in range(8):
        for d in range(3):
            out.force[ge, a, d] = fn[fb.ix(3 * a + d, k)]
    out.work[ge] += 0.5 * dot
    out.stored[ge] = result.stored
    out.hourglass[ge] = result.hourglass
    out.rate_max[ge] = max(out.rate_max[ge], result.rate)
    out.strain_max[ge] = max(out.strain_max[ge], result.strain)
    out.dt[ge] = result.dt


@njit(nogil=True, cache=True)
def full_cycle(part, geometry, nodes, step, out):
    """One cycle of the ``full`` (2x2x2 + mean dilatation) element over the slice ``part``
    (:class:`PartSlice`; state point of the element at position i, Gauss point g:
    :func:`full_block.point_index`), into ``out`` (:class:`ElementArrays`).

    Blocks of :data:`cordsim.solver.full_block.S` elements, each stage vectorised across the
    block (:mod:`cordsim.solver.full_block`): gather and modal transform, kinematics at the 8
    Gauss points and their sums over the element, F-bar, the law at all of the block's points
    in one call (:func:`cordsim.materials.dispatch.update_block`), element response (sound
    speed, bulk viscosity, step, rate, strain), nodal forces; then per element the status and
    the writes.
    An inverted element gets status INVERTED and no forces (its points see F = I, so the law
    stays finite; the engine stops the run).
    """
    params, state, ctl, elems, first, last = part
    gauss_xi = geometry.gauss_xi
    dt_mat, dt_prev = REAL(step.dt_mat), step.dt_prev
    density, q1, q2 = REAL(ctl.density), REAL(ctl.q1), REAL(ctl.q2)
    nb_max = fb.S
    nodal = np.empty(fb.NODAL_ROWS * nb_max, REAL)
    modal = np.empty(fb.NODAL_ROWS * nb_max, REAL)
    w = np.empty(fb.N_ROWS * nb_max, REAL)
    fn = np.empty(24 * nb_max, REAL)
    # f_bar writes it flat, the law reads it as (3, 3, points)
    F_flat = np.empty(9 * 8 * nb_max, REAL)
    Fs = F_flat.reshape((3, 3, 8 * nb_max))
    res = np.empty((N_OUT, 8 * nb_max), REAL)
    i0 = first
    while i0 < last:  # blocks of the part's aligned runs of S slots (fb.point_index)
        lane0 = i0 % nb_max
        nb = min(nb_max - lane0, last - i0)
        fb.gather(geometry, nodes, step, elems, i0, nb, out.force, nodal, w)
        fb.to_modes(nodal, nb, modal)
        for g in range(8):
            fb.gauss_point(modal, g, REAL(gauss_xi[g, 0]), REAL(gauss_xi[g, 1]),
                           REAL(gauss_xi[g, 2]), nb, w)
        fb.element_sums(nb, w)
        fb.f_bar(w, nb, F_flat)
        point0 = 8 * (i0 - lane0)
        if nb == nb_max:  # a whole block: its 8 S points are one run of the state
            update_block(params, state, point0, 8 * nb_max, Fs, 0, dt_mat, res)
        else:
            for g in range(8):
                update_block(params, state, point0 + g * nb_max + lane0, nb, Fs, g * nb_max,
                             dt_mat, res)
        fb.element_response(res, nodal, nb, density, q1, q2, w)
        fb.nodal_forces(res, nb, w, fn)
        for k in range(nb):
            ge = elems[i0 + k]
            if w[fb.ix(fb.EL_BAD, k)] != 0.0:
                out.status[ge] = INVERTED
                continue
            _store(out, ge, fn, nodal, k, dt_prev, ElementResult(
                w[fb.ix(fb.EL_OLD_DOT, k)], w[fb.ix(fb.EL_C, k)], w[fb.ix(fb.EL_STORED, k)], 0.0,
                w[fb.ix(fb.EL_RATE, k)], w[fb.ix(fb.EL_STRAIN, k)], w[fb.ix(fb.EL_DT, k)]))
        i0 += nb


@njit(nogil=True, cache=True)
def reduced_cycle(part, geometry, nodes, step, out):
    """One cycle of the ``reduced`` element (1 point + FB stiffness hourglass) over the slice
    ``part`` (state point of element i: i), in blocks of
    :data:`cordsim.solver.full_block.S` elements, each stage vectorised across the block
    (:mod:`cordsim.solver.reduced_block`): gather, kinematics, the law at the block's points in
    one call, hourglass displacements, element response and forces; then per element the status
    and the tail shared with :func:`full_cycle`. Arguments as :func:`full_cycle`.
    """
    params, state, ctl, elems, first, last = part
    dt_mat, dt_prev = REAL(step.dt_mat), step.dt_prev
    density, q1, q2 = REAL(ctl.density), REAL(ctl.q1), REAL(ctl.q2)
    nb_max = fb.S
    nodal = np.empty(fb.NODAL_ROWS * nb_max, REAL)
    w = np.empty(rb.N_ROWS * nb_max, REAL)
    fn = np.empty(24 * nb_max, REAL)
    Fs = np.empty((3, 3, nb_max), REAL)
    res = np.empty((N_OUT, nb_max), REAL)
    for i0 in range(first, last, nb_max):
        nb = min(nb_max, last - i0)
        fb.gather(geometry, nodes, step, elems, i0, nb, out.force, nodal, w)
        rb.gather_reference(geometry, elems, i0, nb, w)
        rb.kinematics(nodal, nb, w, Fs)
        update_block(params, state, i0, nb, Fs, 0, dt_mat, res)
        rb.hourglass(nodal, nb, w)
        rb.response(res, nodal, nb, density, q1, q2, w, Fs)
        rb.nodal_forces(nb, w, fn)
        for k in range(nb):
            ge = elems[i0 + k]
            if not w[fb.ix(rb.R_J, k)] > 0.0:
                out.status[ge] = INVERTED
                continue
            _store(out, ge, fn, nodal, k, dt_prev, ElementResult(
                w[fb.ix(fb.EL_OLD_DOT, k)], w[fb.ix(rb.R_C, k)], w[fb.ix(rb.R_STORED, k)],
                w[fb.ix(rb.R_HG, k)], w[fb.ix(rb.R_RATE, k)], w[fb.ix(rb.R_STRAIN, k)],
                w[fb.ix(rb.R_DT, k)]))


#: the same kernels without the disk cache, for laws whose parameter type is not the package's
#: (cordsim.materials.dispatch.cacheable: such a type would make the cache index unreadable)
full_cycle_uncached = njit(nogil=True)(full_cycle.py_func)
reduced_cycle_uncached = njit(nogil=True)(reduced_cycle.py_func)
