"""The reproduction table: every number the paper reports beside the project's value.

Each stage writes its own rows (``results/tables/reproduction/<stage>.csv``) with :func:`row`;
the report stage concatenates them with :func:`combine` into ``results/tables/reproduction.csv``
and :func:`complete` adds a row, saying why it is empty, for every reported number no stage wrote.
``rel_diff`` is always computed here, never typed in.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path

import pandas as pd

COLUMNS = ["quantity", "case", "paper", "project", "unit", "rel_diff", "note"]


def row(quantity: str, case: str, paper: float, project: float, unit: str, note: str = "") -> dict:
    """One table row; ``rel_diff = (project - paper) / |paper|`` (NaN when either is missing)."""
    if paper is None or project is None or not math.isfinite(paper) or not math.isfinite(project):
        rel = math.nan
    elif paper == 0:
        rel = math.nan
    else:
        rel = (project - paper) / abs(paper)
    return {"quantity": quantity, "case": case, "paper": paper, "project": project, "unit": unit,
            "rel_diff": rel, "note": note}


def table(rows: Iterable[dict]) -> pd.DataFrame:
    """Rows as a DataFrame with exactly :data:`COLUMNS`, in that order."""
    df = pd.DataFrame(list(rows), columns=COLUMNS)
    return df


def combine(paths: Iterable[str | Path]) -> pd.DataFrame:
    """Concatenate stage tables, checking each has exactly :data:`COLUMNS`."""
    frames = []
    for path in paths:
        df = pd.read_csv(path, keep_default_na=False, na_values=[""])
        if list(df.columns) != COLUMNS:
            raise ValueError(f"{path}: columns {list(df.columns)}; expected {COLUMNS}")
        frames.append(df)
    if not frames:
        return table([])
    return pd.concat(frames, ignore_index=True)


#: reported quantities that the paper quotes from other work: no model output can reproduce them
QUOTED_PREFIXES = ("literature_", "experimental_")


def complete(df: pd.DataFrame, reported: pd.DataFrame) -> pd.DataFrame:
    """``df`` plus one row per (quantity, case, unit) of ``reported`` (data/paper/reported.csv,
    ``cordsim.paper.load_table("reported")``) that no stage wrote: the paper's value as printed,
    no project value, and why (a number the paper quotes from the literature or the experiment,
    or one no stage computes in this configuration: a pellet or rate it does not run)."""
    have = set(zip(df["quantity"], df["case"], df["unit"]))
    rows = []
    for r in reported.itertuples():
        if (r.quantity, r.case, r.unit) in have:
            continue
        why = ("quoted by the paper from the literature or the experiment, not a model result"
               if r.quantity.startswith(QUOTED_PREFIXES)
               else "not computed by any stage in this configuration")
        rows.append(row(r.quantity, r.case, float(r.value), math.nan, r.unit, why))
    return pd.concat([df, table(rows)], ignore_index=True) if rows else df
