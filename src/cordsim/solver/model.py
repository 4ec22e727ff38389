"""What a run is made of: parts (material + element formulation), nodal boundary conditions and
run settings, each validated once on construction with errors that name key, value and range."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from cordsim.precision import check_precision

FORMULATIONS = ("full", "reduced")
BC_KINDS = ("fixed", "velocity", "displacement")


class MeshLike(Protocol):
    """The fields of ``cordsim.mesh.Mesh`` the solver reads (docs/architecture.md)."""

    nodes: np.ndarray
    hexes: np.ndarray
    part: np.ndarray
    part_names: tuple[str, ...]
    node_sets: dict[str, np.ndarray]


def _check_range(key: str, value: float, lo: float, hi: float, *, lo_open: bool = False) -> None:
    ok = (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:  # NaN fails both comparisons
        bracket = "(" if lo_open else "["
        raise ValueError(f"{key} = {value!r} is outside the allowed range {bracket}{lo}, {hi}]")


@dataclass(frozen=True)
class PartSpec:
    """One part: its material object (``cordsim.materials.build``), element formulation, for
    ``reduced`` the hourglass coefficient kappa (stiffness k = 4 kappa G V0^(1/3), see
    :mod:`cordsim.solver.setup`), and the working precision of its element and law arithmetic
    (:mod:`cordsim.precision`)."""

    material: Any
    formulation: str = "full"
    hourglass_coefficient: float = 0.1
    precision: str = "float64"

    def __post_init__(self) -> None:
        if self.formulation not in FORMULATIONS:
            raise ValueError(f"formulation = {self.formulation!r}; allowed: {FORMULATIONS}")
        _check_range("hourglass_coefficient", self.hourglass_coefficient, 0.0, 1.0)
        check_precision("precision", self.precision)


@dataclass(frozen=True)
class NodalBC:
    """Constraint on ``components`` (0=x, 1=y, 2=z) of ``nodes``: ``fixed`` (zero velocity), or a
    prescribed ``velocity`` (m/s) or ``displacement`` (m) given by ``function(t)`` (t in s)."""

    nodes: np.ndarray
    components: tuple[int, ...]
    kind: str = "fixed"
    function: Callable[[float], float] | None = None

    def __post_init__(self) -> None:
        if self.kind not in BC_KINDS:
            raise ValueError(f"kind = {self.kind!r}; allowed: {BC_KINDS}")
        for c in self.components:
            if c not in (0, 1, 2):
                raise ValueError(f"components contains {c!r}; allowed: 0, 1, 2")
        if (self.kind == "fixed") != (self.function is None):
            raise ValueError(f"kind = {self.kind!r} needs function "
                             f"{'None' if self.kind == 'fixed' else 'f(t)'}")
        object.__setattr__(self, "nodes", np.asarray(self.nodes, dtype=np.int64))


def symmetry(nodes: np.ndarray, axis: int) -> NodalBC:
    """Symmetry plane normal to ``axis``: zero normal velocity on ``nodes``."""
    return NodalBC(nodes, (axis,), "fixed")


def ramp(total: float, duration: float) -> Callable[[float], float]:
    """Smooth (half-cosine) ramp from 0 to ``total`` over ``duration`` s, then constant."""
    _check_range("duration", duration, 0.0, np.inf, lo_open=True)

    def f(t: float) -> float:
        return total * (0.5 - 0.5 * np.cos(np.pi * min(t / duration, 1.0)))
    return f


@dataclass(frozen=True)
class RunSettings:
    """Dynamic-stage controls (SI): end time (absolute: a stage may continue a run), history
    interval, field output times (displacement fields) and, among them, ``frame_times``: those
    at which a full field frame is taken (:mod:`cordsim.solver.field_frames`);
    ``energy_tolerance`` is the largest |balance error| / max
    energy before the run stops (the max over the run of the body's kinetic and internal
    energies, the external work and the free rigid bodies' kinetic energy). (Model controls -- step safety, bulk viscosity, mass scaling
    target, gravity -- are :class:`cordsim.solver.engine.Engine` arguments.)"""

    end_time: float
    output_interval: float
    field_times: Sequence[float] = ()
    frame_times: Sequence[float] = ()
    energy_tolerance: float = 0.1
    max_cycles: int = 10_000_000
    progress: bool | None = None

    def __post_init__(self) -> None:
        _check_range("end_time", self.end_time, 0.0, np.inf, lo_open=True)
        _check_range("output_interval", self.output_interval, 0.0, self.end_time, lo_open=True)
        _check_range("energy_tolerance", self.energy_tolerance, 0.0, np.inf, lo_open=True)
        _check_range("max_cycles", self.max_cycles, 1, np.inf)
        for t in self.field_times:
            _check_range("field_times", t, 0.0, self.end_time)
        outside = sorted(set(self.frame_times) - set(self.field_times))
        if outside:
            raise ValueError(f"frame_times {outside!r} are not field times; allowed: a subset "
                             "of field_times")


def check_engine_controls(dt_safety: float, bulk_q1: float, bulk_q2: float,
                          target_dt: float | None, gravity: Sequence[float] | None,
                          max_dt: float | None = None, dynamic_mass_scaling: bool = False,
                          subcycle: int = 1) -> None:
    """Validate the Engine's numerical controls (ranges and conflicts named in the error)."""
    _check_range("dt_safety", dt_safety, 0.0, 1.0, lo_open=True)
    _check_range("bulk_q1", bulk_q1, 0.0, 10.0)
    _check_range("bulk_q2", bulk_q2, 0.0, 1.0)
    for key, value in (("target_dt", target_dt), ("max_dt", max_dt)):
        if value is not None:
            _check_range(key, value, 0.0, np.inf, lo_open=True)
    if gravity is not None and len(gravity) != 3:
        raise ValueError(f"gravity = {gravity!r}; allowed: a 3-vector in m/s^2")
    if dynamic_mass_scaling and target_dt is None:
        raise ValueError("dynamic_mass_scaling = True needs a target_dt; allowed: a "
                         "target_dt in s, or dynamic_mass_scaling = False")
    if not (isinstance(subcycle, (int, np.integer)) and 1 <= subcycle <= 64):
        raise ValueError(f"subcycle = {subcycle!r}; allowed: an integer in [1, 64]")
    if subcycle > 1 and dynamic_mass_scaling:
        raise ValueError("subcycle > 1 with dynamic_mass_scaling = True; allowed: one of "
                         "them (a mass raised mid-interval has no consistent large-node kick)")
