"""Node-to-rigid-surface penalty contact with Coulomb friction (docs/design.md, "Contact").

A :class:`ContactPair` ties a set of mesh nodes (the outer surface) to one rigid body's analytic
surface. Each cycle, for every node that penetrates (signed distance d < 0, gap g = -d):

* normal force ``k g n`` with a per-node penalty stiffness ``k = penalty_scale * m_node /
  dt_ref^2``, dt_ref the largest step the pair has seen (LS-DYNA's SOFT=1 stiffness, taken at a
  reference step as its DTSTIF does). A stiffness that followed every cycle's step would not be
  conservative: the step shrinks and wobbles as the elements under the load compress, and each
  rise of k at a fixed gap adds 1/2 dk g^2 of energy, which the oscillating contact nodes pump up
  (measured: 20% of a pellet's kinetic energy created in 3 ms of a coarse pellet-III impact, 0.5%
  with k fixed). dt_ref only grows, so k only falls; the stored energy that a fall releases is
  booked in ``penalty_release``. At dt <= dt_ref a node of mass m on the spring alone has
  (omega dt)^2 <= penalty_scale; the element stiffness at
  the solver's 0.9 safety factor contributes at most (0.9 * 2)^2 = 3.24, and leapfrog is stable
  while the sum stays below 4, so contact never cuts dt for penalty_scale < 0.76. The default 0.1
  (LS-DYNA's SOFT=1 default, SOFSCL = 0.1) keeps the combined (omega dt) at 1.83 < 2 and leaves a
  static penetration g = f dt_ref^2 / (0.1 m) (the sliding tests hold nodes at this depth):
  about 2 um for a pellet-I node of the 0.8 mm impact mesh (f ~ 0.05 N, m ~ 3e-7 kg, dt ~ 1.1
  us), 14 um measured under the centre of pellet III on a 1.5 mm mesh (tests/test_impact.py),
  against millimetres of cord compression.
* Coulomb friction, static = dynamic = mu, by an elastic-slip predictor-corrector: the stored
  tangential force of the node is carried into the current tangent plane, the trial force adds
  ``-k v_t dt_{n-1/2}`` (the tangential slip of the node relative to the body over the last step,
  v_t from the half-step velocities), and the trial is returned to the cone
  ``|f_t| <= mu |f_n|``; the work of the return is the friction dissipation. The tangential
  stiffness equals the normal one, so a sticking node creeps by at most mu g.

The reaction of every node force is added to the body, in node order (deterministic). Nodes far
from the surface are skipped: every few cycles the signed distance of all the pair's nodes is
recomputed and only those within ``search_margin`` are kept; the list is refreshed before the body
has moved ``margin / 2`` or the fastest node (at twice its speed at the refresh) could have. A
refresh that finds a skipped node already penetrating raises, so a missed contact is never silent.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from cordsim.solver.errors import SimulationError
from cordsim.solver.rigid import signed_distance

#: most cycles between two refreshes of the candidate list
MAX_REFRESH_CYCLES = 50


@njit(cache=True)
def _distances(kind, g, body_pos, node_ids, x, out):
    for i in range(node_ids.shape[0]):
        n = node_ids[i]
        out[i] = signed_distance(
            kind, g, x[n, 0] - body_pos[0], x[n, 1] - body_pos[1], x[n, 2] - body_pos[2]
        )[0]


@njit(cache=True)
def _contact(kind, g, body_pos, body_vel, candidates, node_ids, x, v, mass, dt_ref, dt_slip, scale,
             mu, ft, f, out):
    """Add penalty + friction forces of the candidate nodes into f; out = (F_body(3), E, dD, n).
    The penalty stiffness of node n is scale * mass[n] / dt_ref^2."""
    fbx = fby = fbz = 0.0
    energy = 0.0
    dissipation = 0.0
    active = 0
    for c in range(candidates.shape[0]):
        i = candidates[c]
        n = node_ids[i]
        d, nx, ny, nz = signed_distance(
            kind, g, x[n, 0] - body_pos[0], x[n, 1] - body_pos[1], x[n, 2] - body_pos[2]
        )
        if d >= 0.0:
            ft[i, 0] = ft[i, 1] = ft[i, 2] = 0.0
            continue
        active += 1
        k = scale * mass[n] / (dt_ref * dt_ref)
        fn = -k * d
        # relative velocity, its tangential part
        vx, vy, vz = v[n, 0] - body_vel[0], v[n, 1] - body_vel[1], v[n, 2] - body_vel[2]
        vn = vx * nx + vy * ny + vz * nz
        vx, vy, vz = vx - vn * nx, vy - vn * ny, vz - vn * nz
        # previous tangential force carried into the current tangent plane, magnitude kept
        tx, ty, tz = ft[i, 0], ft[i, 1], ft[i, 2]
        old = math.sqrt(tx * tx + ty * ty + tz * tz)
        tn = tx * nx + ty * ny + tz * nz
        tx, ty, tz = tx - tn * nx, ty - tn * ny, tz - tn * nz
        proj = math.sqrt(tx * tx + ty * ty + tz * tz)
        if proj > 0.0:
            tx, ty, tz = tx * (old / proj), ty * (old / proj), tz * (old / proj)
        # elastic predictor, Coulomb corrector
        tx -= k * dt_slip * vx
        ty -= k * dt_slip * vy
        tz -= k * dt_slip * vz
        trial = math.sqrt(tx * tx + ty * ty + tz * tz)
        cap = mu * fn
        if trial > cap:
            dissipation += cap * (trial - cap) / k
            ratio = cap / trial
            tx, ty, tz = tx * ratio, ty * ratio, tz * ratio
        ft[i, 0], ft[i, 1], ft[i, 2] = tx, ty, tz
        px, py, pz = fn * nx + tx, fn * ny + ty, fn * nz + tz
        f[n, 0] += px
        f[n, 1] += py
        f[n, 2] += pz
        fbx -= px
        fby -= py
        fbz -= pz
        energy += 0.5 * (fn * fn + tx * tx + ty * ty + tz * tz) / k
    out[0], out[1], out[2] = fbx, fby, fbz
    out[3] = energy
    out[4] = dissipation
    out[5] = active


def _check_range(key: str, value: float, low: float, high: float, low_open: bool) -> float:
    v = float(value)
    ok = not math.isnan(v) and (v > low if low_open else v >= low) and v <= high
    if not ok:
        bracket = "(" if low_open else "["
        raise ValueError(f"{key} = {value!r} is out of range: allowed {bracket}{low}, {high}]")
    return v


class ContactPair:
    """Penalty contact between mesh nodes ``node_ids`` and a rigid body's surface.

    ``pair.apply(x, v_half, mass, dt, f)`` adds the contact forces (N) of this cycle into ``f``
    (n_nodes, 3) at the pair's nodes and the reaction into ``body.pending_force``; x (m), v_half
    (m/s, the node velocities of the last half step) and f are (n_nodes, 3), mass (kg) is
    (n_nodes,), all float64. After it: ``force`` (3,) the total force on the body,
    ``contact_energy`` the elastic penalty energy stored now (normal 1/2 k g^2 plus tangential
    |f_t|^2 / 2k, J),
    ``friction_dissipation`` the cumulative friction work (J), ``penalty_release`` the cumulative
    stored energy released by stiffness falls (J; zero while the step never exceeds the first
    one), ``n_active`` the penetrating nodes.
    """

    def __init__(self, body, node_ids, friction: float = 0.1, penalty_scale: float = 0.1,
                 search_margin: float = 1e-3):
        ids = np.asarray(node_ids)
        if ids.ndim != 1 or ids.size == 0 or not np.issubdtype(ids.dtype, np.integer):
            raise ValueError(f"node_ids must be a non-empty 1-D integer array, got {node_ids!r}")
        if ids.min() < 0:
            raise ValueError(f"node_ids = {int(ids.min())} is out of range: allowed [0, n_nodes)")
        if np.unique(ids).size != ids.size:
            raise ValueError("node_ids contains repeated node ids: each node may appear once")
        self.body = body
        self.node_ids = np.sort(ids).astype(np.int64)
        self.friction = _check_range("friction", friction, 0.0, 10.0, low_open=False)
        self.penalty_scale = _check_range("penalty_scale", penalty_scale, 0.0, 0.5, low_open=True)
        # search_margin = inf checks every node every cycle (the exhaustive reference)
        self.search_margin = _check_range("search_margin", search_margin, 0.0, math.inf, True)
        self.force = np.zeros(3)
        self.contact_energy = 0.0
        self.friction_dissipation = 0.0
        self.penalty_release = 0.0
        self.n_active = 0
        self._ft = np.zeros((self.node_ids.size, 3))
        self._distance = np.empty(self.node_ids.size)
        self._out = np.zeros(6)
        self._candidates = np.empty(0, dtype=np.int64)
        self._refresh_position = None  # body position at the last refresh
        self._time_left = 0.0  # simulated time the candidate list stays valid
        self._cycles_left = 0
        self._dt_prev = None  # the step v_half was integrated over (slip increment)
        self._dt_ref = None  # the step the penalty stiffness is computed from

    def apply(self, x: np.ndarray, v_half: np.ndarray, mass: np.ndarray, dt: float,
              f: np.ndarray) -> None:
        """Add this cycle's contact forces into ``f`` and the reaction into the body."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"dt = {dt!r} is out of range: allowed (0, inf) s")
        body = self.body
        if self._refresh_due(dt):
            self._refresh(x, v_half, mass)
        if self._dt_ref is None or dt > self._dt_ref:
            self._lower_stiffness(dt)
        _contact(body.surface.kind, body.surface.geometry, body.position, body.velocity,
                 self._candidates, self.node_ids, x, v_half, mass, self._dt_ref,
                 dt if self._dt_prev is None else self._dt_prev, self.penalty_scale,
                 self.friction, self._ft, f, self._out)
        self._dt_prev = dt
        self.force = self._out[:3].copy()
        body.pending_force += self.force
        self.contact_energy = float(self._out[3])
        self.friction_dissipation += float(self._out[4])
        self.n_active = int(self._out[5])
        self._time_left -= dt
        self._cycles_left -= 1

    def _lower_stiffness(self, dt: float) -> None:
        """Take ``dt`` as the reference step: every k falls by r = (dt_ref / dt)^2. The stored
        tangential forces scale by r (the elastic slip is kept), so the stored energy scales by r
        at the last gaps; the fall (1 - r) of the last cycle's energy is booked as released."""
        if self._dt_ref is not None:
            r = (self._dt_ref / dt) ** 2
            self._ft *= r
            self.penalty_release += (1.0 - r) * self.contact_energy
        self._dt_ref = dt

    def _refresh_due(self, dt: float) -> bool:
        if self._refresh_position is None or self._cycles_left <= 0 or self._time_left < dt:
            return True
        moved = np.linalg.norm(self.body.position - self._refresh_position)
        return moved > 0.5 * self.search_margin

    def _refresh(self, x: np.ndarray, v_half: np.ndarray, mass: np.ndarray) -> None:
        """Recompute all distances, keep nodes within the margin, check nothing was missed."""
        if self._refresh_position is None:
            if self.node_ids[-1] >= x.shape[0]:
                raise ValueError(
                    f"node_ids = {int(self.node_ids[-1])} is out of range: "
                    f"allowed [0, {x.shape[0]})"
                )
            bad = self.node_ids[~(mass[self.node_ids] > 0.0)]
            if bad.size:
                raise ValueError(
                    f"mass[{int(bad[0])}] = {float(mass[bad[0]])!r} is out of range: "
                    "allowed (0, inf) kg"
                )
        surface = self.body.surface
        _distances(surface.kind, surface.geometry, self.body.position, self.node_ids, x,
                   self._distance)
        skipped = np.ones(self.node_ids.size, dtype=bool)
        skipped[self._candidates] = False
        missed = np.flatnonzero(skipped & (self._distance < 0.0))
        if self._refresh_position is not None and missed.size:
            i = missed[0]
            raise SimulationError(
                f"contact search missed node {int(self.node_ids[i])} at "
                f"({', '.join(f'{c * 1e3:.4g}' for c in x[self.node_ids[i]])}) mm: it penetrates "
                f"the surface by {-self._distance[i]:.3g} m; increase search_margin "
                f"({self.search_margin!r} m)", time=self.body.time)
        near = self._distance < self.search_margin
        self._candidates = np.flatnonzero(near).astype(np.int64)
        self._ft[~near] = 0.0
        speed = float(np.sqrt((v_half[self.node_ids] ** 2).sum(axis=1)).max())
        # travel budget margin/2 for the nodes at twice their current top speed
        self._time_left = math.inf if speed == 0.0 else 0.25 * self.search_margin / speed
        self._cycles_left = MAX_REFRESH_CYCLES
        self._refresh_position = self.body.position.copy()


class ContactImpulse:
    """Cumulative impulse of each of the contact ``pairs`` on its body (N s) and the time it
    spans (s), from construction on: after each cycle ``update(dt)`` adds dt_n * ``pair.force``,
    dt_n = (dt_{n-1/2} + dt_{n+1/2}) / 2 the leapfrog kick of that force, exactly the impulse
    the nodes and bodies received. ``last_step``: dt_{n-1/2} of the first cycle to come (the
    engine's ``last_step``; 0 before its first cycle, whose kick is half a step). The difference
    of two readings over the difference of their ``time`` is the exact mean force between them:
    a load-cell reading that does not alias the per-cycle chatter of a few contact nodes, as an
    instantaneous sample every output step does."""

    def __init__(self, pairs, last_step: float) -> None:
        self.pairs = tuple(pairs)
        self.impulse = np.zeros((len(self.pairs), 3))
        self.time = 0.0
        self._dt_prev = last_step

    def update(self, dt: float) -> None:
        """Add the cycle just completed, whose step dt_{n+1/2} was ``dt`` (the engine's
        ``dt_half``; call once after every cycle)."""
        dt_n = 0.5 * (self._dt_prev + dt)
        self._dt_prev = dt
        for k, pair in enumerate(self.pairs):
            self.impulse[k] += dt_n * pair.force
        self.time += dt_n
