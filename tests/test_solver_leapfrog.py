"""The fused nodal passes against the NumPy expressions they replace (cordsim.solver.leapfrog):
velocities, positions and applied forces bitwise, energies to round-off, and the same bits on
1 and 2 threads."""

import numba
import numpy as np
import pytest

from cordsim.solver.leapfrog import CHUNK, finish_nodes, kick_velocities, n_chunks

N_NODES = 3 * CHUNK + 17  # several chunks and a ragged last one


def _nodes(per_node: bool):
    rng = np.random.default_rng(7)
    n = N_NODES
    arrays = {k: rng.standard_normal((n, 3)) for k in ("v", "f_ext", "f_int", "f_applied", "x")}
    arrays["mass"] = 0.5 + rng.random(n)
    if per_node:  # subcycling: large nodes between macro times have kick = span = 0
        small = rng.random(n) < 0.3
        arrays["kick"] = np.where(small, 2e-7, 0.0)
        arrays["span"] = np.where(small, 1.9e-7, 0.0)
    else:
        arrays["kick"], arrays["span"] = np.array([2e-7]), np.array([1.9e-7])
    return arrays


def _numpy_reference(a: dict, dt: float, first: bool):
    """The engine's former NumPy code, term by term."""
    kick = a["kick"][:, None] if a["kick"].size > 1 else a["kick"][0]
    span = a["span"][:, None] if a["span"].size > 1 else a["span"][0]
    m = a["mass"][:, None]
    v_new = a["v"] + kick * (a["f_ext"] - a["f_int"]) / m
    kicked = np.asarray(kick) > 0.0
    f_applied = np.where(kicked, m * (v_new - a["v"]) / np.where(kicked, kick, 1.0) + a["f_int"],
                         a["f_applied"])
    work = 0.0 if first else 0.5 * float(np.sum(span * (a["f_applied"] + f_applied) * a["v"]))
    v_mid = a["v"] if first else 0.5 * (a["v"] + v_new)
    kinetic = 0.5 * float(np.sum(m * v_mid * v_mid))
    return v_new, f_applied, a["x"] + dt * v_new, work, kinetic


def _fused(a: dict, dt: float, first: bool):
    v_new = np.empty_like(a["v"])
    kick_velocities(a["v"], a["f_ext"], a["f_int"], a["mass"], a["kick"], v_new)
    f_applied, x = a["f_applied"].copy(), a["x"].copy()
    work, kinetic = finish_nodes(a["v"], v_new, a["mass"], a["kick"], a["span"], a["f_int"],
                                 f_applied, x, dt, first, np.zeros((2, n_chunks(N_NODES))))
    return v_new, f_applied, x, work, kinetic


@pytest.mark.parametrize("per_node", [False, True])
@pytest.mark.parametrize("first", [False, True])
def test_fused_passes_are_the_numpy_cycle(per_node, first):
    a = _nodes(per_node)
    ref = _numpy_reference(a, 1.7e-7, first)
    got = _fused(a, 1.7e-7, first)
    for r, g in zip(ref[:3], got[:3]):  # velocities, applied forces, positions: same bits
        assert np.array_equal(r, g)
    # the sums in another order: a sequential sum of CHUNK terms errs by at most ~CHUNK eps
    # (4.5e-13) of the sum of the terms' magnitudes, NumPy's pairwise sum by less
    bound = 2 * CHUNK * np.finfo(float).eps
    work_scale = 0.5 * float(np.sum(np.abs(a["span"].reshape(-1, 1)
                                           * (a["f_applied"] + got[1]) * a["v"])))
    assert got[3] == 0.0 if first else abs(got[3] - ref[3]) <= bound * work_scale
    assert abs(got[4] - ref[4]) <= bound * ref[4]  # kinetic: positive terms


def test_fused_passes_same_bits_on_1_and_2_threads():
    a = _nodes(per_node=True)
    results = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        results.append(_fused(a, 1.7e-7, first=False))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    for r1, r2 in zip(*results):
        assert np.array_equal(r1, r2)
