"""The configuration schema: workflow/schemas/config.schema.yaml, written by hand, completed by
its material laws' part, made from the law records (:data:`cordsim.materials.params.LAWS`).

A material mapping (``materials.cord`` ...) is ``$defs.material``: its ``model`` one of the
registered laws, and then the keys of that law, ``$defs.<law>``: the record's parameters
(numbers with their unit, bounds and description) and choices (the options), each required,
and the optional ``viscoelastic`` wrapper and effects, whose entries the file holds. So a law
registered with :func:`cordsim.materials.params.register_law` is a configuration's ``model``
with nothing else to write, and the schema cannot drift from the validation.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from cordsim.config.validate import load_schema
from cordsim.materials.law import Law
from cordsim.materials.params import LAWS, VARIANTS, Param

#: the hand-written part of the schema
SCHEMA_FILE = Path(__file__).resolve().parents[3] / "workflow" / "schemas" / "config.schema.yaml"


def _bound(value: float) -> float | int:
    """A bound as the schema writes it (``0``, not ``0.0``: messages quote it)."""
    return int(value) if value.is_integer() else value


def _number(param: Param) -> dict[str, Any]:
    """The schema of a numeric key."""
    out: dict[str, Any] = {"type": "number"}
    if not math.isinf(param.lower):
        out["minimum" if param.lower_inclusive else "exclusiveMinimum"] = _bound(param.lower)
    if not math.isinf(param.upper):
        out["maximum" if param.upper_inclusive else "exclusiveMaximum"] = _bound(param.upper)
    out["description"] = param.description + ("" if param.unit == "1" else f", {param.unit}")
    return out


def law_schema(law: Law) -> dict[str, Any]:
    """The ``$defs`` entry of a law record (:class:`cordsim.materials.law.Law`): its ``model``,
    its parameters and choices, all required, then the wrapper and effects it may carry."""
    keys = {p.key: _number(p) for p in law.parameters}
    keys.update({c.key: {"enum": list(c.options), "description": c.description}
                 for c in law.choices})
    return {"type": "object", "additionalProperties": False,
            "required": ["model", *keys],
            "properties": {"model": {"const": law.name}, **keys,
                           **{name: {"$ref": f"#/$defs/{name}"}
                              for name in ("viscoelastic", *VARIANTS)}}}


def material_schema(names: list[str]) -> dict[str, Any]:
    """``$defs.material``: ``model`` one of ``names``, then the keys of that law (a chain of
    ``if``/``then``/``else`` on the model; the last law is the final ``else``)."""
    *first, last = names
    branch: dict[str, Any] = {"$ref": f"#/$defs/{last}"}
    for name in reversed(first):
        branch = {"if": {"properties": {"model": {"const": name}}},
                  "then": {"$ref": f"#/$defs/{name}"}, "else": branch}
    return {"type": "object", "required": ["model"],
            "properties": {"model": {"enum": names}}, **branch}


def config_schema(path: str | Path = SCHEMA_FILE) -> dict[str, Any]:
    """The schema of a study configuration: the file at ``path`` with ``$defs.material`` and one
    ``$defs`` entry per law registered now."""
    schema = load_schema(path)
    schema["$defs"].update({name: law_schema(law) for name, law in LAWS.items()})
    schema["$defs"]["material"] = material_schema(list(LAWS))
    return schema
