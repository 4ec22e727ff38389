"""Unit conversion at the configuration boundary.

Configuration keys carry their unit in the name (``element_size_mm``, ``velocity_m_s``,
``area_mm2``); the library works in SI. This module is the one place where the conversion happens,
keyed by the name's unit suffix, so a key's unit and its conversion cannot drift apart.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

#: unit suffix of a configuration key -> factor to SI
SUFFIX_TO_SI: dict[str, float] = {
    "_mm": 1e-3,
    "_mm2": 1e-6,
    "_mm3": 1e-9,
    "_m": 1.0,
    "_m_s": 1.0,
    "_mm_s": 1e-3,
    "_s": 1.0,
    "_ms": 1e-3,
    "_us": 1e-6,
    "_per_s": 1.0,
    "_m4_per_N_s": 1.0,
    "_Pa": 1.0,
    "_kPa": 1e3,
    "_MPa": 1e6,
    "_N": 1.0,
    "_mm_per_N": 1e-3,
    "_g": 1e-3,
    "_kg": 1.0,
    "_kg_m3": 1.0,
    "_Hz": 1.0,
    "_m_s2": 1.0,
}


def split_unit(key: str) -> tuple[str, float | None]:
    """Return ``(name_without_suffix, factor_to_SI)``; factor is None for dimensionless keys."""
    for suffix in sorted(SUFFIX_TO_SI, key=len, reverse=True):
        if key.endswith(suffix):
            return key[: -len(suffix)], SUFFIX_TO_SI[suffix]
    return key, None


def to_si(key: str, value: Any) -> Any:
    """Convert one configuration value (scalar or list) to SI according to its key's suffix."""
    _, factor = split_unit(key)
    if factor is None or isinstance(value, (str, bool)) or value is None:
        return value
    if isinstance(value, (list, tuple)):
        return [v * factor for v in value]
    return value * factor


def si_mapping(section: Mapping[str, Any]) -> dict[str, Any]:
    """Convert a flat configuration mapping to SI, dropping the unit suffix from each key."""
    out = {}
    for key, value in section.items():
        name, _ = split_unit(key)
        out[name] = to_si(key, value)
    return out
