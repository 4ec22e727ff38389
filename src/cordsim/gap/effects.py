"""The catalogue of unmodelled effects the gap diagnosis fits, and :func:`apply` that adds them.

Each effect is a material variant in configuration form (the keys and units of
``config/config.yaml`` ``materials:``), so a model with an effect runs through the same
``cordsim.materials.build`` and solver as the baseline. Parameter names, units, ranges, off values
and sources are read from ``data/gap/effects.csv``, the one place they are recorded. Example::

    >>> cord = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499,
    ...         "density_kg_m3": 1040.0, "viscoelastic": {"reading": "overstress",
    ...         "prony": [{"G": 0.406, "beta_per_s": 406.0}]}}
    >>> out = apply({"cord": cord}, {"rate_extension": {"G": 0.1, "beta_per_s": 3000.0}})
    >>> out["cord"]["viscoelastic"]["prony"][-1]
    {'G': 0.1, 'beta_per_s': 3000.0}

Candidates: ``rate_extension`` (an extra Prony term above the 77.22 /s calibration),
``cord_damage`` (Ogden-Roxburgh softening on unloading), ``pia_failure`` (pia tearing beyond a
failure strain), ``fluid_flow`` (poro-viscous drainage of the cord's volumetric stiffness).
:data:`OUTSIDE` holds real mechanisms that are none of these, for the blind suite.
"""

from __future__ import annotations

import copy
import csv
import math
import numbers
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cordsim.materials.params import validate, validate_variants


#: the part name of effects on the impact's support rather than on a material
SUPPORT = "support"


@dataclass(frozen=True)
class EffectParameter:
    """One effect parameter: config-style name, unit, literature range [low, high], the value that
    leaves the model at its baseline (``off``), and where the range comes from."""

    name: str
    unit: str
    low: float
    high: float
    off: float
    source: str


@dataclass(frozen=True)
class Effect:
    """An effect: which part it changes (``cord``, ``pia``, or ``support``: the impact's
    support, not a material), what it is, its parameters."""

    name: str
    part: str
    description: str
    parameters: tuple[EffectParameter, ...]


def effects_table_path() -> Path:
    """The repository's ``data/gap/effects.csv`` (the package is installed from ``src/``)."""
    return Path(__file__).resolve().parents[3] / "data" / "gap" / "effects.csv"


def _load_parameters(path: Path) -> dict[str, tuple[EffectParameter, ...]]:
    """Parameters per effect, in table order."""
    out: dict[str, list[EffectParameter]] = {}
    with open(path, newline="") as fh:
        for row in csv.DictReader(fh):
            out.setdefault(row["effect"], []).append(EffectParameter(
                row["parameter"], row["unit"], float(row["low"]), float(row["high"]),
                float(row["off"]), row["source"]))
    return {k: tuple(v) for k, v in out.items()}


_PARAMETERS = _load_parameters(effects_table_path())

_DESCRIPTIONS: dict[str, tuple[str, str]] = {
    "rate_extension": ("cord", "An extra QLV Prony term (G, beta) above the 77.22 /s "
                       "calibration: a stiffer cord at the impact's strain rates (uniaxial, 65% "
                       "compression, G = 0.25: +7 to +13% peak stress at 900 /s) that also "
                       "stiffens the fastest calibration curve (+1.4% at beta = 1e4 /s, +7% at "
                       "1e3 /s at 77.22 /s), a tension with the Table 1 fit."),
    "cord_damage": ("cord", "Ogden-Roxburgh pseudo-elastic softening of the isochoric cord stress "
                    "below its maximum energy: loading unchanged, softer unloading "
                    "(cordsim.materials.damage)."),
    "pia_failure": ("pia", "Pia tearing: irreversible softening to a residual stress beyond a "
                    "maximum principal strain, over a short strain band "
                    "(cordsim.materials.failure)."),
    "fluid_flow": ("cord", "Fluid leaving the loaded cord: the volumetric stiffness relaxes from "
                   "undrained to drained with the consolidation time of a permeability and a "
                   "drainage length (cordsim.materials.poroviscous). Over the literature ranges "
                   "tau = 1.2 s to ~1e7 s: within a 25 ms impact at most ~2% of the "
                   "undrained-drained difference relaxes, within the 1.4 s of the 0.5 /s "
                   "indentation up to ~70%."),
    "cord_stiffness": ("cord", "Outside the candidates: a rate-independent scale on the cord's "
                       "equilibrium Ogden coefficient (specimen or species stiffness). It changes "
                       "loading and unloading alike and has no hysteresis, rate or volume "
                       "mechanism, so no candidate reproduces it."),
    "pia_stiffening": ("pia", "Outside the candidates: a stiffer intact pia at every strain "
                       "(species or test differences in the pia fit). It stiffens loading and "
                       "reduces the peak compression, the opposite of pia tearing, and involves "
                       "no cord mechanism."),
    "compliant_support": ("support", "Outside the candidates: the specimen's support on a "
                          "massless spring and dashpot (cordsim.solver.rigid.MountedBody; "
                          "impact only) instead of rigid. It gives under the load and returns "
                          "with a delay, so the pellet's unloading is slower and its maximum "
                          "displacement larger, with no change in the tissue."),
}

_CANDIDATE_NAMES = ("rate_extension", "cord_damage", "pia_failure", "fluid_flow")
_OUTSIDE_NAMES = ("cord_stiffness", "pia_stiffening", "compliant_support")


def _effect(name: str) -> Effect:
    part, description = _DESCRIPTIONS[name]
    return Effect(name, part, description, _PARAMETERS[name])


#: the effects the diagnosis fits
CANDIDATES: dict[str, Effect] = {n: _effect(n) for n in _CANDIDATE_NAMES}
#: real mechanisms outside the candidate list (the diagnosis should call them "unexplained")
OUTSIDE: dict[str, Effect] = {n: _effect(n) for n in _OUTSIDE_NAMES}


def _add_prony_term(spec: dict, values: Mapping[str, float]) -> None:
    visco = spec.get("viscoelastic")
    if visco is None:
        raise ValueError("rate_extension: the cord has no viscoelastic section to extend")
    visco["prony"] = [*visco["prony"], {"G": values["G"], "beta_per_s": values["beta_per_s"]}]


def _sub_mapping(section: str) -> Callable[[dict, Mapping[str, float]], None]:
    """An applier that writes the effect's parameters as the material's ``section`` mapping."""
    def add(spec: dict, values: Mapping[str, float]) -> None:
        spec[section] = dict(values)
    return add


def _scale_stiffness(spec: dict, values: Mapping[str, float]) -> None:
    key = "mu_Pa" if spec["model"] == "ogden" else "E_Pa"
    spec[key] = spec[key] * values["mu_scale"]


_APPLY: dict[str, Callable[[dict, Mapping[str, float]], None]] = {
    "rate_extension": _add_prony_term,
    "cord_damage": _sub_mapping("damage"),
    "pia_failure": _sub_mapping("failure"),
    "fluid_flow": _sub_mapping("drainage"),
    "cord_stiffness": _scale_stiffness,
    "pia_stiffening": _scale_stiffness,
}


def _checked(effect: Effect, values: Any) -> dict[str, float]:
    """The effect's values as floats in parameter order, or ValueError naming the effect, the
    parameter, the value and the allowed range (``[low, high]``, or the off value)."""
    if not isinstance(values, Mapping):
        raise ValueError(f"effect {effect.name} = {values!r}: must be a mapping of parameter "
                         "values")
    names = [p.name for p in effect.parameters]
    for k in values:
        if k not in names:
            raise ValueError(f"effect {effect.name}: unknown parameter {k!r}; allowed: "
                             f"{', '.join(names)}")
    missing = [n for n in names if n not in values]
    if missing:
        raise ValueError(f"effect {effect.name}: missing parameter(s) {', '.join(missing)}")
    out = {}
    for p in effect.parameters:
        v = values[p.name]
        ok = (not isinstance(v, bool) and isinstance(v, numbers.Real) and not math.isnan(v)
              and (p.low <= v <= p.high or v == p.off))
        if not ok:
            raise ValueError(f"effect {effect.name}: {p.name} = {v!r} ({p.unit}) must be in "
                             f"[{p.low:g}, {p.high:g}] or the off value {p.off:g}")
        out[p.name] = float(v)
    return out


def apply(materials: Mapping[str, Mapping], effects: Mapping[str, Mapping[str, float]]
          ) -> dict[str, dict]:
    """New materials mapping (config form: same keys/units as config/config.yaml
    `materials:`) with every named effect (candidate or outside; two at once allowed, also
    two on the same part) applied with the given parameter values; raises ValueError naming
    effect, parameter, value and allowed range for out-of-range or unknown names. An effect on
    the support is checked and left to :func:`support_settings`."""
    known = {**CANDIDATES, **OUTSIDE}
    out = copy.deepcopy({k: dict(v) for k, v in materials.items()})
    touched = set()
    for name, values in effects.items():
        if name not in known:
            raise ValueError(f"effect {name!r} is unknown; allowed: {', '.join(known)}")
        effect = known[name]
        if effect.part == SUPPORT:  # not a material: support_settings
            _checked(effect, values)
            continue
        if effect.part not in out:
            raise ValueError(f"effect {name}: materials has no part {effect.part!r}")
        _APPLY[name](out[effect.part], _checked(effect, values))
        touched.add(effect.part)
    for part in sorted(touched):  # the combined spec must still be a valid material
        try:
            validate(out[part], f"materials.{part}")
            validate_variants(out[part], f"materials.{part}")
        except ValueError as err:
            raise ValueError(f"effects {', '.join(effects)}: {err}") from err
    return out


def support_settings(effects: Mapping[str, Mapping[str, float]]) -> dict[str, float]:
    """The impact settings (:class:`cordsim.scenarios.impact_settings.ImpactSettings` fields,
    SI) that the support effects among ``effects`` set: none, or the compliant support's."""
    values = effects.get("compliant_support")
    if values is None:
        return {}
    v = _checked(OUTSIDE["compliant_support"], values)
    return {"support_compliance": 1e-3 * v["compliance_mm_per_N"],
            "support_relaxation": 1e-3 * v["relaxation_ms"]}


__all__ = ["CANDIDATES", "OUTSIDE", "SUPPORT", "Effect", "EffectParameter", "apply",
           "effects_table_path", "support_settings"]
