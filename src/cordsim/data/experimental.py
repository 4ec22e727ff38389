"""Digitised experimental curves: the documented CSV schema and its reader.

No experimental curves are public, so none ship. A user who digitises the published figures drops
one CSV per curve into ``data/experimental/<kind>/`` (kinds: ``cord_compression``,
``pia_tension``, ``indentation``, ``impact``); the schema of each kind is a JSON file in
``data/experimental/schema/`` (columns, units, ranges, sign convention). This module is the one
reader: it validates a file against its schema and stops with a message naming the file, column,
row and value, then returns the curve with SI column names (``nominal_stress_kPa`` becomes
``nominal_stress`` in Pa, via :mod:`cordsim.units`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from cordsim.io import listed
from cordsim.units import split_unit, to_si

KINDS: tuple[str, ...] = ("cord_compression", "pia_tension", "indentation", "impact")


class ExperimentalDataError(ValueError):
    """An experimental CSV does not follow its schema."""


def experimental_dir() -> Path:
    """The repository's ``data/experimental`` folder."""
    return Path(__file__).resolve().parents[3] / "data" / "experimental"


def load_schema(kind: str, root: str | Path | None = None) -> dict[str, Any]:
    """The schema of ``kind`` as a mapping (see ``data/experimental/README.md``)."""
    if kind not in KINDS:
        raise ExperimentalDataError(f"kind {kind!r} is unknown; allowed: {list(KINDS)}")
    path = Path(root or experimental_dir()) / "schema" / f"{kind}.json"
    return json.loads(path.read_text())


def find_files(kind: str, root: str | Path | None = None) -> list[Path]:
    """The CSV files a user placed for ``kind``, sorted by name (empty when none)."""
    schema = load_schema(kind, root)
    return listed(Path(root or experimental_dir()) / schema["directory"], "*.csv")


def check_folder(folder: str | Path) -> list[tuple[Path, str | None]]:
    """Each impact and indentation curve of an experiment folder (``impact/*.csv``,
    ``indentation/*.csv``) with its problem, the :class:`ExperimentalDataError` message (None:
    valid): what ``cordsim check-data`` prints, no library needed."""
    out: list[tuple[Path, str | None]] = []
    for kind in ("impact", "indentation"):
        for path in listed(Path(folder) / load_schema(kind)["directory"], "*.csv"):
            try:
                read_curve(path, kind)
            except ExperimentalDataError as err:
                out.append((path, str(err)))
            else:
                out.append((path, None))
    return out


def read_curve(path: str | Path, kind: str, root: str | Path | None = None) -> pd.DataFrame:
    """Read and validate one curve file; returns SI columns, ``source`` filled in.

    Raises :class:`ExperimentalDataError` naming file, column, row (1-based, header = row 1) and
    value for a missing or unknown column, a non-number, a value out of range or not in the
    allowed set, a per-file constant that varies, or a column that is not strictly monotonic.
    """
    path = Path(path)
    schema = load_schema(kind, root)
    fields = {f["name"]: f for f in schema["fields"]}
    try:
        df = pd.read_csv(path, dtype=str, keep_default_na=False, encoding="utf-8")
    except pd.errors.EmptyDataError:
        raise ExperimentalDataError(f"{path}: empty file; a header row and at least 2 data "
                                    "rows are required") from None
    except UnicodeDecodeError:
        raise ExperimentalDataError(f"{path}: {_not_utf8(path.read_bytes())}; save the file "
                                    "as UTF-8 CSV") from None
    unknown = [c for c in df.columns if c not in fields]
    if unknown:
        raise ExperimentalDataError(
            f"{path}: column {unknown[0]!r} is not in the {kind} schema; allowed: {list(fields)}"
        )
    missing = [n for n, f in fields.items() if f.get("required", True) and n not in df.columns]
    if missing:
        raise ExperimentalDataError(f"{path}: required column {missing[0]!r} is missing")
    if len(df) < 2:
        raise ExperimentalDataError(f"{path}: {len(df)} data rows; at least 2 are required")
    out = {}
    for name in df.columns:
        values = _check_field(path, fields[name], df[name].tolist(), schema["sign_convention"])
        base, _ = split_unit(name)
        out[base] = to_si(name, values) if fields[name]["type"] != "string" else values
    if "source" not in out:
        out["source"] = ["digitised"] * len(df)
    out = pd.DataFrame(out)
    problem = MAGNITUDE_CHECKS.get(kind, lambda df: None)(out)
    if problem:
        raise ExperimentalDataError(f"{path}: {problem}")
    return out


def _not_utf8(raw: bytes) -> str:
    """Where the first non-UTF-8 byte of ``raw`` is (pandas reports it within a chunk)."""
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError as err:
        row = raw[:err.start].count(b"\n") + 1
        return f"row {row} (byte {err.start}, 0x{raw[err.start]:02x}) is not UTF-8"
    return "not UTF-8"


def _impact_magnitudes(df: pd.DataFrame) -> str | None:
    """A 7 g pellet at 3-5 m/s compresses the cord millimetres within milliseconds of first
    contact (Persson 2009): what a unit slip, a flipped sign or another time origin looks like."""
    t_ms, d_mm = 1e3 * df["time"].to_numpy(), 1e3 * df["displacement"].to_numpy()
    if np.mean(d_mm < 0) > 0.5:
        return (f"column 'displacement_mm' is mostly negative ({np.mean(d_mm < 0):.0%} of rows): "
                "sign flipped? (positive is towards the support, into the cord)")
    if d_mm.max() < 0.05:
        return (f"column 'displacement_mm' peaks at {d_mm.max():.3g} mm; an impact deforms the "
                "cord millimetres: given in metres?")
    if t_ms[-1] - t_ms[0] < 0.05:
        return (f"column 'time_ms' spans {t_ms[-1] - t_ms[0]:.3g} ms; an impact lasts "
                "milliseconds: given in seconds?")
    if abs(t_ms[0]) > 1.0:
        return (f"column 'time_ms' starts at {t_ms[0]:.4g} ms; time is measured from first "
                "contact (0 ms): shift it so the trajectory starts there")
    return None


def _indentation_magnitudes(df: pd.DataFrame) -> str | None:
    """The paper's indentation forces (5 mm indenter, to 70%) are a few newtons."""
    if df["force"].max() > 50.0:
        return (f"column 'force_N' peaks at {df['force'].max():.4g} N; indentation forces are a "
                "few N: given in mN?")
    return None


#: per kind, the one-line magnitude problem of a curve that passed its schema (None: plausible)
MAGNITUDE_CHECKS = {"impact": _impact_magnitudes, "indentation": _indentation_magnitudes}


def _check_field(path: Path, field: dict[str, Any], raw: list[str], convention: str) -> list[Any]:
    name = field["name"]
    values: list[Any] = []
    for row, text in enumerate(raw, start=2):
        value = _parse(path, name, row, text, field["type"])
        if "enum" in field and value not in field["enum"]:
            raise ExperimentalDataError(
                f"{path}: column {name!r} row {row}: value {value!r} is not one of {field['enum']}"
            )
        lo, hi = field.get("minimum", -math.inf), field.get("maximum", math.inf)
        if field["type"] != "string" and not lo <= value <= hi:
            raise ExperimentalDataError(
                f"{path}: column {name!r} row {row}: value {value} is outside the allowed range "
                f"[{lo}, {hi}] ({field.get('unit', '')}); sign convention: "
                f"{convention}"
            )
        values.append(value)
    if field.get("constant_per_file") and len(set(values)) > 1:
        row = next(i for i, v in enumerate(values, start=2) if v != values[0])
        raise ExperimentalDataError(
            f"{path}: column {name!r} row {row}: value {values[row - 2]!r} differs from "
            f"{values[0]!r}; this column must be constant within a file (one curve per file)"
        )
    direction = field.get("monotonic")
    if direction:
        steps = np.diff(np.asarray(values, dtype=float))
        bad = np.flatnonzero(steps <= 0 if direction == "increasing" else steps >= 0)
        if bad.size:
            row = int(bad[0]) + 3
            raise ExperimentalDataError(
                f"{path}: column {name!r} row {row}: value {values[row - 2]} does not continue the "
                f"strictly {direction} sequence (previous {values[row - 3]})"
            )
    return values


def _parse(path: Path, name: str, row: int, text: str, kind: str) -> Any:
    if kind == "string":
        return text.strip()
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or (kind == "integer" and value != int(value)):
        raise ExperimentalDataError(
            f"{path}: column {name!r} row {row}: value {text!r} is not a finite {kind}"
        )
    return int(value) if kind == "integer" else value



# --- impact trials -----------------------------------------------------------------------------

#: why an experiment-relative impact number is empty: no digitised trials (none ship)
NEEDS_IMPACT_TRIALS = "needs digitised Persson (2009) trajectories in data/experimental/impact"


def experimental_trials(curves: Sequence[pd.DataFrame]) -> dict[str, list[tuple[np.ndarray,
                                                                                  np.ndarray]]]:
    """Digitised impact trials (``read_curve(.., "impact")`` frames, SI) as (t, d) pairs by
    pellet, from first contact (t >= 0)."""
    out: dict[str, list] = {}
    for df in curves:
        t = df["time"].to_numpy(dtype=float)
        d = df["displacement"].to_numpy(dtype=float)
        out.setdefault(str(df["pellet"].iloc[0]), []).append((t[t >= 0], d[t >= 0]))
    return out


def experimental_max_deformation(curves: Sequence[pd.DataFrame]) -> dict[str, float]:
    """Mean over trials of the maximum displacement, per pellet (``read_curve(.., "impact")``)."""
    out: dict[str, list[float]] = {}
    for df in curves:
        out.setdefault(str(df["pellet"].iloc[0]), []).append(float(df["displacement"].max()))
    return {p: float(np.mean(v)) for p, v in out.items()}
