"""The numbers the reproduced paper states, loaded from ``data/paper/``.

Five tables ship with the repository: Table 1 (``materials.csv``), the Fig. 11 velocity table
(``velocities.csv``), every quantitative result with the sentence it is quoted from
(``reported.csv``), what the paper leaves out with the reason for the value chosen
(``assumptions.csv``) and how close the project must come to each reported number
(``tolerances.csv``). This module reads them, checks their columns and units, and converts values
to SI once, so every comparison in the project uses the same paper numbers.

>>> table1("cord")["mu"]
209.0
"""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd

#: table name -> required columns, in file order
COLUMNS: dict[str, tuple[str, ...]] = {
    "materials": ("part", "model", "parameter", "value", "unit", "reference"),
    "velocities": ("pellet", "min_m_s", "average_m_s", "max_m_s"),
    "reported": ("quantity", "case", "value", "unit", "sentence"),
    "assumptions": ("quantity", "value", "unit", "reason", "source"),
    "tolerances": ("quantity", "case", "tolerance", "unit", "comparison", "reason"),
}

#: unit as written in the tables -> factor to SI ("%" becomes a fraction; "1" and "count" are pure)
UNIT_TO_SI: dict[str, float] = {
    "Pa": 1.0,
    "kPa": 1e3,
    "MPa": 1e6,
    "1": 1.0,
    "count": 1.0,
    "%": 1e-2,
    "ms": 1e-3,
    "1/s": 1.0,
    "Hz": 1.0,
    "kg/m^3": 1.0,
}


class PaperDataError(ValueError):
    """A ``data/paper`` table is malformed (missing column, unknown unit, bad value)."""


def paper_dir() -> Path:
    """The repository's ``data/paper`` folder (the package is installed from ``src/``)."""
    return Path(__file__).resolve().parents[3] / "data" / "paper"


def load_table(name: str, directory: str | Path | None = None) -> pd.DataFrame:
    """Read one table by name (``materials``, ``velocities``, ``reported``, ``assumptions``).

    Checks that the columns are exactly those of :data:`COLUMNS` and, for tables with a ``unit``
    column and numeric values, adds ``value_si``.
    """
    if name not in COLUMNS:
        raise PaperDataError(f"table {name!r} is unknown; allowed: {sorted(COLUMNS)}")
    path = Path(directory or paper_dir()) / f"{name}.csv"
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    if tuple(df.columns) != COLUMNS[name]:
        raise PaperDataError(
            f"{path}: columns {list(df.columns)} differ from the required {list(COLUMNS[name])}"
        )
    if name in ("materials", "reported"):
        df["value_si"] = [
            _to_si(path, row, value, unit)
            for row, (value, unit) in enumerate(zip(df["value"], df["unit"]), start=2)
        ]
    if name == "velocities":
        for col in COLUMNS[name][1:]:
            df[col] = [_number(path, row, col, v) for row, v in enumerate(df[col], start=2)]
    return df


def table1(part: str, directory: str | Path | None = None) -> dict[str, float]:
    """Table 1 parameters of ``part`` (``cord``, ``pia``, ``pia_linear``) in SI, by name."""
    df = load_table("materials", directory)
    rows = df[df["part"] == part]
    if rows.empty:
        raise PaperDataError(
            f"part {part!r} is not in Table 1; allowed: {sorted(df['part'].unique())}"
        )
    return dict(zip(rows["parameter"], rows["value_si"].astype(float)))


def _reported_row(quantity: str, case: str, unit: str | None,
                  directory: str | Path | None) -> pd.Series:
    df = load_table("reported", directory)
    rows = df[(df["quantity"] == quantity) & (df["case"] == case)]
    if unit is not None:
        rows = rows[rows["unit"] == unit]
    if len(rows) != 1:
        raise PaperDataError(
            f"reported quantity {quantity!r}, case {case!r}, unit {unit!r} matches {len(rows)} "
            "rows; exactly one is required"
        )
    return rows.iloc[0]


def reported_value(quantity: str, case: str, unit: str | None = None,
                   directory: str | Path | None = None) -> float:
    """One reported number in SI (``%`` as a fraction); ``unit`` picks among rows that differ
    only in unit (the unloading shortfall is reported both in % and in ms)."""
    return float(_reported_row(quantity, case, unit, directory)["value_si"])


def reported_as_printed(quantity: str, case: str, unit: str | None = None,
                        directory: str | Path | None = None) -> float:
    """One reported number as the paper prints it, in its own unit (27.4 for 27.4%, 5.2 for
    5.2 ms): the reproduction table's ``paper`` column."""
    return float(_reported_row(quantity, case, unit, directory)["value"])


def normalise_text(text: str) -> str:
    """Collapse whitespace and drop markdown emphasis so quotes survive the text's line breaks."""
    return re.sub(r"\s+", " ", text.replace("*", "")).strip()


def value_in_sentence(value: str, sentence: str) -> bool:
    """True when the number ``value`` is written in ``sentence`` (also with thousands commas)."""
    number = float(value)
    candidates = {value}
    if number == int(number) and abs(number) >= 1000:
        candidates.add(f"{int(number):,}")
    pattern = "|".join(re.escape(c) for c in candidates)
    return re.search(rf"(?<![\d.])({pattern})(?![\d])", sentence) is not None


def _to_si(path: Path, row: int, value: str, unit: str) -> float:
    if unit not in UNIT_TO_SI:
        raise PaperDataError(
            f"{path}: row {row}: unit {unit!r} is unknown; allowed: {sorted(UNIT_TO_SI)}"
        )
    return _number(path, row, "value", value) * UNIT_TO_SI[unit]


def _number(path: Path, row: int, column: str, value: str) -> float:
    try:
        return float(value)
    except ValueError:
        raise PaperDataError(
            f"{path}: row {row}: column {column!r} value {value!r} is not a number") from None
