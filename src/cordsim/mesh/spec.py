"""What a mesh is built from: :class:`MeshSpec`, validated once, and its file name.

One frozen dataclass holds every geometric and discretisation parameter (SI), so a mesh is fully
determined by its spec and the spec is what the workflow passes as ``params``. The name scheme
``<case>_h<element size mm>_t<pia thickness mm>_<symmetry>`` (``impact_h0.8_t0.13_quarter``) is
defined here only.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any

from cordsim.units import si_mapping, split_unit

#: model extents: ``full`` (all x, z in [-L/2, L/2]), ``half`` (x >= 0, mid-sagittal symmetry),
#: ``quarter`` (x >= 0 and z >= 0, mid-sagittal and mid-span symmetry) -- docs/architecture.md axes
SYMMETRIES: dict[str, float] = {"full": 1.0, "half": 0.5, "quarter": 0.25}


@dataclass(frozen=True)
class MeshSpec:
    """Geometry and discretisation of one cord-pia mesh (all lengths in m).

    The cord cross-section is the ellipse x^2/a^2 + y^2/b^2 = 1 (a lateral, b anterior-posterior);
    the pia is the layer of uniform thickness ``pia_thickness`` *outside* it (the cord keeps its
    size as the pia thickness varies; data/paper/assumptions.csv gives the evidence).
    ``core_fraction`` sizes the O-grid's inner block (its half-height over the y of the block
    corner on the ellipse; :mod:`cordsim.mesh.divisions`). ``area_preserving`` moves boundary
    nodes outward by the local chord sag (kappa l^2 / 12) so the polygonal section has the exact
    ellipse (and pia) area to O(h^4); without it the nodes lie exactly on the curves and the section
    is short by about pi h^2 / (6 A).
    """

    case: str
    semi_axis_x: float
    semi_axis_y: float
    pia_thickness: float
    length: float
    element_size: float
    symmetry: str = "quarter"
    core_fraction: float = 0.75
    area_preserving: bool = True

    def __post_init__(self) -> None:
        _check(self.case.isidentifier(), "case", self.case, "a Python-identifier-like name")
        for key in ("semi_axis_x", "semi_axis_y", "length", "element_size"):
            value = getattr(self, key)
            _check(math.isfinite(value) and value > 0, key, value, "> 0 m")
        _check(
            math.isfinite(self.pia_thickness) and 0 <= self.pia_thickness < 0.5 * self.semi_axis_y,
            "pia_thickness", self.pia_thickness, f"[0, {0.5 * self.semi_axis_y:g}) m (half the minor semi-axis)",
        )
        _check(self.symmetry in SYMMETRIES, "symmetry", self.symmetry, f"one of {sorted(SYMMETRIES)}")
        _check(0.3 <= self.core_fraction <= 0.85, "core_fraction", self.core_fraction, "[0.3, 0.85]")
        smallest = min(self.semi_axis_x, self.semi_axis_y, 0.5 * self.length)
        _check(self.element_size <= 0.5 * smallest, "element_size", self.element_size,
               f"(0, {0.5 * smallest:g}] m (half the smallest model dimension)")

    @property
    def volume_fraction(self) -> float:
        """Share of the full specimen this model holds (1, 1/2 or 1/4)."""
        return SYMMETRIES[self.symmetry]

    @property
    def estimated_elements(self) -> float:
        """About how many hexahedra the mesh has, before building it: the cord's volume over h^3
        plus one pia layer (perimeter x length / h^2), times the symmetry share. It is low by
        about a fifth (the full 0.8 mm impact mesh: 38,400 against 47,872 built, the O-grid's
        cells being smaller than h): a guard's estimate, not a count."""
        a, b, h = self.semi_axis_x, self.semi_axis_y, self.element_size
        perimeter = math.pi * (3 * (a + b) - math.sqrt((3 * a + b) * (a + 3 * b)))  # Ramanujan
        pia = perimeter * self.length / h**2 if self.pia_thickness > 0 else 0.0
        return self.volume_fraction * (math.pi * a * b * self.length / h**3 + pia)

    @property
    def z_range(self) -> tuple[float, float]:
        """Axial extent of the model, m (the full specimen spans [-L/2, L/2])."""
        half = 0.5 * self.length
        return (0.0 if self.symmetry == "quarter" else -half, half)

    @property
    def name(self) -> str:
        """File stem, e.g. ``impact_h0.8_t0.13_quarter`` (sizes in mm, shortest exact form)."""
        h_mm = _mm_label(self.element_size)
        t_mm = _mm_label(self.pia_thickness)
        return f"{self.case}_h{h_mm}_t{t_mm}_{self.symmetry}"

    def as_meta(self) -> dict[str, Any]:
        """Plain dict of the spec (SI), stored as the mesh's ``meta``."""
        return asdict(self)

    @classmethod
    def from_meta(cls, meta: Mapping[str, Any]) -> MeshSpec:
        """Inverse of :meth:`as_meta` (extra keys are an error)."""
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(meta) - names)
        _check(not unknown, "meta", unknown, f"keys among {sorted(names)}")
        return cls(**dict(meta))


def spec_from_config(case: str, section: Mapping[str, Any]) -> MeshSpec:
    """Build a spec from a flat config mapping with unit-suffixed keys (``semi_axis_x_mm`` ...)."""
    names = {f.name for f in fields(MeshSpec)} - {"case"}
    unknown = sorted(k for k in section if split_unit(k)[0] not in names)
    _check(not unknown, "mesh config keys", unknown, f"{sorted(names)} with a unit suffix (_mm)")
    si = si_mapping(section)
    _check(len(si) == len(section), "mesh config keys", sorted(section), "each quantity once")
    return MeshSpec(case=case, **si)


def _mm_label(value_m: float) -> str:
    return f"{round(value_m * 1e3, 6):g}"


def _check(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise ValueError(f"mesh: {key} = {value!r} is invalid; allowed: {allowed}")


def catalogue(section: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """Mesh name -> flat, unit-suffixed parameters (``case`` included) for the config's
    ``meshes:`` section: every entry of ``builds`` joined with its case's cross-section and length
    and the shared O-grid settings. The workflow's params per mesh; names must be unique."""
    out: dict[str, dict[str, Any]] = {}
    for build in section["builds"]:
        case = build["case"]
        _check(case in section["cases"], "meshes.builds[].case", case, f"one of {sorted(section['cases'])}")
        entry = {**section["cases"][case], **{k: v for k, v in build.items() if k != "case"},
                 "core_fraction": section["core_fraction"], "area_preserving": section["area_preserving"]}
        name = spec_from_config(case, entry).name
        _check(name not in out, "meshes.builds", name, "each mesh once")
        out[name] = {"case": case, **entry}
    return out
