"""Mass scaling: per-element density factors that hold the stable step at a target.

Mass scaling (``Engine(target_dt=...)``) raises the density of every element whose stable step is
below the target, once from the reference state (:class:`MassScaling`); with
``dynamic_mass_scaling`` also after the element pass of every cycle
(:class:`DynamicMassScaling`; LS-DYNA's DT2MS < 0 with MS1ST = 0), so elements that stiffen or
thin out as they deform keep the step at the target instead of dragging it down. A mass raised
at a moving node carries kinetic energy no force did work for: it is booked in ``work``, which
the energy balance counts with the external work.
"""

from __future__ import annotations

import numpy as np


class MassScaling:
    """Density factors ``scale`` (n_elements,) fixed from the reference state: each element's
    factor brings ``dt_safety`` x its reference step ``reference_dt`` (L / c0 at its physical
    density) up to ``target_dt`` (c ~ rho^(-1/2)); all 1 where ``target_dt`` is None.
    ``added_mass`` (kg): the mass the factors add to the physical one (``density`` x ``V0``);
    ``work`` (J): the kinetic energy added mass has carried in."""

    def __init__(self, target_dt: float | None, dt_safety: float, reference_dt: np.ndarray,
                 density: np.ndarray, V0: np.ndarray) -> None:
        self.target_dt = target_dt
        self.scale = (np.ones(reference_dt.size) if target_dt is None
                      else np.maximum(1.0, (target_dt / (dt_safety * reference_dt)) ** 2))
        self.added_mass = float(np.sum((self.scale - 1.0) * density * V0))
        self.work = 0.0

    def after_element_pass(self, element_dt: np.ndarray, v: np.ndarray,
                           mass: np.ndarray) -> None:
        """Called after every element pass; the factors stay as they are."""


class DynamicMassScaling(MassScaling):
    """:class:`MassScaling` raised again after every element pass. ``hexes``: the elements'
    nodes; ``corner_volume`` (n_elements, 8): each element corner's share of the volume, through
    which a density change moves the nodal masses."""

    def __init__(self, target_dt: float, dt_safety: float, reference_dt: np.ndarray,
                 density: np.ndarray, V0: np.ndarray, hexes: np.ndarray,
                 corner_volume: np.ndarray) -> None:
        super().__init__(target_dt, dt_safety, reference_dt, density, V0)
        self._dt_safety = dt_safety
        self._density, self._hexes, self._corner_volume = density, hexes, corner_volume

    def after_element_pass(self, element_dt: np.ndarray, v: np.ndarray,
                           mass: np.ndarray) -> None:
        """Every element whose step (``element_dt``, L / c at its current mass) fell below the
        target gets the density factor that brings it back (c ~ rho^(-1/2); with bulk viscosity
        the step comes back slightly short, and the next pass tops it up); the nodal ``mass``
        grows in place. The kinetic energy the added mass carries at ``v`` (v_{n-1/2}) goes to
        ``work``. The cycle keeps the step of the lighter mass (conservative)."""
        dt_e = self._dt_safety * element_dt
        low = np.flatnonzero(dt_e < self.target_dt)
        if not low.size:
            return
        old = self.scale[low]
        self.scale[low] = old * (self.target_dt / dt_e[low]) ** 2
        corner = ((self.scale[low] - old) * self._density[low])[:, None] \
            * self._corner_volume[low]
        dm = np.bincount(self._hexes[low].ravel(), corner.ravel(), minlength=mass.size)
        self.work += 0.5 * float(np.dot(dm, np.einsum("ij,ij->i", v, v)))
        mass += dm
        self.added_mass += float(corner.sum())


def mass_scaling(target_dt: float | None, dynamic: bool, dt_safety: float,
                 reference_dt: np.ndarray, density: np.ndarray, V0: np.ndarray,
                 hexes: np.ndarray, corner_volume: np.ndarray) -> MassScaling:
    """The engine's mass scaling: none (``target_dt`` None), from the reference state, or
    ``dynamic`` (every cycle)."""
    if dynamic:
        return DynamicMassScaling(target_dt, dt_safety, reference_dt, density, V0, hexes,
                                  corner_volume)
    return MassScaling(target_dt, dt_safety, reference_dt, density, V0)
