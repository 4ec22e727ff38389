"""Relaxation stage: quasi-static equilibrium under the prescribed boundary motion (the impact
case's 8% axial pre-stretch) with the material fully relaxed (kernel called with dt = np.inf, so
every Prony history has decayed: the paper's 60 s relaxation reached as its limit).

Method: adaptive dynamic relaxation (Underwood 1983): the explicit cycle with a viscous damping
of the free degrees of freedom set every cycle to critical for the lowest active mode (its
frequency from the Rayleigh quotient of the last increment). Kinetic-energy peak damping is not
used: it stalls for nu = 0.499, whose dilatational modes (K/G ~ 500) peak every few cycles.
Converged when, after ``hold_time`` (the boundary motion is then constant), the out-of-balance
force on the free degrees of freedom is below ``tolerance`` x the internal force norm (both
Euclidean over all nodes). The engine is then handed on at rest (t = 0, v = 0, boundary motion
held, energies counted from the relaxed state). :func:`restore` rebuilds that state from the
final positions alone, so models that differ only in what happens after the relaxation (the
impact case's pellets, velocities, run length) share one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cordsim.solver.engine import Engine
from cordsim.solver.errors import SimulationError
from cordsim.solver.model import NodalBC
from cordsim.solver.progress import Progress


@dataclass(frozen=True)
class RelaxResult:
    """How the relaxation ended: cycles used, final relative residual, pseudo-time reached."""

    cycles: int
    residual: float
    pseudo_time: float


def relax(eng: Engine, hold_time: float, tolerance: float = 1e-5, max_cycles: int = 200_000,
          check_every: int = 20, progress: bool | None = None) -> RelaxResult:
    """Bring ``eng`` to relaxed equilibrium (see module docstring); raise if not converged."""
    for key, value, lo in (("hold_time", hold_time, 0.0), ("tolerance", tolerance, 0.0)):
        if not value > lo:
            raise ValueError(f"{key} = {value!r} is outside the allowed range ({lo}, inf)")
    prev = {"f": eng.f_int.copy(), "x": eng.x.copy()}

    def damp(v_new: np.ndarray) -> None:
        # Underwood's adaptive dynamic relaxation: critical damping c = 2 omega of the lowest
        # active mode, omega^2 from the Rayleigh quotient of the last increment (free DOFs)
        free = eng.free
        dx = np.where(free, eng.x - prev["x"], 0.0)
        df = eng.f_int - prev["f"]
        den = float(np.sum(eng.mass[:, None] * dx * dx))
        omega2 = float(np.sum(dx * df)) / den if den > 0 else 0.0
        c = 2.0 * np.sqrt(omega2) if omega2 > 0 else 0.0
        dt = eng.dt_half
        damped = (2.0 * v_new - c * dt * eng.v) / (2.0 + c * dt)
        v_new[free] = damped[free]
        prev["f"], prev["x"] = eng.f_int.copy(), eng.x.copy()

    prog = Progress(max_cycles, progress, label="relax")
    residual = np.inf
    for n in range(1, max_cycles + 1):
        eng.cycle(dt_mat=np.inf, damp=damp)
        if n % check_every == 0 and eng.t >= hold_time:
            r = np.where(eng.free, eng.f_ext - eng.f_int, 0.0)
            ref = np.linalg.norm(eng.f_int)
            residual = float(np.linalg.norm(r) / ref) if ref > 0 else 0.0
            prog.update(n, n)
            if residual < tolerance:
                _hand_over(eng)
                return RelaxResult(n, residual, eng.t)
    raise SimulationError(f"relaxation did not converge in {max_cycles} cycles "
                          f"(residual {residual:.3g} > tolerance {tolerance:g})", time=eng.t)


#: effect state fields (cordsim.materials.variant) :func:`restore` refuses: damage's and
#: failure's maxima over the deformation path (the relaxation's path sets them, so positions
#: alone cannot restore them) and drainage's histories (not verified for it)
UNRESTORABLE = ("W_max", "kappa", "S_vol_prev", "H_vol")


def restore(eng: Engine, x: np.ndarray) -> None:
    """Put ``eng`` (built as the model that :func:`relax` brought to rest, not yet cycled) in
    that relaxed state from its final positions ``x``, without relaxing again. The relaxed laws'
    state is a function of the deformation alone (every Prony history decayed, the previous
    elastic stress that of ``x``), so the hand-over's element pass rebuilds all of it, and the
    engine is the relaxed one bit for bit. Effect state (:data:`UNRESTORABLE`) is refused,
    naming the part."""
    if eng.cycles or eng.t:
        raise ValueError(f"restore: the engine has run (t = {eng.t:g} s, {eng.cycles} cycles); "
                         "allowed: a newly built engine")
    x = np.asarray(x, dtype=float)
    if x.shape != eng.x.shape:
        raise ValueError(f"restore: positions of shape {x.shape}; allowed: the model's "
                         f"{eng.x.shape}")
    for part in eng.parts:
        for name in UNRESTORABLE:
            if getattr(part.state, name, np.empty(0)).size:
                raise ValueError(f"restore: part {part.name!r} carries {name} (effect state); "
                                 "allowed: materials without damage, failure or drainage -- "
                                 "relax such a model instead")
    eng.x[:] = x
    _hand_over(eng)


def _hand_over(eng: Engine) -> None:
    """Zero velocity, hold every prescribed boundary motion where it ended (velocity and
    displacement conditions become fixed ones), restart the clock and the energy accounts."""
    eng.v[:] = 0.0
    eng.t = 0.0
    eng.cycles = 0
    eng.dt_half = eng.element_pass(np.inf, 0.0)
    eng.out.work[:] = eng.out.stored + eng.out.hourglass
    eng.out.rate_max[:] = 0.0
    eng.out.strain_max[:] = 0.0
    eng.external_work = 0.0
    eng.mass_scaling.work = 0.0
    eng.f_applied = eng.f_int.copy()
    eng.bcs = [NodalBC(bc.nodes, bc.components) for bc in eng.bcs]
