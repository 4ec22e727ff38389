"""The indentation case's model (:mod:`cordsim.scenarios.indentation`): the specimen's engine
from a mesh, the ``materials:`` specs and an
:class:`~cordsim.scenarios.indentation_settings.IndentationSetup`, with its symmetry planes, the
rigid support plane under its lowest node and the flat-ended cylindrical indenter above mid-length
(:func:`build_model`), each in frictional penalty contact with the pia's ``outer`` nodes; the
indenter's travel (:class:`Travel`: a half-cosine velocity ramp, then constant speed)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from cordsim.scenarios.common import (build_parts, fixed_support, full_model_factor,
                                      symmetry_bcs, y_extent)
from cordsim.scenarios.indentation_settings import IndentationSetup
from cordsim.solver.contact import ContactPair
from cordsim.solver.engine import Engine
from cordsim.solver.rigid import FlatCylinder, PrescribedBody


@dataclass(frozen=True)
class Travel:
    """Indenter travel u(t), m: the velocity rises from 0 to ``velocity`` as a half-cosine over
    ``ramp`` s, then stays constant (u = v (t - ramp / 2)), so the first contact is not an
    impact on the (mass-scaled) pia nodes."""

    velocity: float
    ramp: float

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        v, r = self.velocity, self.ramp
        early = v * (0.5 * t - r / (2.0 * np.pi) * np.sin(np.pi * np.minimum(t, r) / r))
        return np.where(t < r, early, v * (t - 0.5 * r))


@dataclass
class IndentationModel:
    """The assembled model: engine, the two rigid bodies and their contact pairs, geometry."""

    engine: Engine
    indenter: PrescribedBody
    travel: Travel
    indenter_pair: ContactPair
    support_pair: ContactPair
    depth0: float  # initial outer anterior-posterior depth, m
    velocity: float  # indenter speed, m/s
    factor: float  # model force -> full-specimen force

    def indenter_force(self) -> float:
        """Full-specimen force on the indenter at the last cycle, N (positive: cord pushes up)."""
        return self.factor * float(self.indenter_pair.force[1])

    def support_force(self) -> float:
        """Full-specimen force on the support at the last cycle, N (positive: cord pushes down)."""
        return -self.factor * float(self.support_pair.force[1])


def build_model(mesh, materials: Mapping[str, Mapping[str, Any]],
                setup: IndentationSetup) -> IndentationModel:
    """Engine with symmetry planes, the support plane and the indenter on the pia's outer nodes."""
    y_min, y_max = y_extent(mesh)
    depth0 = y_max - y_min
    velocity = setup.rate * depth0
    cylinder = FlatCylinder.from_face_area(setup.face_area, setup.indenter_length, setup.fillet)
    travel = Travel(velocity, setup.approach_ramp * depth0 / velocity)
    indenter = PrescribedBody(cylinder, (0.0, y_max, 0.0),
                              lambda t: np.array([0.0, -travel(t), 0.0]))
    support = fixed_support(mesh)
    outer = mesh.node_sets["outer"]
    pairs = [ContactPair(indenter, outer, setup.indenter_friction, setup.penalty_scale),
             ContactPair(support, outer, setup.support_friction, setup.penalty_scale)]
    engine = Engine(mesh, build_parts(mesh, materials, setup.formulation),
                    bcs=symmetry_bcs(mesh), contacts=pairs, bodies=[indenter, support],
                    target_dt=setup.target_dt,
                    dynamic_mass_scaling=setup.target_dt is not None
                    and setup.mass_scaling == "dynamic")
    return IndentationModel(engine, indenter, travel, pairs[0], pairs[1], depth0, velocity,
                            full_model_factor(mesh))
