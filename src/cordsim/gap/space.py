"""The parameter space of the gap study: an effect's parameters plus the simulated nuisances.

A point of the space is a flat mapping ``{"<effect>.<parameter>": value, "friction": value,
"velocity_m_s": value, "cord_scale": value}``. Library runs, the emulator and the fits all work in
unit-cube coordinates u in [0, 1]^d: linear in the value, or in its logarithm where the range spans
a decade or more with a positive lower bound (Prony rates, permeabilities, energy scales: what
matters there is the order of magnitude). The nuisances that are simulated are the friction
coefficient (pellet and support), the impact velocity and a cross-section scale factor (cord
dimensions); measurement noise and timing offset act on curves, not on runs
(:mod:`cordsim.gap.fit`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from cordsim.gap.effects import CANDIDATES, OUTSIDE, Effect

#: simulated nuisances: name -> (unit, allowed range of the configured bounds)
NUISANCES: dict[str, tuple[str, tuple[float, float]]] = {
    "friction": ("1", (0.0, 1.0)),
    "velocity_m_s": ("m/s", (0.5, 20.0)),
    "cord_scale": ("1", (0.5, 1.5)),
}
#: the label of the model without any effect
BASELINE = "none"
#: the library label of the baseline run again on the refinement mesh (``gap.library.refinement``):
#: its difference from the baseline is the discretisation mode (not an effect)
REFINED = "refined"
#: the key of the discretisation mode's amplitude in a fit (:mod:`cordsim.gap.fit`)
DISCRETISATION = "discretisation"


@dataclass(frozen=True)
class Dimension:
    """One coordinate of the space: its key, bounds and whether it is sampled in log."""

    key: str
    low: float
    high: float
    log: bool

    def _coord(self, value: float) -> float:
        """The sampled coordinate of a value (its logarithm for log dimensions)."""
        return math.log(value) if self.log else value

    def to_unit(self, value: float) -> float:
        lo, hi = self._coord(self.low), self._coord(self.high)
        return (self._coord(value) - lo) / (hi - lo)

    def from_unit(self, u: float) -> float:
        lo, hi = self._coord(self.low), self._coord(self.high)
        c = lo + u * (hi - lo)
        return float(math.exp(c) if self.log else c)


def effect_by_name(name: str) -> Effect:
    """A candidate or outside effect; ValueError naming the allowed names."""
    known = {**CANDIDATES, **OUTSIDE}
    if name not in known:
        raise ValueError(f"effect {name!r} is unknown; allowed: {', '.join([BASELINE, *known])}")
    return known[name]


def nuisance_bounds(section: Mapping[str, Sequence[float]]) -> dict[str, tuple[float, float]]:
    """Checked ``gap.nuisance`` bounds: each of :data:`NUISANCES` as [low, high]."""
    out = {}
    for key, (unit, (lo_ok, hi_ok)) in NUISANCES.items():
        if key not in section:
            raise ValueError(f"gap.nuisance.{key} is missing; give [low, high] ({unit})")
        lo, hi = (float(v) for v in section[key])
        if not lo_ok <= lo <= hi <= hi_ok:
            raise ValueError(f"gap.nuisance.{key} = {[lo, hi]}: need {lo_ok} <= low <= high "
                             f"<= {hi_ok} ({unit})")
        out[key] = (lo, hi)
    return out


def dimensions(effect: str, nuisance: Mapping[str, tuple[float, float]],
               channel: str) -> tuple[Dimension, ...]:
    """Coordinates of ``effect`` (``none`` and ``refined``: nuisances only) for a channel
    (``impact`` or ``indentation``: the velocity is the impact's only). Degenerate nuisance
    bounds (low = high) are fixed, not coordinates."""
    dims = []
    if effect not in (BASELINE, REFINED):
        for p in effect_by_name(effect).parameters:
            log = p.low > 0 and p.high / p.low >= 10.0
            dims.append(Dimension(f"{effect}.{p.name}", p.low, p.high, log))
    for key, (lo, hi) in nuisance.items():
        if (channel == "indentation" and key == "velocity_m_s") or hi == lo:
            continue
        dims.append(Dimension(key, lo, hi, False))
    return tuple(dims)


def fixed_nuisances(nuisance: Mapping[str, tuple[float, float]]) -> dict[str, float]:
    """Nuisances held at one value (low = high) and the nominal centre of the others."""
    return {k: 0.5 * (lo + hi) for k, (lo, hi) in nuisance.items()}


def design(dims: Sequence[Dimension], n: int, seed: int) -> np.ndarray:
    """``n`` points of a scrambled, seeded Latin hypercube in the unit cube (n, d): every
    coordinate stratified into n bins, so a small library still spans each range."""
    if n < 1:
        raise ValueError(f"gap.library: n = {n} runs; need >= 1")
    if not dims:
        return np.full((n, 0), 0.5)
    return qmc.LatinHypercube(d=len(dims), seed=seed).random(n)


def point(dims: Sequence[Dimension], u: Sequence[float]) -> dict[str, float]:
    """Flat mapping key -> value of the unit-cube point ``u``."""
    return {d.key: d.from_unit(float(x)) for d, x in zip(dims, u)}


def to_unit(dims: Sequence[Dimension], values: Mapping[str, float]) -> np.ndarray:
    """Unit-cube coordinates of a flat mapping (every dimension's key must be present)."""
    missing = [d.key for d in dims if d.key not in values]
    if missing:
        raise ValueError(f"parameter point lacks {missing}")
    return np.array([d.to_unit(values[d.key]) for d in dims])


def split_point(values: Mapping[str, float]
                ) -> tuple[dict[str, dict[str, float]], dict[str, float]]:
    """(effects mapping for :func:`cordsim.gap.effects.apply`, nuisance values) of a flat point;
    an effect's parameters that are not in the point are set to their off values."""
    effects: dict[str, dict[str, float]] = {}
    nuis = {}
    for key, v in values.items():
        if "." in key:
            name, par = key.split(".", 1)
            effects.setdefault(name, {})[par] = float(v)
        else:
            nuis[key] = float(v)
    for name, vals in effects.items():
        for p in effect_by_name(name).parameters:
            vals.setdefault(p.name, p.off)
    return effects, nuis
