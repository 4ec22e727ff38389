"""The engine's clock: which elements an element pass runs, the next step and every node's kick.

Without subcycling (:class:`NoSubcycling`) every node and element advances on the one stable
step. Subcycling (:class:`Subcycling`, ``Engine(subcycle=N)`` with N > 1; the nodal partition of
Belytschko, Yen & Mullen 1979, LS-DYNA's subcycling in spirit). Small nodes: those of elements
whose reference step is below N x the smallest one (the thin pia), of contact pairs and of
moving boundary conditions; the other nodes are large. Elements with a small node are computed
every cycle; the rest, whose nodes are all large, every N cycles. Small nodes are kicked every
cycle with the small step; large nodes once per macro step H = N dt (central difference on their
own clock: the kick (H_prev + H_next) / 2 at the macro time, then a constant velocity, so their
positions between macro times are the linear interpolation the small elements need). A macro
step is fixed when it opens: N x the small step, which is bounded by the small elements' step
and by 1 / N of the step of every element that has a large node; if the small elements' step
falls during it, the remaining time is split into more, shorter small steps, so the large nodes'
step stays the one their kick assumed. The partition follows the elements' steps: where an
element with a large node would hold the macro step below N small steps (a cord element
flattened under the pellet), its nodes become small at that macro time (promoted; they stay
small), so the few elements that stiffen run every cycle instead of every node taking shorter
steps. Energies are consistent only at macro times
(``synchronized``), where every node and element is at the same time. It adds a
time-discretisation error that vanishes with the step (at second order without bulk viscosity:
tests/test_solver_subcycling.py), so it is an option whose effect on the study's outputs is
measured (docs/performance.md), not a default.

A clock is called three times a cycle, in this order: :meth:`~NoSubcycling.run_elements` (with
the engine's element pass ``run(fast, dt_mat, dt_prev)``), :meth:`~NoSubcycling.next_step` and
:meth:`~NoSubcycling.node_steps` (the kick and work span :mod:`cordsim.solver.leapfrog` takes).
A ``synchronous`` cycle (the engine's relaxation cycles) opens a macro step of one step, so
every node and element advances together.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from cordsim.solver.elements import point_rows, state_points

#: a small step may exceed the small elements' fresh stable step by this fraction (within the
#: 1 - dt_safety margin) before the macro step is split into more small steps
_SUBSTEP_SLACK = 0.01
#: a promotion takes every element with a large node whose step is below this multiple of the
#: macro step, not only those that bind it now, so that a compressing region is promoted in a
#: few partitions rather than one per macro step
_PROMOTION_MARGIN = 2.0


def stable_step(element_dt: np.ndarray, dt_safety: float, max_dt: float) -> float:
    """The step ``element_dt`` (the elements' L / c) allows: ``dt_safety`` x the smallest,
    bounded by ``max_dt``."""
    return min(dt_safety * float(np.min(element_dt)), max_dt)


class NoSubcycling:
    """One clock for every node and element: each cycle is a macro step of one step."""

    synchronized = True
    promotions = 0

    def __init__(self) -> None:
        self.macro_time = 0.0  # when the last macro step (the last cycle) opened

    def run_elements(self, run: Callable, t: float, cycles: int, dt_prev: float, moved: float,
                     dt_mat: float | None, synchronous: bool) -> None:
        """Every element at x(t): the material step ``dt_mat`` (None: ``dt_prev``), the work
        span ``moved`` (the step that brought x to t)."""
        run(True, dt_prev if dt_mat is None else dt_mat, moved)
        self.macro_time = t

    def next_step(self, t: float, element_dt: np.ndarray, dt_safety: float,
                  max_dt: float) -> float:
        """The stable step of every element."""
        return stable_step(element_dt, dt_safety, max_dt)

    def node_steps(self, dt_n: float, moved: float) -> tuple[np.ndarray, np.ndarray]:
        """One kick ``dt_n`` and work span ``moved`` for every node."""
        return np.array([dt_n]), np.array([moved])


class Subcycling:
    """Subcycling by ``n`` (module docstring) of ``parts`` (the engine's, whose element order
    and material state :meth:`partition` changes) of the mesh ``hexes`` on ``n_nodes`` nodes.
    ``stable_dt0``: each element's stable step in the reference state (L / c0 at its scaled
    mass); ``kept_small()``: the node-id arrays that must be small (contact pairs, moving
    boundary conditions), asked for when the partition is made, at the first subcycled cycle
    (contacts are often added late)."""

    def __init__(self, n: int, parts: Sequence, hexes: np.ndarray, n_nodes: int,
                 stable_dt0: np.ndarray, kept_small: Callable[[], Sequence[np.ndarray]]) -> None:
        self.n = n
        self._parts, self._hexes, self._n_nodes = parts, hexes, n_nodes
        self._stable_dt0 = stable_dt0
        self._kept_small = kept_small
        self.small_node: np.ndarray | None = None  # set by the partition
        self.fast_elems = np.arange(hexes.shape[0])
        self.large_elems = np.arange(0)  # elements with a large node (bound the macro step)
        self.synchronized = True  # this cycle opened a macro step: every node at one time
        self.macro_time = 0.0  # when the last macro step opened
        self.promotions = 0  # partitions after the first (elements promoted to every cycle)
        self._macro_length = 0.0  # the length of the open one (it closes at the sum)
        self._substeps = 1  # small steps the open macro step was fixed to
        self._since = 0.0  # time since the last macro step opened: at a macro time, its length
        self._promoted: np.ndarray | None = None  # nodes made small at this macro time
        self._dt_next = 0.0  # the step next_step returned last

    def partition(self) -> None:
        """The first partition: small nodes from the reference steps and :attr:`kept_small`."""
        dt0 = self._stable_dt0
        small = np.zeros(self._n_nodes, dtype=bool)
        small[self._hexes[dt0 < self.n * dt0.min()]] = True
        for nodes in self._kept_small():
            small[nodes] = True
        self._reorder(small)

    def _reorder(self, small: np.ndarray) -> None:
        """Take ``small`` as the small nodes, and order each part's elements every-cycle first
        (its material state permuted alike)."""
        has_small = small[self._hexes].any(axis=1)
        for p in self._parts:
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
        self.large_elems = np.flatnonzero(~small[self._hexes].all(axis=1))

    def run_elements(self, run: Callable, t: float, cycles: int, dt_prev: float, moved: float,
                     dt_mat: float | None, synchronous: bool) -> None:
        """The every-cycle elements at x(t), and at a macro time (one opens when the last has
        closed, on a (re)started clock and on a ``synchronous`` cycle) the others, whose laws
        step over the macro step that closed; ``dt_mat`` overrides both material steps."""
        if not synchronous and self.small_node is None:
            self.partition()
        self.synchronized = (synchronous or cycles == 0
                             or self.macro_time + self._macro_length - t <= 1e-6 * dt_prev)
        self._substeps = 1 if synchronous else self.n
        self._since = t - self.macro_time if cycles else 0.0
        run(True, dt_prev if dt_mat is None else dt_mat, moved)
        if self.synchronized:
            run(False, self._since if dt_mat is None else dt_mat, self._since)
            self.macro_time = t

    def next_step(self, t: float, element_dt: np.ndarray, dt_safety: float,
                  max_dt: float) -> float:
        """At a macro time, open a macro step and return its first small step; between, the
        next small step of the open one."""
        dt_fast = stable_step(element_dt[self.fast_elems], dt_safety, max_dt)
        if not self.synchronized:
            self._dt_next = self._substep(t, dt_fast)
            return self._dt_next
        self._promoted = None
        if self._substeps > 1 and self._large_step(element_dt, dt_safety) < self.n * dt_fast:
            self._promote(element_dt, dt_safety, dt_fast)
            dt_fast = stable_step(element_dt[self.fast_elems], dt_safety, max_dt)
        dt_next = min(dt_fast, self._large_step(element_dt, dt_safety) / self._substeps)
        self._macro_length = self._substeps * dt_next
        self._dt_next = dt_next
        return dt_next

    def _large_step(self, element_dt: np.ndarray, dt_safety: float) -> float:
        """The stable step of the elements with a large node (inf without one)."""
        return (dt_safety * float(np.min(element_dt[self.large_elems]))
                if self.large_elems.size else np.inf)

    def _promote(self, element_dt: np.ndarray, dt_safety: float, dt_fast: float) -> None:
        """Make small the nodes of every element with a large node whose step is below
        :data:`_PROMOTION_MARGIN` x the macro step ``n dt_fast`` (at a macro time, where every
        node is at one time), and partition again."""
        slow = self.large_elems[dt_safety * element_dt[self.large_elems]
                                < _PROMOTION_MARGIN * self.n * dt_fast]
        small = self.small_node.copy()
        small[self._hexes[slow]] = True
        self._promoted = small & ~self.small_node
        self._reorder(small)
        self.promotions += 1

    def _substep(self, t: float, dt_fast: float) -> float:
        """The remaining time of the open macro step in equal steps no longer than ``dt_fast``
        (normally the one the macro step opened with), give or take ``_SUBSTEP_SLACK`` of it (a
        step lagging the element pass by one cycle, as the unsubcycled engine's always does)."""
        remaining = self.macro_time + self._macro_length - t
        return remaining / math.ceil(remaining / dt_fast * (1.0 - _SUBSTEP_SLACK))

    def node_steps(self, dt_n: float, moved: float) -> tuple[np.ndarray, np.ndarray]:
        """Kick length and work span of every node: small nodes (dt_n, moved) every cycle,
        large nodes their macro-step values at macro times and 0 between (one value for all
        before the partition)."""
        if self.small_node is None:
            return np.array([dt_n]), np.array([moved])
        macro = self.synchronized
        large_kick = 0.5 * (self._since + self._macro_length) if macro else 0.0
        kick = np.where(self.small_node, dt_n, large_kick)
        span = np.where(self.small_node, moved, self._since if macro else 0.0)
        if self._promoted is not None:
            # from the macro step that closed to the first small step
            kick[self._promoted] = 0.5 * (self._since + self._dt_next)
            span[self._promoted] = self._since
            self._promoted = None
        return kick, span
