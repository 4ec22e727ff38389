"""The nodal half of the central-difference cycle (steps 3-5 of :mod:`cordsim.solver.engine`) in
two fused, threaded passes over the nodes: as NumPy whole-array expressions the same update
takes ~15 passes with temporaries, serial on the main thread (28% of a 0.2 mm impact run's wall
time on two threads, py-spy, docs/performance.md).

Each node's arithmetic is the update's formula term by term in a fixed order, so velocities
and positions do not depend on the thread count. The two energy sums are summed
per fixed chunk of :data:`CHUNK` nodes and the chunks' sums then in order, so they do not depend
on the thread count (they differ from NumPy's pairwise sums at round-off)."""

from __future__ import annotations

from numba import njit, prange

#: nodes per partial energy sum (fixed, so the sums are the same for any thread count)
CHUNK = 4096


@njit(cache=True)
def n_chunks(n_nodes: int) -> int:
    """Partial sums :func:`finish_nodes` needs for ``n_nodes`` nodes."""
    return -(-n_nodes // CHUNK)


@njit(parallel=True, cache=True)
def kick_velocities(v, f_ext, f_int, mass, kick, v_new):
    """v_new = v + kick (f_ext - f_int) / m: v_{n+1/2} before the boundary conditions. ``kick``
    holds one length for every node or one per node (subcycling)."""
    per_node = kick.shape[0] > 1
    for nd in prange(v.shape[0]):
        k = kick[nd] if per_node else kick[0]
        m = mass[nd]
        for i in range(3):
            v_new[nd, i] = v[nd, i] + k * (f_ext[nd, i] - f_int[nd, i]) / m


@njit(parallel=True, cache=True)
def finish_nodes(v, v_new, mass, kick, span, f_int, f_applied, x, dt, first, partial):
    """After the boundary conditions: the applied force m (v_new - v) / kick + f_int into
    ``f_applied`` where the kick is positive (a node between its macro times keeps its force),
    x += dt v_new; returns (external work of the step, kinetic energy at v_mid). The work is
    the trapezoid 0.5 sum span (f_applied_old + f_applied_new) . v (0 on the ``first`` cycle);
    v_mid = (v + v_new) / 2, or v on the first cycle. ``kick`` and ``span`` as in
    :func:`kick_velocities`; ``partial`` (2, :func:`n_chunks`) is scratch."""
    n = v.shape[0]
    per_node = kick.shape[0] > 1
    for c in prange(n_chunks(n)):
        work = 0.0
        kinetic = 0.0
        for nd in range(c * CHUNK, min(n, (c + 1) * CHUNK)):
            k = kick[nd] if per_node else kick[0]
            s = span[nd] if per_node else span[0]
            m = mass[nd]
            for i in range(3):
                f_new = m * (v_new[nd, i] - v[nd, i]) / k + f_int[nd, i] if k > 0.0 \
                    else f_applied[nd, i]
                work += s * (f_applied[nd, i] + f_new) * v[nd, i]
                f_applied[nd, i] = f_new
                v_mid = v[nd, i] if first else 0.5 * (v[nd, i] + v_new[nd, i])
                kinetic += m * v_mid * v_mid
                x[nd, i] += dt * v_new[nd, i]
        partial[0, c] = work
        partial[1, c] = kinetic
    work = 0.0
    kinetic = 0.0
    for c in range(n_chunks(n)):
        work += partial[0, c]
        kinetic += partial[1, c]
    return (0.0 if first else 0.5 * work), 0.5 * kinetic
