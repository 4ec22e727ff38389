"""The impact case's settings (:mod:`cordsim.scenarios.impact`): the pellet, everything else
(:class:`ImpactSettings`), both read from the config's ``impact:`` section (unit-suffixed keys,
SI inside) and checked as they are made (one ``ValueError`` naming the key, its value and the
allowed range); how each pellet's speed is chosen (:data:`VELOCITY_SOURCES`); and which settings
the relaxed pre-stretched state depends on (:data:`RELAX_FIELDS`, :func:`relax_key`: the identity
a restored state is checked against)."""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from cordsim.precision import PRECISIONS
from cordsim.units import si_mapping, split_unit

#: the paper's pellets and their face areas, m^2
PAPER_PELLETS = {"I": 314e-6, "II": 157e-6, "III": 78.5e-6}


def check(key: str, value: Any, ok: bool, allowed: str) -> None:
    """The impact case's range error for ``key`` = ``value`` unless ``ok``."""
    if not ok:
        raise ValueError(f"impact: {key} = {value!r} is out of range; allowed: {allowed}")


@dataclass(frozen=True)
class Pellet:
    """One pellet (SI): name, face area, full mass, impact speed, face fillet and length."""

    name: str
    face_area: float
    mass: float = 7e-3
    velocity: float = 4.5
    fillet: float = 0.5e-3
    length: float = 10e-3

    def __post_init__(self) -> None:
        check("pellets[].face_area_mm2", self.face_area * 1e6, 0 < self.face_area < 1e-2,
              "(0, 10000) mm^2")
        check("pellet_mass_g", self.mass * 1e3, 0 < self.mass < 1.0, "(0, 1000) g")
        check("velocity_m_s", self.velocity, 0 < self.velocity < 100, "(0, 100) m/s")
        check("pellet_length_mm", self.length * 1e3, 0 < self.length < 1.0, "(0, 1000) mm")
        check("fillet_mm", self.fillet * 1e3, 0 <= self.fillet < min(self.radius, self.length / 2),
              f"[0, {1e3 * min(self.radius, self.length / 2):.4g}) mm")

    @property
    def radius(self) -> float:
        """Face radius from the face area, sqrt(A / pi), m."""
        return math.sqrt(self.face_area / math.pi)


#: how an impact run ends (ImpactSettings.end_at)
END_AT = ("end_time", "max_deformation", "separation")
#: the thickness transverse compression divides the on-axis deformation by
#: (ImpactSettings.compression_reference): ``nominal`` -- the section's depth as meshed, before
#: the pre-stretch (the model's stated dimensions); ``relaxed`` -- the depth of the relaxed,
#: pre-stretched section at impact (3.8% less at 8%: 1 / sqrt(1.08))
COMPRESSION_REFERENCES = ("nominal", "relaxed")
#: the per-element strain rate Fig. 12 counts (ImpactSettings.rate_measure):
#: ``loading_mean`` -- the mean rate of the loading phase, each element's effective strain at
#: the pellet's maximum deformation over the time from first contact to it;
#: ``sampled_max`` -- the largest rate over any sampling interval of the contact
RATE_MEASURES = ("loading_mean", "sampled_max")


@dataclass(frozen=True)
class ImpactSettings:
    """Everything but the pellet (SI). ``prestretch``: engineering axial strain; ``gap``: pellet
    face to cord at t = 0; ``support_friction``: cord-support Coulomb coefficient (not stated by
    the paper; the pellet's 0.1 is used); ``field_interval``: the mid-span sampling step;
    ``strain_rate_interval``: the sampling interval of the Fig. 12 "maximum mean strain rate", a
    multiple of ``field_interval`` (the contact-window rate is taken from the field frames)
    (:mod:`cordsim.solver.strain_rate`; data/paper/assumptions.csv); ``max_dt``: an upper bound
    on the time step (the pia-free model's cord alone allows ~35 us, in which the pellet moves a
    node 10-20% of an element and the penalty contact loses energy; the pia models step at
    ~1 us and never reach it); ``subcycle``: the engine's subcycling factor (1: off; N > 1: the
    cord away from the pia steps N x the pia's step, :class:`cordsim.solver.engine.Engine`);
    ``end_at``: ``end_time`` (through rebound and unloading) or ``max_deformation`` (a
    termination sensor: the run ends one field interval after the pellet turns back,
    :func:`cordsim.scenarios.impact.past_max_deformation`; the mesh-convergence runs, which need
    nothing later) or ``separation`` (the run ends just after the pellet leaves the cord,
    :func:`cordsim.scenarios.impact.past_separation`; the studies' runs, whose outputs all end
    there); ``compression_reference`` and
    ``rate_measure``: which definition the run's reported compression and Fig. 12 fraction use
    (:data:`COMPRESSION_REFERENCES`, :data:`RATE_MEASURES`; the dataset keeps the others beside
    them); ``field_output_interval``: the step of the full field frames (stress, strain, strain
    rate, velocity; :mod:`cordsim.solver.field_frames`), a multiple of ``field_interval`` (the
    frames are taken at field times), 0 for none; ``support_compliance``: 0 for the rigid
    support, else the support's mount compliance (m/N, of the whole specimen's support) with
    relaxation time ``support_relaxation`` (a Kelvin-Voigt mount,
    :class:`cordsim.solver.rigid.MountedBody`: the gap study's ``compliant_support``);
    ``precision``: of the element and law arithmetic of every part (:mod:`cordsim.precision`;
    nodal state and time integration stay float64)."""

    prestretch: float = 0.08
    friction: float = 0.1
    support_friction: float = 0.1
    penalty_scale: float = 0.1
    gap: float = 50e-6
    gravity: float = 9.81
    end_time: float = 25e-3
    output_interval: float = 10e-6
    field_interval: float = 100e-6
    sample_rate: float = 4500.0
    relax_tolerance: float = 1e-5
    relax_max_cycles: int = 50_000
    energy_tolerance: float = 0.05
    formulation: str = "full"
    rate_threshold: float = 77.22
    strain_rate_interval: float = 100e-6
    max_dt: float = 2e-6
    subcycle: int = 1
    end_at: str = "end_time"
    compression_reference: str = "nominal"
    rate_measure: str = "loading_mean"
    field_output_interval: float = 500e-6
    support_compliance: float = 0.0
    support_relaxation: float = 1e-3
    precision: str = "float64"

    def __post_init__(self) -> None:
        check("prestretch", self.prestretch, 0 <= self.prestretch < 0.5, "[0, 0.5)")
        check("friction", self.friction, 0 <= self.friction <= 1, "[0, 1]")
        check("support_friction", self.support_friction, 0 <= self.support_friction <= 1,
              "[0, 1]")
        check("penalty_scale", self.penalty_scale, 0 < self.penalty_scale <= 0.5, "(0, 0.5]")
        check("gap_mm", self.gap * 1e3, 0 <= self.gap < 0.01, "[0, 10) mm")
        check("gravity_m_s2", self.gravity, 0 <= self.gravity < 100, "[0, 100) m/s^2")
        check("end_time_ms", self.end_time * 1e3, 0 < self.end_time <= 1.0, "(0, 1000] ms")
        check("output_interval_us", self.output_interval * 1e6,
              0 < self.output_interval <= self.end_time, "(0, end_time]")
        check("field_interval_us", self.field_interval * 1e6,
              0 < self.field_interval <= self.end_time, "(0, end_time]")
        check("sample_rate_Hz", self.sample_rate, self.sample_rate * self.end_time >= 2,
              ">= 2 / end_time")
        check("relax_tolerance", self.relax_tolerance, 0 < self.relax_tolerance < 0.1,
              "(0, 0.1)")
        check("relax_max_cycles", self.relax_max_cycles, self.relax_max_cycles >= 1, ">= 1")
        check("energy_tolerance", self.energy_tolerance, 0 < self.energy_tolerance <= 1,
              "(0, 1]")
        check("formulation", self.formulation, self.formulation in ("full", "reduced"),
              "full, reduced")
        check("rate_threshold_per_s", self.rate_threshold, self.rate_threshold > 0, "> 0")
        check("strain_rate_interval_us", self.strain_rate_interval * 1e6,
              0 < self.strain_rate_interval <= 0.5 * self.end_time, "(0, end_time / 2]")
        stride = self.strain_rate_interval / self.field_interval
        check("strain_rate_interval_us", self.strain_rate_interval * 1e6,
              abs(stride - round(stride)) <= 1e-9 * stride,
              f"a multiple of field_interval_us ({self.field_interval * 1e6:g})")
        frame_stride = self.field_output_interval / self.field_interval
        check("field_output_interval_us", self.field_output_interval * 1e6,
              self.field_output_interval == 0.0
              or (0 < self.field_output_interval <= self.end_time
                  and abs(frame_stride - round(frame_stride)) <= 1e-9 * frame_stride),
              f"0 (no frames) or a multiple of field_interval_us "
              f"({self.field_interval * 1e6:g}) in (0, end_time]")
        check("max_dt_us", self.max_dt * 1e6, 0 < self.max_dt <= self.output_interval,
              "(0, output_interval]")
        check("subcycle", self.subcycle,
              isinstance(self.subcycle, int) and 1 <= self.subcycle <= 64, "integer in [1, 64]")
        check("end_at", self.end_at, self.end_at in END_AT, ", ".join(END_AT))
        check("compression_reference", self.compression_reference,
              self.compression_reference in COMPRESSION_REFERENCES,
              ", ".join(COMPRESSION_REFERENCES))
        check("rate_measure", self.rate_measure, self.rate_measure in RATE_MEASURES,
              ", ".join(RATE_MEASURES))
        check("support_compliance_mm_per_N", self.support_compliance * 1e3,
              0 <= self.support_compliance < 1e-3, "[0, 1) mm/N")
        check("support_relaxation_ms", self.support_relaxation * 1e3,
              0 < self.support_relaxation <= 0.1, "(0, 100] ms")
        check("precision", self.precision, self.precision in PRECISIONS, ", ".join(PRECISIONS))


#: config keys of the ``impact:`` section that are not ImpactSettings fields (the workflow's)
_WORKFLOW_KEYS = {"mesh", "pellets", "readings", "pellet_mass_g", "velocity_m_s",
                  "velocity_source", "fillet_mm", "pellet_length_mm"}

#: how each pellet's impact speed is chosen (``impact.velocity_source``):
#: ``common_average`` -- one speed for every pellet, the mean of the pellets' average initial
#: slopes in the paper's Fig. 11 table (data/paper/velocities.csv): the pellets compared "for
#: the same impact velocity", at the speed the trials' loading phases show (docs/reproduction.md);
#: ``trial_average`` -- each pellet at its own trials' average slope; ``reported`` -- every
#: pellet at ``velocity_m_s`` (the experiments' nominal 4.5 m/s)
VELOCITY_SOURCES = ("common_average", "trial_average", "reported")


def settings_from_config(section: Mapping[str, Any]) -> ImpactSettings:
    """ImpactSettings from the config's ``impact:`` section (unit-suffixed keys, SI inside)."""
    si = si_mapping({k: v for k, v in section.items() if k not in _WORKFLOW_KEYS})
    names = set(ImpactSettings.__dataclass_fields__)
    unknown = sorted(set(si) - names)
    check("keys", unknown, not unknown, f"{sorted(names)} with their unit suffix")
    return ImpactSettings(**si)


def pellet_from_config(section: Mapping[str, Any], name: str) -> Pellet:
    """The pellet ``name`` of the ``impact:`` section's ``pellets`` list (I, II, III)."""
    found = [p for p in section["pellets"] if p["name"] == name]
    check("pellets[].name", name, len(found) == 1,
          f"one of {[p['name'] for p in section['pellets']]}")
    return Pellet(name=name, face_area=found[0]["face_area_mm2"] * 1e-6,
                  mass=section["pellet_mass_g"] * 1e-3, velocity=section["velocity_m_s"],
                  fillet=section["fillet_mm"] * 1e-3, length=section["pellet_length_mm"] * 1e-3)


def pellet_velocities(section: Mapping[str, Any], velocities: pd.DataFrame) -> dict[str, float]:
    """Pellet name -> impact speed (m/s) for the ``impact:`` section's pellets, by its
    ``velocity_source`` (:data:`VELOCITY_SOURCES`; ``reported`` when absent); ``velocities``: the
    paper's Fig. 11 table (``cordsim.data.paper.load_table("velocities")``)."""
    source = section.get("velocity_source", "reported")
    check("velocity_source", source, source in VELOCITY_SOURCES, ", ".join(VELOCITY_SOURCES))
    names = [p["name"] for p in section["pellets"]]
    if source == "reported":
        return {name: float(section["velocity_m_s"]) for name in names}
    average = dict(zip(velocities["pellet"], velocities["average_m_s"]))
    if source == "common_average":
        return {name: float(np.mean(list(average.values()))) for name in names}
    missing = sorted(set(names) - set(average))
    check("velocity_source", source, not missing,
          f"common_average or reported (data/paper/velocities.csv has no row for pellets "
          f"{missing})")
    return {name: float(average[name]) for name in names}


#: ImpactSettings fields the relaxed pre-stretched state depends on (the others act after it;
#: ``precision`` is not one: the workflow relaxes in float64, and a float32 run starts from those
#: positions, its pre-stretch equilibrium within ``relax_tolerance`` alike)
RELAX_FIELDS = ("prestretch", "relax_tolerance", "relax_max_cycles", "formulation", "max_dt")


def relax_section(section: Mapping[str, Any]) -> dict[str, Any]:
    """The keys of an ``impact:`` config section that set :data:`RELAX_FIELDS` (unit-suffixed,
    as in the config): all a relaxation job needs, so no other value can rerun it."""
    return {k: v for k, v in section.items()
            if k not in _WORKFLOW_KEYS and split_unit(k)[0] in RELAX_FIELDS}


def relax_key(mesh_name: str, materials: Mapping[str, Mapping[str, Any]],
              settings: ImpactSettings) -> str:
    """Identity of a relaxed state: a digest of the mesh's name, the materials and
    :data:`RELAX_FIELDS`. Runs with one key start from one relaxation
    (:func:`cordsim.scenarios.impact_model.relaxed_state`)."""
    what = {"mesh": mesh_name, "materials": materials,
            **{k: getattr(settings, k) for k in RELAX_FIELDS}}
    return hashlib.sha1(json.dumps(what, sort_keys=True).encode()).hexdigest()[:12]
