"""Element-mean Cauchy stress at the engine's current positions, for output frames.

Why outside the cycle: the element kernels use the stress at each integration point and keep
none of it, and storing it every cycle would cost the cycle memory traffic for a quantity read
a few dozen times per run. Here the law is evaluated once per output frame, on a copy of the
material state, through the kernels' own stages (:mod:`cordsim.solver.full_block`,
:mod:`cordsim.solver.reduced_block`) and :func:`cordsim.materials.dispatch.update_block`: at
t_{n+1}, with the state the last cycle left (t_n) and the step since, it is the stress the next
cycle computes there. ``full``: the current-volume mean of the 8 Gauss points' stress
(F-bar); ``reduced``: the one point's. Bulk viscosity is a numerical pressure, not part of the
material stress, and is left out (as LS-DYNA's stress output does). Voigt order xx, yy, zz,
xy, yz, zx.
"""

from __future__ import annotations

import copy
import sys

import numpy as np
from numba import njit

from cordsim.materials.dispatch import N_OUT, cacheable, update_block
from cordsim.precision import in_precision
from cordsim.solver import full_block as fb
from cordsim.solver import reduced_block as rb
from cordsim.solver.elements import Geometry, NodalState, PartSlice, StepControls
from cordsim.solver.hex8 import GAUSS_XI

#: the working precision of the block arrays (as :data:`cordsim.solver.elements.REAL`)
REAL = np.float64


@njit(nogil=True, cache=True)
def full_stress(part, geometry, nodes, step, force, sigma):
    """Mean Cauchy stress of the ``full`` elements of the slice ``part`` into ``sigma`` (rows
    by global element id); the slice's ``state`` is consumed (pass a copy); ``force``: the
    last cycle's (it enters only the work term, which is discarded). Arguments and blocks as
    :func:`cordsim.solver.elements.full_cycle`."""
    params, state, _, elems, first, last = part
    gauss_xi, dt_mat = geometry.gauss_xi, REAL(step.dt_mat)
    nb_max = fb.S
    nodal = np.empty(fb.NODAL_ROWS * nb_max, REAL)
    modal = np.empty(fb.NODAL_ROWS * nb_max, REAL)
    w = np.empty(fb.N_ROWS * nb_max, REAL)
    F_flat = np.empty(9 * 8 * nb_max, REAL)
    Fs = F_flat.reshape((3, 3, 8 * nb_max))
    res = np.empty((N_OUT, 8 * nb_max), REAL)
    i0 = first
    while i0 < last:
        lane0 = i0 % nb_max
        nb = min(nb_max - lane0, last - i0)
        fb.gather(geometry, nodes, step, elems, i0, nb, force, nodal, w)
        fb.to_modes(nodal, nb, modal)
        for g in range(8):
            fb.gauss_point(modal, g, REAL(gauss_xi[g, 0]), REAL(gauss_xi[g, 1]),
                           REAL(gauss_xi[g, 2]), nb, w)
        fb.element_sums(nb, w)
        fb.f_bar(w, nb, F_flat)
        point0 = 8 * (i0 - lane0)
        for g in range(8):
            update_block(params, state, point0 + g * nb_max + lane0, nb, Fs, g * nb_max,
                         dt_mat, res)
        for k in range(nb):
            ge = elems[i0 + k]
            volume = 0.0
            for g in range(8):
                volume += w[fb.ix(fb.N_PT * g + fb.PT_DV, k)]
            for c in range(6):
                s = 0.0
                for g in range(8):
                    s += res[c, g * nb_max + k] * w[fb.ix(fb.N_PT * g + fb.PT_DV, k)]
                sigma[ge, c] = s / volume
        i0 += nb


@njit(nogil=True, cache=True)
def reduced_stress(part, geometry, nodes, step, force, sigma):
    """Cauchy stress of the ``reduced`` elements of the slice ``part`` (their one point) into
    ``sigma``; arguments as :func:`full_stress`."""
    params, state, _, elems, first, last = part
    dt_mat = REAL(step.dt_mat)
    nb_max = fb.S
    nodal = np.empty(fb.NODAL_ROWS * nb_max, REAL)
    w = np.empty(rb.N_ROWS * nb_max, REAL)
    Fs = np.empty((3, 3, nb_max), REAL)
    res = np.empty((N_OUT, nb_max), REAL)
    for i0 in range(first, last, nb_max):
        nb = min(nb_max, last - i0)
        fb.gather(geometry, nodes, step, elems, i0, nb, force, nodal, w)
        rb.gather_reference(geometry, elems, i0, nb, w)
        rb.kinematics(nodal, nb, w, Fs)
        update_block(params, state, i0, nb, Fs, 0, dt_mat, res)
        for k in range(nb):
            for c in range(6):
                sigma[elems[i0 + k], c] = res[c, k]


#: uncached twins for laws whose parameter type is not the package's (as the element kernels)
full_stress_uncached = njit(nogil=True)(full_stress.py_func)
reduced_stress_uncached = njit(nogil=True)(reduced_stress.py_func)


def element_stress(eng) -> np.ndarray:
    """Mean Cauchy stress (Pa, Voigt) of every element of ``eng`` (a
    :class:`cordsim.solver.engine.Engine`) at its current positions and time, (n_elements, 6).
    Each element's law steps from its last update: the every-cycle elements' by the last step,
    the subcycled ones' by the time since their macro step opened. The engine is not changed."""
    sigma = np.zeros((eng.hexes.shape[0], 6))
    since_macro = eng.t - eng.subcycling.macro_time
    geometry = Geometry(eng.hexes, eng.X, eng.B, eng.V0, eng.gamma, eng.hg_stiffness, GAUSS_XI)
    nodes = NodalState(eng.x, eng.v)
    for p in eng.parts:
        m = p.material
        state = copy.deepcopy(p.state)
        suffix = "" if cacheable(m.params) else "_uncached"
        kernel = getattr(in_precision(sys.modules[__name__], p.spec.precision),
                         f"{p.spec.formulation}_stress{suffix}")
        for first, last, dt_mat in ((0, p.n_fast, eng.dt_half),
                                    (p.n_fast, p.elems.size, since_macro)):
            if last > first:
                kernel(PartSlice(m.params, state, p.controls, p.elems, first, last), geometry,
                       nodes, StepControls(dt_mat, 0.0, eng.mass_scale), eng.out.force, sigma)
    return sigma
