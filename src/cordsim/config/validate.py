"""Configuration validation with one clear message per offending key.

The workflow validates ``config/*.yaml`` against the configuration schema
(:func:`cordsim.config.schema.config_schema`) before any job starts. jsonschema's own messages
name neither the full key path nor the allowed range in a form a user can act on, so this module
reformats them: ``materials.cord.mu_Pa = -3.0: must be > 0``. YAML's ``.nan`` and ``.inf`` are
numbers to JSON Schema, and NaN fails no comparison, so every value of the configuration is also
checked to be finite here, once, rather than in each schema entry.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Mapping, MutableMapping, Sequence
from pathlib import Path
from typing import Any

import jsonschema
import yaml


class ConfigError(ValueError):
    """A configuration value is outside its allowed range, of the wrong type, or unknown."""


def yaml_syntax_error(err: yaml.YAMLError) -> str:
    """A YAML syntax error in one line: file, line, column and the problem."""
    mark, problem = getattr(err, "problem_mark", None), getattr(err, "problem", None)
    if mark is None or problem is None:
        return "YAML error: " + " ".join(str(err).split())
    return f"{mark.name}: YAML syntax error at line {mark.line + 1}, column {mark.column + 1}: " \
           f"{problem}"


def check_yaml_syntax(path: str | Path) -> None:
    """Raise :class:`ConfigError` naming file, line and column if ``path`` is not valid YAML
    (Snakemake's own message for a configuration file names neither)."""
    with open(path) as fh:
        try:
            yaml.safe_load(fh)
        except yaml.YAMLError as err:
            raise ConfigError(yaml_syntax_error(err)) from None


def load_schema(path: str | Path) -> dict[str, Any]:
    """Read a YAML or JSON schema file."""
    with open(path) as fh:
        return yaml.safe_load(fh)


def validate_config(config: Mapping[str, Any], schema: Mapping[str, Any] | str | Path) -> None:
    """Raise :class:`ConfigError` listing every violation of ``schema`` in ``config``."""
    if not isinstance(schema, Mapping):
        schema = load_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    # a non-finite value is reported once, as such, not also against a bound it overflows
    lines = [describe(err) for err in errors if not _non_finite(err.instance)]
    for path, value in non_finite_values(config):
        allowed = range_text(subschema(schema, config, path))
        lines.append(f"{dotted(path)} = {value!r}: must be a finite number"
                     + (f" {allowed}" if allowed else ""))
    if lines:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(lines))


def type_command_line_values(config: MutableMapping[str, Any],
                             overrides: Mapping[str, Any]) -> None:
    """Give the nested values of Snakemake's ``--config`` their YAML types in ``config``:
    Snakemake types a top-level ``key=4.5`` but leaves the values inside
    ``impact={velocity_m_s: 4.5}`` as strings (``'4.5'``), which the schema would refuse.
    ``overrides``: the ``--config`` mapping (``workflow.config_settings.config``)."""
    for key, value in overrides.items():
        target = config.get(key)
        if not (isinstance(value, Mapping) and isinstance(target, MutableMapping)):
            continue
        for k, v in value.items():
            if isinstance(v, Mapping):
                type_command_line_values(target, {k: v})
            elif isinstance(v, str):
                target[k] = yaml.safe_load(v)


def _non_finite(value: Any) -> bool:
    return isinstance(value, float) and not math.isfinite(value)


def non_finite_values(node: Any, path: tuple = ()) -> Iterator[tuple[tuple, float]]:
    """(key path, value) of every NaN or infinite number in nested mappings and lists."""
    if _non_finite(node):
        yield path, node
    elif isinstance(node, Mapping):
        for k, v in node.items():
            yield from non_finite_values(v, (*path, k))
    elif isinstance(node, (list, tuple)):
        for i, v in enumerate(node):
            yield from non_finite_values(v, (*path, i))


def subschema(schema: Mapping[str, Any], config: Any, path: tuple) -> Mapping[str, Any]:
    """The schema entry of the value at ``path`` in ``config`` (``{}`` where none declares it):
    through ``$ref``, the ``if/then/else`` branch the value at each level takes (down a chain of
    them: a branch may be another ``if``), and at the leaf the numeric branch of a ``oneOf``."""
    node, value = _deref(schema, schema), config
    for part in path:
        while "if" in node:
            holds = jsonschema.Draft202012Validator(node["if"]).is_valid(value)
            branch = _deref(schema, node.get("then" if holds else "else"))
            rest = {k: v for k, v in node.items() if k not in ("if", "then", "else")}
            node = {**rest, **branch, "properties": {**rest.get("properties", {}),
                                                     **branch.get("properties", {})}}
        child = (node.get("items") if isinstance(part, int)
                 else node.get("properties", {}).get(part, node.get("additionalProperties")))
        node, value = _deref(schema, child), value[part]
    numeric = [b for b in (_deref(schema, b) for b in node.get("oneOf", ()))
               if b.get("type") == "number"]
    return numeric[0] if numeric else node


def _deref(schema: Mapping[str, Any], node: Any) -> Mapping[str, Any]:
    """``node`` with its ``$ref`` (``#/$defs/<name>``) followed; ``{}`` for a boolean schema."""
    while isinstance(node, Mapping) and "$ref" in node:
        node = schema["$defs"][node["$ref"].rsplit("/", 1)[1]]
    return node if isinstance(node, Mapping) else {}


def key_path(err: jsonschema.ValidationError) -> str:
    """Dotted key path of a validation error, list indices in brackets."""
    return dotted(err.absolute_path)


def dotted(path: Any) -> str:
    """``("impact", "pellets", 1, "name")`` as ``impact.pellets[1].name``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "<top level>"


def describe(err: jsonschema.ValidationError) -> str:
    """One line: key, offending value, and what is allowed."""
    where = key_path(err)
    value = err.instance
    s = err.schema if isinstance(err.schema, Mapping) else {}
    v = err.validator
    if v == "additionalProperties":
        allowed = sorted(s.get("properties", {}))
        extra = sorted(set(value) - set(allowed)) if isinstance(value, Mapping) else []
        prefix = f"{where}." if where != "<top level>" else ""
        return "; ".join(
            f"{prefix}{k}: unknown key (allowed here: {', '.join(allowed)})" for k in extra
        )
    if v == "required":
        return f"{where}: missing required key ({err.message})"
    if v == "enum":
        return f"{where} = {value!r}: must be one of {', '.join(map(repr, s['enum']))}"
    if v in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"{where} = {value!r}: must be {range_text(s)}"
    if v == "type" and s.get("type") == "object" and isinstance(value, str):
        return (f"{where} = {value!r}: must be a mapping; Snakemake's --config sets a key to a "
                "string and replaces what is below it: put nested values in an overlay file "
                "and pass it with --configfile")
    if v == "type":
        return f"{where} = {value!r}: must be of type {s['type']}"
    if v in ("minItems", "maxItems"):
        return f"{where}: has {len(value)} items, {v} is {s[v]}"
    return f"{where} = {value!r}: {err.message}"


def range_text(s: Mapping[str, Any]) -> str:
    """Human form of a numeric schema range, e.g. ``> 0 and <= 1``."""
    parts = []
    if "exclusiveMinimum" in s:
        parts.append(f"> {s['exclusiveMinimum']}")
    if "minimum" in s:
        parts.append(f">= {s['minimum']}")
    if "exclusiveMaximum" in s:
        parts.append(f"< {s['exclusiveMaximum']}")
    if "maximum" in s:
        parts.append(f"<= {s['maximum']}")
    return " and ".join(parts)


#: the key path a message line starts with: ``impact.pellets[1].name = 'I': ...``
_LEADING_PATH = re.compile(r"(\w+(?:\.\w+|\[\d+\])*)")


def _parts(path: str) -> list[Any]:
    return [int(p[1:-1]) if p.startswith("[") else p
            for p in re.findall(r"\[\d+\]|[^.\[\]]+", path)]


def _depth_set(node: Any, parts: Sequence[Any]) -> int:
    """How many leading parts of a key path the nested ``node`` holds."""
    for depth, part in enumerate(parts):
        holds = (isinstance(node, Mapping) and part in node) or (
            isinstance(node, list) and isinstance(part, int) and part < len(node))
        if not holds:
            return depth
        node = node[part]
    return len(parts)


def origin(path: str, sources: Sequence[tuple[str, Mapping[str, Any]]]) -> str | None:
    """The source that sets key ``path`` in the merged configuration: the last of ``sources``
    (name, mapping) in merge order that holds the deepest part of the path (a list is replaced
    whole, so the file that holds the list sets its items); None when none holds any of it."""
    parts = _parts(path)
    depths = [(_depth_set(mapping, parts), i) for i, (_, mapping) in enumerate(sources)]
    depth, i = max(depths)
    return sources[i][0] if depth else None


def locate(err: ConfigError, files: Sequence[str | Path],
           overrides: Mapping[str, Any] | None = None) -> ConfigError:
    """``err`` with every line that starts with a key path prefixed by the file that sets the key
    (``files`` in merge order, then ``--config`` for ``overrides``), so a user knows which file
    to edit: ``config/my.yaml: impact.velocity_m_s = nan: must be ...``."""
    sources = []
    for f in files:
        with open(f) as fh:
            sources.append((str(f), yaml.safe_load(fh) or {}))
    if overrides:  # Snakemake leaves a nested --config value a string: read it as YAML
        sources.append(("--config", {k: yaml.safe_load(v) if isinstance(v, str) else v
                                     for k, v in overrides.items()}))
    head, *lines = str(err).split("\n  ")
    out = []
    for line in lines:
        match = _LEADING_PATH.match(line)
        where = origin(match.group(1), sources) if match else None
        out.append(f"{where}: {line}" if where else line)
    return ConfigError("\n  ".join([head, *out]))
