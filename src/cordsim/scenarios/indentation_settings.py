"""The indentation case's settings (:mod:`cordsim.scenarios.indentation`): one run's
:class:`IndentationSetup`, read from the flat, unit-suffixed mapping the ``indentation:`` section
gives a run (SI inside) and checked as it is made (one ``ValueError`` naming the key, its value
and the allowed range: :func:`check`); the mass scaling modes (:data:`MASS_SCALING`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from cordsim.solver.model import FORMULATIONS
from cordsim.units import si_mapping

#: mass scaling modes: "initial" scales once from the reference state; "dynamic" (LS-DYNA's
#: default, MS1ST = 0) keeps the step at the target as the cord stiffens under the indenter
MASS_SCALING = ("initial", "dynamic")


def check(key: str, value: Any, ok: bool, allowed: str) -> None:
    """The indentation case's range error for ``key`` = ``value`` unless ``ok``."""
    if not ok:
        raise ValueError(f"indentation.{key} = {value!r} is out of range: allowed {allowed}")


@dataclass(frozen=True)
class IndentationSetup:
    """One indentation run, SI (errors name these SI fields). Built from the flat,
    unit-suffixed config mapping by :meth:`from_config` (``rate_per_s``, ``preload_N``,
    ``face_area_mm2``, ``fillet_mm``, ``indenter_length_mm``, ``target_dt_us`` ...)."""

    rate: float  # nominal compression rate, 1/s (velocity = rate x D0)
    final_compression: float  # stop at this compression after preload
    preload: float = 0.2  # full-specimen indenter force that starts the test, N
    face_area: float = 19.6e-6  # indenter face area, m^2 (5 mm diameter)
    fillet: float = 0.2e-3  # indenter edge fillet radius, m
    indenter_length: float = 5e-3  # m (only its face and fillet touch the cord)
    indenter_friction: float = 0.1
    support_friction: float = 0.1
    target_dt: float | None = None  # mass scaling target step, s (None: no scaling)
    mass_scaling: str = "initial"  # "initial": once at t = 0 | "dynamic": re-scaled every cycle
    output_step: float = 0.0025  # compression between history rows
    approach_ramp: float = 0.02  # velocity ramp-up time x v / D0 (first contact is no impact)
    formulation: str = "full"
    penalty_scale: float = 0.1

    def __post_init__(self) -> None:
        check("rate_per_s", self.rate, 0.0 < self.rate <= 1e4, "(0, 1e4] 1/s")
        check("final_compression", self.final_compression, 0.0 < self.final_compression < 0.95,
              "(0, 0.95)")
        check("preload", self.preload, 0.0 < self.preload <= 10.0, "(0, 10] N")
        check("face_area", self.face_area, 0.0 < self.face_area < 1e-3, "(0, 1e-3) m^2")
        check("indenter_friction", self.indenter_friction, 0.0 <= self.indenter_friction <= 1.0,
              "[0, 1]")
        check("support_friction", self.support_friction, 0.0 <= self.support_friction <= 1.0,
              "[0, 1]")
        check("target_dt", self.target_dt,
              self.target_dt is None or 0.0 < self.target_dt <= 1e-3, "None or (0, 1e-3] s")
        check("mass_scaling", self.mass_scaling, self.mass_scaling in MASS_SCALING,
              f"one of {MASS_SCALING}")
        check("output_step", self.output_step, 0.0 < self.output_step <= 0.1, "(0, 0.1]")
        check("formulation", self.formulation, self.formulation in FORMULATIONS,
              f"one of {FORMULATIONS}")
        check("penalty_scale", self.penalty_scale, 0.0 < self.penalty_scale <= 0.5, "(0, 0.5]")
        check("approach_ramp", self.approach_ramp, 0.0 < self.approach_ramp <= 0.2, "(0, 0.2]")
        radius = math.sqrt(self.face_area / math.pi)
        check("fillet", self.fillet, 0.0 <= self.fillet < min(radius, 0.5 *
              self.indenter_length), f"[0, {min(radius, 0.5 * self.indenter_length):.4g}) m "
              "(the face radius or half the indenter length)")

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> IndentationSetup:
        """Setup from a flat unit-suffixed mapping; unknown keys raise, naming the key."""
        si = si_mapping(section)
        names = {f.name for f in fields(cls)}
        unknown = sorted(k for k, name in zip(section, si) if name not in names)
        if unknown:
            raise ValueError(f"indentation: unknown key(s) {unknown}")
        return cls(**si)
