"""The explicit central-difference (leapfrog) engine: model arrays, lumped mass and one cycle
t_n -> t_{n+1}. The drivers (:mod:`cordsim.solver.dynamics`, :mod:`cordsim.solver.relax`)
decide what to do between cycles; the engine is built with a mass scaling
(:mod:`cordsim.solver.mass_scaling`) and a clock, subcycled or not
(:mod:`cordsim.solver.subcycling`).

One cycle, with x = x_n and v = v_{n-1/2} on entry:
  1. element kernels: internal force f_int(x_n), stable step dt_{n+1/2}, work += trapezoid
     (the clock says which elements run; mass scaling may then raise masses);
  2. external force: gravity, then each contact pair adds its forces (``pair.apply``);
  3. v_{n+1/2} = v_{n-1/2} + dt_n (f_ext - f_int) / m, dt_n = (dt_{n-1/2} + dt_{n+1/2}) / 2
     (per node, from the clock); boundary conditions overwrite the constrained components;
  4. the applied external force (incl. reactions) m dv/dt_n + f_int gives the external work by the
     same trapezoidal rule as the internal work, so the balance is exact to O(dt^2);
  5. rigid bodies advance, x_{n+1} = x_n + dt_{n+1/2} v_{n+1/2}.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numba
import numpy as np

from cordsim.materials.dispatch import cacheable, register
from cordsim.solver import hex8
from cordsim.solver.assembly import gather, node_element_map
from cordsim.materials import single_precision
from cordsim.precision import in_precision
from cordsim.solver import elements
from cordsim.solver.elements import (INVERTED, ElementControls, Geometry, NodalState,
                                     PartSlice, StepControls, new_element_arrays, state_points)
from cordsim.solver.errors import SimulationError
from cordsim.solver.full_block import S as BLOCK
from cordsim.solver.leapfrog import finish_nodes, kick_velocities, n_chunks
from cordsim.solver.mass_scaling import mass_scaling
from cordsim.solver.model import MeshLike, NodalBC, PartSpec, check_engine_controls
from cordsim.solver.subcycling import NoSubcycling, Subcycling, stable_step

#: shear strain of the probe that measures a law's shear modulus for the hourglass stiffness
_PROBE_SHEAR = 1e-6
#: time step of that probe: short enough to give the instantaneous (unrelaxed) modulus
_PROBE_DT = 1e-12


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
    #: the spec's material in the part's working precision (its float32 form, or itself)
    material: object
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
        self.hg_stiffness = np.zeros(ne)
        self.density = np.zeros(ne)
        reference_dt = np.empty(ne)  # L_e / c0 of every element at its physical density
        self.parts: list[PartData] = []
        for p_idx, name in enumerate(self.part_names):
            spec = parts[name]
            material = (spec.material if spec.precision == "float64"
                        else single_precision(spec.material))
            register(material.params, material.kernel)  # element kernels dispatch on it
            elems = np.flatnonzero(self.part_of == p_idx).astype(np.int64)
            n_points = state_points(spec.formulation, elems.size)
            ctl = ElementControls(float(spec.material.density), bulk_q1, bulk_q2)
            self.parts.append(PartData(name, spec, material, elems, material.new_state(n_points),
                                       ctl, elems.size))
            self.density[elems] = spec.material.density
            if spec.formulation == "reduced":
                G = shear_modulus(spec.material)
                # kappa times the bending-mode stiffness of a cube (4 G L, L = V0^(1/3))
                self.hg_stiffness[elems] = 4.0 * spec.hourglass_coefficient * G * np.cbrt(
                    self.V0[elems])
            reference_dt[elems] = self._element_dt0(elems, spec.material.wave_speed0)
        self.mass_scaling = mass_scaling(target_dt, dynamic_mass_scaling, dt_safety,
                                         reference_dt, self.density, self.V0, self.hexes,
                                         nodal_volume)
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
        stable_dt0 = reference_dt * np.sqrt(self.mass_scale)  # at the scaled masses
        self.subcycling = (NoSubcycling() if subcycle == 1 else Subcycling(
            int(subcycle), self.parts, self.hexes, n_nodes, stable_dt0, self._kept_small))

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
        self.dt_half = stable_step(stable_dt0, dt_safety, self.max_dt)
        self.free = np.ones((n_nodes, 3), dtype=bool)
        for bc in self.bcs:
            self.free[np.ix_(bc.nodes, bc.components)] = False
        self.element_updates = 0  # element kernel evaluations (the cost subcycling cuts)

    @property
    def mass_scale(self) -> np.ndarray:
        """Every element's density factor (the element kernels read it)."""
        return self.mass_scaling.scale

    @property
    def added_mass(self) -> float:
        """The mass mass scaling has added, kg."""
        return self.mass_scaling.added_mass

    @property
    def mass_scaling_work(self) -> float:
        """The kinetic energy mass added at moving nodes carried in, J (energy balance)."""
        return self.mass_scaling.work

    @property
    def synchronized(self) -> bool:
        """Whether the last cycle began at a macro time, where every node and element is at one
        time and the energies are consistent (always, without subcycling)."""
        return self.subcycling.synchronized

    @property
    def last_step(self) -> float:
        """The step that brought x to t: dt_{n-1/2}, 0 before the first cycle."""
        return self.dt_half if self.cycles else 0.0

    def _element_dt0(self, elems: np.ndarray, c0: float) -> np.ndarray:
        """Reference L_e / c0 for ``elems`` (initial step and mass scaling)."""
        xe = self.X[self.hexes[elems]]
        f = hex8.FACES
        d1 = xe[:, f[:, 2]] - xe[:, f[:, 0]]
        d2 = xe[:, f[:, 3]] - xe[:, f[:, 1]]
        area = 0.5 * np.linalg.norm(np.cross(d1, d2), axis=2).max(axis=1)
        return self.V0[elems] / area / c0

    def _kept_small(self) -> list[np.ndarray]:
        """The nodes subcycling must kick every cycle: those of the contact pairs and of the
        moving boundary conditions, as the engine holds them now."""
        return ([pair.node_ids for pair in self.contacts]
                + [bc.nodes for bc in self.bcs if bc.kind != "fixed"])

    def _part_slice(self, p: PartData, first: int, last: int, dt_mat: float,
                    dt_prev: float) -> None:
        m = p.material
        suffix = "" if cacheable(m.params) else "_uncached"
        kernel = getattr(in_precision(elements, p.spec.precision),
                         f"{p.spec.formulation}_cycle{suffix}")
        kernel(PartSlice(m.params, p.state, p.controls, p.elems, first, last),
               Geometry(self.hexes, self.X, self.B, self.V0, self.gamma, self.hg_stiffness,
                        hex8.GAUSS_XI),
               NodalState(self.x, self.v), StepControls(dt_mat, dt_prev, self.mass_scale),
               self.out)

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
        return stable_step(self.out.dt, self.dt_safety, self.max_dt)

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

    def _external_force(self, dt_next: float) -> np.ndarray:
        """Gravity plus every contact pair's forces at x_n (reactions into the bodies)."""
        f_ext = self.gravity_force.copy()
        for pair in self.contacts:
            pair.apply(self.x, self.v, self.mass, dt_next, f_ext)
        return f_ext

    def cycle(self, dt_mat: float | None = None, damp=None) -> float:
        """Advance one step; ``dt_mat`` overrides the material step (np.inf: relaxed law);
        ``damp(v_new)`` may modify v_{n+1/2} before the BCs (dynamic relaxation); either makes
        the cycle synchronous (every node and element on one step). Returns dt."""
        if self.cycles == 0:
            self._initial_bc_velocity()
        clock = self.subcycling
        dt_prev, moved = self.dt_half, self.last_step
        # 1. element pass at x_n, the step dt_{n+1/2}, masses raised to hold it (mass scaling)
        clock.run_elements(self._run_elements, self.t, self.cycles, dt_prev, moved, dt_mat,
                           synchronous=dt_mat is not None or damp is not None)
        self._check_elements()
        gather(self.indptr, self.rows, self.out.force.reshape(-1, 3), self.f_int)
        dt_next = clock.next_step(self.t, self.out.dt, self.dt_safety, self.max_dt)
        if not np.isfinite(dt_next) or dt_next <= 0.0:
            raise SimulationError(f"stable time step {dt_next!r} s is not positive",
                                  time=self.t)
        self.mass_scaling.after_element_pass(self.out.dt, self.v, self.mass)
        dt_n = 0.5 * (dt_prev + dt_next) if self.cycles else 0.5 * dt_next
        kick, span = clock.node_steps(dt_n, moved)
        # 2. external force; 3. kick v_{n-1/2} -> v_{n+1/2}, boundary conditions
        self.f_ext = self._external_force(dt_next)
        v_new = np.empty_like(self.v)
        kick_velocities(self.v, self.f_ext, self.f_int, self.mass, kick, v_new)
        if damp is not None:
            damp(v_new)
        self.apply_bcs(v_new, dt_next)
        # 4. f_applied, x_{n+1}, the step's external work and the kinetic energy, in one pass
        work, self.kinetic = finish_nodes(self.v, v_new, self.mass, kick, span, self.f_int,
                                          self.f_applied, self.x, dt_next, self.cycles == 0,
                                          self._node_sums)
        self.external_work += work
        self.t_energy = self.t
        if not np.isfinite(self.kinetic):
            raise SimulationError("non-finite velocity", time=self.t)
        # 5. rigid bodies; the clock moves to t_{n+1}
        for body in self.bodies:
            body.advance(dt_next)
        self.v = v_new
        self.t += dt_next
        self.dt_half = dt_next
        self.cycles += 1
        return dt_next
