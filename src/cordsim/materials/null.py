"""A do-nothing law for profiling (``python -m cordsim.bench``): zero stress and a fixed sound
speed, so an element pass with it costs the kinematics and forces alone, and the cost of a real
law is the difference. Not a material model; it is never built from a configuration."""

from __future__ import annotations

from typing import NamedTuple

from cordsim.materials import Material, NoState
from cordsim.materials.jit import point


class NullParams(NamedTuple):
    """The fixed sound speed, m/s."""

    c: float


@point
def kernel(p, state, q, F, dt):
    """Contract kernel: zero Cauchy stress, sound speed ``p.c``, no stored energy."""
    return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), p.c, 0.0


#: the do-nothing law as a material (the cord's density and small-strain wave speed)
NULL = Material("null", 1040.0, NullParams(50.0), kernel, 50.0, None, lambda n: NoState())
