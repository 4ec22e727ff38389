"""Declared material parameters (name, unit, range), the law registry and the one routine that
validates a spec.

Each law's configuration keys are declared once, as data, in its record
(:class:`cordsim.materials.law.Law`); :func:`register_law` enters the record in :data:`LAWS` and
its keys in :data:`PARAMETERS` and :data:`CHOICES`, beside those of the QLV wrapper and effects;
the workflow's config schema takes each law's keys from them (:mod:`cordsim.config.schema`), so
it cannot drift. A
configuration mapping (keys carry units: ``mu_Pa``, ``beta_per_s``) is validated and converted to
SI exactly once, into the law's frozen dataclass. Every error names the key path, the value and
the allowed range, e.g. ``materials.cord.mu_Pa = -3: must be > 0``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

from cordsim.units import split_unit, to_si

if TYPE_CHECKING:
    from cordsim.materials.law import Law


@dataclass(frozen=True)
class Param:
    """A numeric configuration key with its unit and allowed interval."""

    key: str
    unit: str
    lower: float
    upper: float
    lower_inclusive: bool
    upper_inclusive: bool
    description: str

    def allowed(self) -> str:
        """The allowed range in words: ``> 0``, ``in [0, 0.5)``."""
        if math.isinf(self.upper):
            return f"{'>=' if self.lower_inclusive else '>'} {self.lower:g}"
        left = "[" if self.lower_inclusive else "("
        right = "]" if self.upper_inclusive else ")"
        return f"in {left}{self.lower:g}, {self.upper:g}{right}"

    def check(self, value: Any, path: str) -> float:
        """Return ``value`` converted to SI, or raise ValueError naming path, value and range."""
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
            raise ValueError(f"{path} = {value!r}: must be a number {self.allowed()}")
        above = value >= self.lower if self.lower_inclusive else value > self.lower
        below = value <= self.upper if self.upper_inclusive else value < self.upper
        if not (above and below):
            raise ValueError(f"{path} = {value!r}: must be {self.allowed()}")
        return float(to_si(self.key, value))


@dataclass(frozen=True)
class Choice:
    """A string configuration key with its allowed values (the first is the default where the key
    may be omitted)."""

    key: str
    options: tuple[str, ...]
    description: str

    def check(self, value: Any, path: str) -> str:
        """Return ``value``, or raise ValueError naming path, value and the allowed options."""
        if value not in self.options:
            raise ValueError(f"{path} = {value!r}: must be one of {', '.join(self.options)}")
        return value


_INF = math.inf

#: the mass density, a key of every law
DENSITY = Param("density_kg_m3", "kg/m^3", 0.0, _INF, False, False, "mass density")

#: numeric keys of each registered law (:func:`register_law`), of one Prony term and of each
#: effect, with unit and range
PARAMETERS: dict[str, tuple[Param, ...]] = {
    "prony": (
        Param("G", "1", 0.0, 1.0, True, True, "normalised Prony shear coefficient G_i"),
        Param("beta_per_s", "1/s", 0.0, _INF, False, False, "Prony decay constant beta_i"),
    ),
    # effect variants (cordsim.materials.variant); the gap study's literature ranges are
    # narrower, in data/gap/effects.csv: these are only the bounds where each law is defined
    "damage": (
        Param("softening", "1", 0.0, 1.0, True, False,
              "Ogden-Roxburgh 1/r: largest fractional loss of the isochoric stress"),
        Param("energy_scale_Pa", "Pa", 0.0, _INF, False, False, "Ogden-Roxburgh m"),
        Param("beta", "1", 0.0, _INF, True, False, "Ogden-Roxburgh beta (band grows with W_max)"),
    ),
    "failure": (
        Param("failure_strain", "1", 0.0, _INF, False, False,
              "maximum principal engineering strain at which softening starts"),
        Param("band_strain", "1", 0.0, _INF, False, False, "strain band of the softening"),
        Param("residual", "1", 0.0, 1.0, False, True, "stress fraction kept after failure"),
    ),
    "drainage": (
        Param("nu_drained", "1", 0.0, 0.5, True, False,
              "drained Poisson's ratio (<= the law's nu)"),
        Param("permeability_m4_per_N_s", "m^4/(N s)", 0.0, _INF, False, False,
              "hydraulic permeability"),
        Param("drainage_length_mm", "mm", 0.0, _INF, False, False,
              "drainage path length to a free surface"),
    ),
}

#: optional effect sub-mappings of a material spec, in the order the variant kernel applies them
VARIANTS = ("damage", "failure", "drainage")

#: string keys of each registered law and of the viscoelastic wrapper; the first option is the
#: default (``bulk_form: paper``); ``reading`` is required
CHOICES: dict[str, tuple[Choice, ...]] = {
    "viscoelastic": (
        Choice("reading", ("overstress", "normalized"), "which reading of the paper's Eqs. 2-5"),
        Choice("history_precision", ("float64", "float32"),
               "storage of the Prony histories (float32 halves their memory; the arithmetic "
               "stays float64; docs/performance.md)"),
    ),
}


@dataclass(frozen=True)
class ViscoelasticSpec:
    """QLV Prony series: reading, per-term G_i (1) and beta_i (1/s), and the dtype its histories
    are stored in."""

    reading: str
    G: tuple[float, ...]
    beta: tuple[float, ...]
    history_precision: str = "float64"


@dataclass(frozen=True)
class DamageSpec:
    """Ogden-Roxburgh softening, SI: 1/r, m (Pa), beta."""

    softening: float
    energy_scale: float
    beta: float


@dataclass(frozen=True)
class FailureSpec:
    """Tearing: onset strain, strain band, residual stress fraction (all dimensionless)."""

    failure_strain: float
    band_strain: float
    residual: float


@dataclass(frozen=True)
class DrainageSpec:
    """Poro-viscous drainage, SI: drained Poisson's ratio, permeability (m^4/(N s)), drainage
    length (m)."""

    nu_drained: float
    permeability: float
    drainage_length: float


_VARIANT_SPECS = {"damage": DamageSpec, "failure": FailureSpec, "drainage": DrainageSpec}

#: registry: law name (the configuration's ``model``) -> its record, in registration order
LAWS: dict[str, Law] = {}


def register_law(law: Law) -> None:
    """Enter ``law`` in :data:`LAWS` and its keys in :data:`PARAMETERS` and :data:`CHOICES`; a
    name is taken once, and the law's spec dataclass must have one field per key (named as the key
    less its unit) and the law a density."""
    if law.name in LAWS or law.name in PARAMETERS or law.name in CHOICES:
        raise ValueError(f"material law {law.name!r}: the name is already taken")
    keys = [split_unit(k.key)[0] for k in (*law.parameters, *law.choices)]
    if sorted(keys) != sorted(f.name for f in fields(law.spec)) or DENSITY not in law.parameters:
        raise ValueError(f"material law {law.name!r}: {law.spec.__name__} fields must be the keys "
                         f"less their units ({', '.join(keys)}), {DENSITY.key} among them")
    LAWS[law.name] = law
    PARAMETERS[law.name] = law.parameters
    CHOICES[law.name] = law.choices


def validate(spec: Mapping[str, Any], key: str) -> tuple[Any, ViscoelasticSpec | None]:
    """Check a material mapping (``model``, the law's keys, optional ``viscoelastic``) and return
    its law's spec dataclass and the viscoelastic dataclass (None when elastic), all in SI."""
    if not isinstance(spec, Mapping):
        raise ValueError(f"{key} = {spec!r}: must be a mapping")
    model = Choice("model", tuple(LAWS), "material law").check(spec.get("model"), f"{key}.model")
    law = LAWS[model]
    values = _section(spec, key, law.parameters, law.choices,
                      extra=("model", "viscoelastic", *VARIANTS))
    law_spec = law.spec(**{split_unit(k)[0]: v for k, v in values.items()})
    visco = spec.get("viscoelastic")
    return law_spec, None if visco is None else _viscoelastic(visco, f"{key}.viscoelastic")


def validate_variants(spec: Mapping[str, Any], key: str
                      ) -> dict[str, DamageSpec | FailureSpec | DrainageSpec]:
    """The effect sub-mappings (``damage``, ``failure``, ``drainage``) present in a material
    mapping already checked by :func:`validate`, as SI dataclasses in :data:`VARIANTS` order."""
    out: dict[str, DamageSpec | FailureSpec | DrainageSpec] = {}
    for name in VARIANTS:
        if name in spec:
            params = PARAMETERS[name]
            values = _section(spec[name], f"{key}.{name}", params, ())
            out[name] = _VARIANT_SPECS[name](*(values[p.key] for p in params))
    drainage = out.get("drainage")
    if drainage is not None and drainage.nu_drained > spec["nu"]:
        raise ValueError(f"{key}.drainage.nu_drained = {drainage.nu_drained!r}: must be <= "
                         f"{key}.nu = {spec['nu']!r} (draining cannot stiffen the volume)")
    return out


def _viscoelastic(spec: Any, key: str) -> ViscoelasticSpec:
    if not isinstance(spec, Mapping):
        raise ValueError(f"{key} = {spec!r}: must be a mapping with reading and prony")
    # no default reading: which one the paper used is an open question, so the config must say
    values = _section(spec, key, (), CHOICES["viscoelastic"], extra=("prony",),
                      required=("reading", "prony"))
    terms = spec["prony"]
    if not isinstance(terms, (list, tuple)) or not 1 <= len(terms) <= 6:
        raise ValueError(f"{key}.prony = {terms!r}: must be a list of 1 to 6 terms")
    parsed = [_section(t, f"{key}.prony[{i}]", PARAMETERS["prony"], ()) for i, t in enumerate(terms)]
    G = tuple(t["G"] for t in parsed)
    if sum(G) >= 1.0:
        raise ValueError(f"{key}.prony: sum of G = {sum(G):g}: must be < 1 (paper's constraint)")
    return ViscoelasticSpec(values["reading"], G, tuple(t["beta_per_s"] for t in parsed),
                            values["history_precision"])


def _section(spec: Any, key: str, params: tuple[Param, ...], choices: tuple[Choice, ...],
             extra: tuple[str, ...] = (), required: tuple[str, ...] = ()) -> dict[str, Any]:
    """Validate one flat mapping: no unknown keys, every numeric key and every ``required`` key
    present, numbers in range, choices allowed (an omitted choice takes its first option).
    Returns SI values keyed by config key."""
    if not isinstance(spec, Mapping):
        raise ValueError(f"{key} = {spec!r}: must be a mapping")
    known = {p.key for p in params} | {c.key for c in choices} | set(extra)
    for k in spec:
        if k not in known:
            raise ValueError(f"{key}.{k}: unknown key; allowed: {', '.join(sorted(known))}")
    missing = [k for k in (*(p.key for p in params), *required) if k not in spec]
    if missing:
        raise ValueError(f"{key}: missing key(s) {', '.join(dict.fromkeys(missing))}")
    out: dict[str, Any] = {p.key: p.check(spec[p.key], f"{key}.{p.key}") for p in params}
    for c in choices:
        out[c.key] = c.check(spec.get(c.key, c.options[0]), f"{key}.{c.key}")
    return out

