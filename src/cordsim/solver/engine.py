"""The explicit central-difference (leapfrog) engine: model arrays, lumped mass, mass scaling and
one cycle t_n -> t_{n+1}. The drivers (:mod:`cordsim.solver.dynamics`, :mod:`cordsim.solver.relax`)
decide what to do between cycles.

One cycle, with x = x_n and v = v_{n-1/2} on entry:
  1. element kernels: internal force f_int(x_n), stable step dt_{n+1/2}, work += trapezoid;
  2. external force: gravity, then each contact pair adds its forces (``pair.apply``);
  3. v_{n+1/2} = v_{n-1/2} + dt_n (f_ext - f_int) / m, dt_n = (dt_{n-1/2} + dt_{n+1/2}) / 2;
     boundary conditions overwrite the constrained components;
  4. the applied external force (incl. reactions) m dv/dt_n + f_int gives the external work by the
     same trapezoidal rule as the internal work, so the balance is exact to O(dt^2);
  5. rigid bodies advance, x_{n+1} = x_n + dt_{n+1/2} v_{n+1/2}.

Mass scaling (``target_dt``) raises the density of every element whose stable step is below
the target, once from the reference state; with ``dynamic_mass_scaling`` also after the element
pass of every cycle (LS-DYNA's DT2MS < 0 with MS1ST = 0), so elements that stiffen or thin out
as they deform keep the step at the target instead of dragging it down. A mass raised at a
moving node carries kinetic energy no force did work for: it is booked in
``mass_scaling_work``, which the energy balance counts with the external work.

Subcycling (``subcycle = N > 1``; the nodal partition of Belytschko, Yen & Mullen 1979,
LS-DYNA's subcycling in spirit). Small nodes: those of elements whose reference step is below
N x the smallest one (the thin pia), of contact pairs and of moving boundary conditions; the
other nodes are large. Elements with a small node are computed every cycle; the rest, whose
nodes are all large, every N cycles. Small nodes are kicked every cycle with the small step;
large nodes once per macro step H = N dt (central difference on their own clock: the kick
(H_prev + H_next) / 2 at the macro time, then a constant velocity, so their positions between
macro times are the linear interpolation the small elements need). A macro step is fixed when
it opens: N x the small step, which is bounded by the small elements' step and by 1 / N of the
step of every element that has a large node; if the small elements' step falls during it, the
remaining time is split into more, shorter small steps, so the large nodes' step stays the one
their kick assumed. Energies are consistent only at macro times (``synchronized``), where every
node and element is at the same time. It adds a time-discretisation error that vanishes with
the step (at second order without bulk viscosity: tests/test_solver_subcycling.py), so it is an
option whose effect on the study's outputs is measured (docs/performance.md), not a default.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numba
import numpy as np

from cordsim.materials.dispatch import cacheable, register
from cordsim.solver import hex8
from cordsim.solver.assembly import gather, node_element_map
from cordsim.solver.elements import (INVERTED, ElementControls, full_cycle,
                                     full_cycle_uncached, new_element_arrays, point_rows,
                                     reduced_cycle, reduced_cycle_uncached, state_points)
from cordsim.solver.errors import SimulationError
from cordsim.solver.full_block import S as BLOCK
from cordsim.solver.leapfrog import finish_nodes, kick_velocities, n_chunks
from cordsim.solver.model import MeshLike, NodalBC, PartSpec, check_engine_controls

#: shear strain of the probe that measures a law's shear modulus for the hourglass stiffness
_PROBE_SHEAR = 1e-6
#: time step of that probe: short enough to give the instantaneous (unrelaxed) modulus
_PROBE_DT = 1e-12
#: subcycling: a small step may exceed the small elements' fresh stable step by this fraction
#: (within the 1 - dt_safety margin) before the macro step is split into more small steps
_SUBSTEP_SLACK = 0.01


def shear_modulus(material) -> float:
    """Small-strain (instantaneous) shear modulus of any law, measured through its kernel."""
    F = np.eye(3)
    F[0, 1] = _PROBE_SHEAR
    sigma, _, _ = material.kernel(material.params, material.new_state(1), 0, F, _PROBE_DT)
    return sigma[3] / _PROBE_SHEAR


@dataclass
class PartData:
    """One part at run time: its elements (global ids), spec, material state and controls."""

    name: str
    spec: PartSpec
    elems: np.ndarray
    state: object
    controls: ElementControls
    #: elems[:n_fast] run every cycle, elems[n_fast:] once per macro step (subcycling)
    n_fast: int = 0


class Engine:
    """Arrays and the cycle of one model; ``x``, ``v``, ``t`` advance with :meth:`cycle`."""

    def __init__(self, mesh: MeshLike, parts: dict[str, PartSpec], *,
                 bcs: Sequence[NodalBC] = (), contacts: Sequence = (), bodies: Sequence = (),
                 gravity: Sequence[float] | None = None, dt_safety: float = 0.9,
                 bulk_q1: float = 1.5, bulk_q2: float = 0.06,
                 target_dt: float | None = None, dynamic_mass_scaling: bool = False,
                 max_dt: float | None = None, subcycle: int = 1,
                 min_elements_per_thread: int = 1000) -> None:
        check_engine_controls(dt_safety, bulk_q1, bulk_q2, target_dt, gravity, max_dt,
                              dynamic_mass_scaling, subcycle)
        self.subcycle = int(subcycle)
        self.target_dt = target_dt
        self.dynamic_mass_scaling = bool(dynamic_mass_scaling)
        # an upper bound on the step (None: the stable step alone): a soft model whose stable
        # step lets a fast contact move a node a large share of an element per cycle
        self.max_dt = np.inf if max_dt is None else float(max_dt)
        # below this many elements per thread a part runs on one thread (pool overhead ~50 us)
        self.min_elements_per_thread = max(1, int(min_elements_per_thread))
        self.X = np.ascontiguousarray(mesh.nodes, dtype=np.float64)
        self.hexes = np.ascontiguousarray(mesh.hexes, dtype=np.int64)
        self.part_of = np.asarray(mesh.part)
        self.part_names = tuple(mesh.part_names)
        missing = set(self.part_names) - set(parts)
        if missing or set(parts) - set(self.part_names):
            raise ValueError(f"parts keys {sorted(parts)} must equal the mesh part_names "
                             f"{list(self.part_names)}")
        self.bcs, self.contacts, self.bodies = list(bcs), list(contacts), list(bodies)
        self.dt_safety = dt_safety
        n_nodes, ne = self.X.shape[0], self.hexes.shape[0]
        for bc in self.bcs:
            if bc.nodes.size and (bc.nodes.min() < 0 or bc.nodes.max() >= n_nodes):
                raise ValueError(f"boundary condition node ids must lie in [0, {n_nodes - 1}]")

        # before the geometry: a NaN coordinate would pass its det J0 <= 0 test (min(inf, nan)
        # is inf) and surface later in whichever element the threads reach first
        bad_nodes = np.flatnonzero(~np.isfinite(self.X).all(axis=1))
        if bad_nodes.size:
            node = int(bad_nodes[0])
            users = np.flatnonzero((self.hexes == node).any(axis=1))
            used = (f", first used by element {int(users[0])} (part "
                    f"{self.part_names[self.part_of[users[0]]]!r})" if users.size else "")
            raise SimulationError(f"non-finite reference coordinate at node {node} "
                                  f"({', '.join(map(repr, self.X[node].tolist()))}) m{used}",
                                  time=0.0)
        self.V0, self.B, self.gamma, nodal_volume, min_det = hex8.reference_geometry(
            self.X, self.hexes, hex8.DN_GAUSS, hex8.N_GAUSS, hex8.HOURGLASS_BASE)
        if all(spec.formulation == "full" for spec in parts.values()):
            # only the reduced element reads them: 256 B per element a full model need not hold
            self.gamma = self.gamma[:0]
        bad = np.flatnonzero(min_det <= 0.0)
        if bad.size:
            e = int(bad[0])
            raise SimulationError("inverted reference element (det J0 <= 0)", time=0.0, element=e,
                                  part=self.part_names[self.part_of[e]],
                                  position=self.X[self.hexes[e]].mean(axis=0))
        self.indptr, self.rows = node_element_map(self.hexes, n_nodes)
        self.out = new_element_arrays(ne)
        self.mass_scale = np.ones(ne)
        self.hg_stiffness = np.zeros(ne)
        self.density = np.zeros(ne)
        self.parts: list[PartData] = []
        for p_idx, name in enumerate(self.part_names):
            spec = parts[name]
            register(spec.material.params, spec.material.kernel)  # element kernels dispatch on it
            elems = np.flatnonzero(self.part_of == p_idx).astype(np.int64)
            n_points = state_points(spec.formulation, elems.size)
            ctl = ElementControls(float(spec.material.density), bulk_q1, bulk_q2)
            self.parts.append(PartData(name, spec, elems, spec.material.new_state(n_points), ctl,
                                       elems.size))
            self.density[elems] = spec.material.density
            if spec.formulation == "reduced":
                G = shear_modulus(spec.material)
                # kappa times the bending-mode stiffness of a cube (4 G L, L = V0^(1/3))
                self.hg_stiffness[elems] = 4.0 * spec.hourglass_coefficient * G * np.cbrt(
                    self.V0[elems])
            if target_dt is not None:
                self._scale_mass(elems, spec.material.wave_speed0, target_dt)
        self.added_mass = float(np.sum((self.mass_scale - 1.0) * self.density * self.V0))
        self.mass_scaling_work = 0.0
        # each element corner's share of the volume: a density change moves the nodal masses
        self.corner_volume = nodal_volume if self.dynamic_mass_scaling else nodal_volume[:0]
        corner_mass = (self.density * self.mass_scale)[:, None] * nodal_volume
        self.mass = np.zeros((n_nodes, 1))
        gather(self.indptr, self.rows, corner_mass.reshape(-1, 1), self.mass)
        self.mass = self.mass[:, 0]
        self.physical_mass = np.zeros((n_nodes, 1))
        gather(self.indptr, self.rows, (self.density[:, None] * nodal_volume).reshape(-1, 1),
               self.physical_mass)
        self.physical_mass = self.physical_mass[:, 0]
        self.gravity_force = (np.zeros((n_nodes, 3)) if gravity is None
                              else self.physical_mass[:, None] * np.asarray(gravity)[None, :])

        self._pool: ThreadPoolExecutor | None = None
        self.x = self.X.copy()
        self.v = np.zeros((n_nodes, 3))
        self.t = 0.0
        self.cycles = 0
        self.f_int = np.zeros((n_nodes, 3))
        self.f_applied = np.zeros((n_nodes, 3))
        self.f_ext = np.zeros((n_nodes, 3))
        self._node_sums = np.zeros((2, n_chunks(n_nodes)))  # scratch of leapfrog.finish_nodes
        self.external_work = 0.0
        self.kinetic = 0.0
        self.dt_half = self._initial_dt()
        self.free = np.ones((n_nodes, 3), dtype=bool)
        for bc in self.bcs:
            self.free[np.ix_(bc.nodes, bc.components)] = False
        # subcycling: built at the first subcycled cycle (contacts are often added late)
        self.small_node: np.ndarray | None = None
        self.fast_elems = np.arange(ne)
        self.large_elems = np.arange(0)  # elements with a large node (bound the macro step)
        self.synchronized = True
        self.element_updates = 0  # element kernel evaluations (the cost subcycling cuts)
        self._t_macro = 0.0  # when the last macro step opened
        self._macro_next = 0.0  # the length of the open one (it closes at the sum)

    def _element_dt0(self, elems: np.ndarray, c0: float) -> np.ndarray:
        """Reference L_e / c0 for ``elems`` (initial step and mass scaling)."""
        xe = self.X[self.hexes[elems]]
        f = hex8.FACES
        d1 = xe[:, f[:, 2]] - xe[:, f[:, 0]]
        d2 = xe[:, f[:, 3]] - xe[:, f[:, 1]]
        area = 0.5 * np.linalg.norm(np.cross(d1, d2), axis=2).max(axis=1)
        return self.V0[elems] / area / c0

    def _scale_mass(self, elems: np.ndarray, c0: float, target_dt: float) -> None:
        """Per-element density factor so that safety * L/c >= target_dt (c ~ rho^(-1/2))."""
        dt_e = self.dt_safety * self._element_dt0(elems, c0)
        self.mass_scale[elems] = np.maximum(1.0, (target_dt / dt_e) ** 2)

    def _raise_mass(self) -> None:
        """Dynamic mass scaling after an element pass: every element whose step (``out.dt``,
        at its current mass) fell below the target gets the density factor that brings it back
        (c ~ rho^(-1/2); with bulk viscosity the step comes back slightly short, and the next
        pass tops it up). The kinetic energy the added mass carries at v_{n-1/2} goes to
        ``mass_scaling_work``. This cycle keeps the step of the lighter mass (conservative)."""
        dt_e = self.dt_safety * self.out.dt
        low = np.flatnonzero(dt_e < self.target_dt)
        if not low.size:
            return
        old = self.mass_scale[low]
        self.mass_scale[low] = old * (self.target_dt / dt_e[low]) ** 2
        corner = ((self.mass_scale[low] - old) * self.density[low])[:, None] \
            * self.corner_volume[low]
        dm = np.bincount(self.hexes[low].ravel(), corner.ravel(), minlength=self.mass.size)
        self.mass_scaling_work += 0.5 * float(np.dot(dm, np.einsum("ij,ij->i", self.v, self.v)))
        self.mass += dm
        self.added_mass += float(corner.sum())

    def _initial_dt(self) -> float:
        dts = [np.min(self._element_dt0(p.elems, p.spec.material.wave_speed0)
                      * np.sqrt(self.mass_scale[p.elems])) for p in self.parts if p.elems.size]
        return min(self.dt_safety * min(dts), self.max_dt)

    def _part_slice(self, p: PartData, first: int, last: int, dt_mat: float,
                    dt_prev: float) -> None:
        m = p.spec.material
        cached = cacheable(m.params)
        common = (m.params, p.state, p.controls, p.elems, first, last, self.mass_scale,
                  self.hexes, self.X, self.x, self.v, dt_mat, dt_prev)
        if p.spec.formulation == "full":
            kernel = full_cycle if cached else full_cycle_uncached
            kernel(*common, hex8.GAUSS_XI, self.out)
        else:
            kernel = reduced_cycle if cached else reduced_cycle_uncached
            kernel(*common, self.B, self.V0, self.gamma, self.hg_stiffness, self.out)

    def _run_elements(self, fast: bool, dt_mat: float, dt_prev: float) -> None:
        """Element kernels of every part's every-cycle (``fast``) or macro-step elements at the
        current x (``numba.get_num_threads()`` threads, each on its own slice)."""
        threads = numba.get_num_threads()
        for p in self.parts:
            lo, hi = (0, p.n_fast) if fast else (p.n_fast, p.elems.size)
            n = hi - lo
            self.element_updates += n
            if n == 0:
                continue
            if threads == 1 or n < self.min_elements_per_thread * threads:
                self._part_slice(p, lo, hi, dt_mat, dt_prev)
                continue
            if self._pool is None or self._pool._max_workers != threads:
                self._pool = ThreadPoolExecutor(threads)
            bounds = np.linspace(lo, hi, threads + 1).astype(int)
            # at block boundaries, so that no thread starts or ends inside a block of S slots
            bounds[1:-1] = np.clip(np.round(bounds[1:-1] / BLOCK) * BLOCK, lo, hi)
            jobs = [self._pool.submit(self._part_slice, p, int(a), int(b), dt_mat, dt_prev)
                    for a, b in zip(bounds[:-1], bounds[1:])]
            for job in jobs:
                job.result()

    def element_pass(self, dt_mat: float, dt_prev: float) -> float:
        """Run every element's kernel at the current x; return the next stable step."""
        self._run_elements(True, dt_mat, dt_prev)
        self._run_elements(False, dt_mat, dt_prev)
        self._check_elements()
        gather(self.indptr, self.rows, self.out.force.reshape(-1, 3), self.f_int)
        return min(self.dt_safety * float(np.min(self.out.dt)), self.max_dt)

    def _partition(self) -> None:
        """Split nodes into small and large, and order each part's elements every-cycle first
        (its material state permuted alike), for subcycling (module docstring)."""
        dt0 = np.empty(self.hexes.shape[0])
        for p in self.parts:
            dt0[p.elems] = self._element_dt0(p.elems, p.spec.material.wave_speed0) * np.sqrt(
                self.mass_scale[p.elems])
        small = np.zeros(self.X.shape[0], dtype=bool)
        small[self.hexes[dt0 < self.subcycle * dt0.min()]] = True
        for pair in self.contacts:
            small[pair.node_ids] = True
        for bc in self.bcs:
            if bc.kind != "fixed":
                small[bc.nodes] = True
        has_small = small[self.hexes].any(axis=1)
        for p in self.parts:
            order = np.argsort(~has_small[p.elems], kind="stable")
            new = point_rows(p.spec.formulation, np.arange(order.size)).ravel()
            old = point_rows(p.spec.formulation, order).ravel()
            n_points = state_points(p.spec.formulation, order.size)
            for arr in p.state:
                if arr.shape[-1] != n_points:
                    raise ValueError(f"part {p.name!r}: a material state array of shape "
                                     f"{arr.shape} is not indexed by point last")
                arr[..., new] = arr[..., old]  # the right side is a copy (fancy indexing)
            p.elems = p.elems[order]
            p.n_fast = int(np.count_nonzero(has_small[p.elems]))
        self.small_node = small
        self.fast_elems = np.flatnonzero(has_small)
        self.large_elems = np.flatnonzero(~small[self.hexes].all(axis=1))

    def _check_elements(self) -> None:
        bad = np.flatnonzero(self.out.status)
        if bad.size:
            e = int(bad[0])
            what = ("inverted element (J <= 0)" if self.out.status[e] == INVERTED
                    else "non-finite stress or force")
            raise SimulationError(what, time=self.t, element=e,
                                  part=self.part_names[self.part_of[e]],
                                  position=self.x[self.hexes[e]].mean(axis=0))

    def apply_bcs(self, v_new: np.ndarray, dt_next: float) -> None:
        """Overwrite constrained components of v_{n+1/2}."""
        t_mid, t_next = self.t + 0.5 * dt_next, self.t + dt_next
        for bc in self.bcs:
            idx = np.ix_(bc.nodes, bc.components)
            if bc.kind == "fixed":
                v_new[idx] = 0.0
            elif bc.kind == "velocity":
                v_new[idx] = bc.function(t_mid)
            else:
                u_now = self.x[idx] - self.X[idx]
                v_new[idx] = (bc.function(t_next) - u_now) / dt_next

    def _initial_bc_velocity(self) -> None:
        """Make v(t_0) consistent with fixed and prescribed-velocity conditions, so a velocity
        that is on from t = 0 is initial kinetic energy, not an impulse the balance cannot see."""
        for bc in self.bcs:
            if bc.kind != "displacement":
                self.v[np.ix_(bc.nodes, bc.components)] = (
                    0.0 if bc.kind == "fixed" else bc.function(self.t))

    def _macro_step(self, sub: bool, dt_fast: float) -> float:
        """Open a macro step at t_n; return its first small step."""
        n = self.subcycle if sub else 1
        dt_large = (self.dt_safety * float(np.min(self.out.dt[self.large_elems]))
                    if self.large_elems.size else np.inf)
        dt_next = min(dt_fast, dt_large / n)
        self._macro_next = n * dt_next
        return dt_next

    def _substep(self, dt_fast: float) -> float:
        """The next small step inside the open macro step: the remaining time in equal steps
        no longer than ``dt_fast`` (normally the one the macro step opened with), give or take
        ``_SUBSTEP_SLACK`` of it (a step lagging the element pass by one cycle, as the
        unsubcycled engine's always does)."""
        remaining = self._t_macro + self._macro_next - self.t
        return remaining / math.ceil(remaining / dt_fast * (1.0 - _SUBSTEP_SLACK))

    def _node_steps(self, dt_n: float, moved: float, macro: bool, since: float):
        """Kick length and work span of every node this cycle, as :mod:`leapfrog` takes them:
        one value (dt_n, moved) for all without subcycling; per node with it, large nodes
        getting their macro-step values at macro times and 0 between."""
        if self.small_node is None:
            return np.array([dt_n]), np.array([moved])
        large_kick = 0.5 * (since + self._macro_next) if macro else 0.0
        kick = np.where(self.small_node, dt_n, large_kick)
        span = np.where(self.small_node, moved, since if macro else 0.0)
        return kick, span

    def cycle(self, dt_mat: float | None = None, damp=None) -> float:
        """Advance one step; ``dt_mat`` overrides the material step (np.inf: relaxed law);
        ``damp(v_new)`` may modify v_{n+1/2} before the BCs (dynamic relaxation); either turns
        subcycling off for the cycle. Returns dt."""
        if self.cycles == 0:
            self._initial_bc_velocity()
        sub = self.subcycle > 1 and dt_mat is None and damp is None
        if sub and self.small_node is None:
            self._partition()
        dt_prev = self.dt_half
        moved = dt_prev if self.cycles else 0.0  # the step that brought x to t_n
        self._run_elements(True, dt_prev if dt_mat is None else dt_mat, moved)
        dt_fast = min(self.dt_safety * float(np.min(self.out.dt[self.fast_elems])), self.max_dt)
        macro = (not sub or self.cycles == 0  # a (re)started clock opens a macro step
                 or self._t_macro + self._macro_next - self.t <= 1e-6 * dt_prev)
        since = self.t - self._t_macro if self.cycles else 0.0  # the last macro step's length
        if macro:
            self._run_elements(False, since if dt_mat is None else dt_mat, since)
            self._t_macro = self.t
        self._check_elements()
        gather(self.indptr, self.rows, self.out.force.reshape(-1, 3), self.f_int)
        dt_next = self._macro_step(sub, dt_fast) if macro else self._substep(dt_fast)
        if not np.isfinite(dt_next) or dt_next <= 0.0:
            raise SimulationError(f"stable time step {dt_next!r} s is not positive",
                                  time=self.t)
        if self.dynamic_mass_scaling:
            self._raise_mass()
        dt_n = 0.5 * (dt_prev + dt_next) if self.cycles else 0.5 * dt_next
        kick, span = self._node_steps(dt_n, moved, macro, since)
        f_ext = self.gravity_force.copy()
        for pair in self.contacts:
            pair.apply(self.x, self.v, self.mass, dt_next, f_ext)
        self.f_ext = f_ext
        v_new = np.empty_like(self.v)
        kick_velocities(self.v, f_ext, self.f_int, self.mass, kick, v_new)
        if damp is not None:
            damp(v_new)
        self.apply_bcs(v_new, dt_next)
        # f_applied, x_{n+1}, the step's external work and the kinetic energy, in one pass
        work, self.kinetic = finish_nodes(self.v, v_new, self.mass, kick, span, self.f_int,
                                          self.f_applied, self.x, dt_next, self.cycles == 0,
                                          self._node_sums)
        self.external_work += work
        self.t_energy = self.t
        self.synchronized = macro
        if not np.isfinite(self.kinetic):
            raise SimulationError("non-finite velocity", time=self.t)
        for body in self.bodies:
            body.advance(dt_next)
        self.v = v_new
        self.t += dt_next
        self.dt_half = dt_next
        self.cycles += 1
        return dt_next
