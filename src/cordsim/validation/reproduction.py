"""The reproduction table: every number the paper reports beside the project's value.

Each stage writes its own rows (``results/tables/reproduction/<stage>.csv``) with :func:`row`;
the report stage concatenates them with :func:`combine` into ``results/tables/reproduction.csv``
and :func:`complete` adds a row, saying why it is empty, for every reported number no stage wrote;
:func:`judge` adds each row's ``tolerance`` (in the row's unit, from ``data/paper/tolerances.csv``)
and whether the project's value is ``within`` it. ``rel_diff`` and ``within`` are always computed
here, never typed in.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path

import pandas as pd

COLUMNS = ["quantity", "case", "paper", "project", "unit", "rel_diff", "note"]
#: the combined table's columns: :data:`COLUMNS` and the verdict :func:`judge` adds
JUDGED_COLUMNS = [*COLUMNS[:6], "tolerance", "within", "note"]
#: how a tolerance reads (``comparison`` column of data/paper/tolerances.csv)
COMPARISONS = ("abs", "rel", "at_most")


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
    ``cordsim.data.paper.load_table("reported")``) that no stage wrote: the paper's value as
    printed, no project value, and why (a number the paper quotes from the literature or the
    experiment, or one no stage computes in this configuration: a pellet or rate it does not
    run)."""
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


def judge(df: pd.DataFrame, tolerances: pd.DataFrame) -> pd.DataFrame:
    """``df`` with :data:`JUDGED_COLUMNS`: each row's ``tolerance`` in its own unit and ``within``
    (``true`` / ``false``; empty without a project value or a tolerance).

    ``tolerances`` (``cordsim.data.paper.load_table("tolerances")``) holds one rule per quantity and
    case (``*``: every case; an exact case wins) with a ``comparison``: ``abs`` -- within when
    |project - paper| <= tolerance; ``rel`` -- the tolerance is a fraction of |paper|; ``at_most``
    -- the paper states a bound, within when project <= paper + tolerance. A rule's unit must be
    the row's (``1`` for ``rel``)."""
    rules: dict[tuple[str, str], tuple] = {}
    for r in tolerances.itertuples():
        if r.comparison not in COMPARISONS:
            raise ValueError(f"tolerances: {r.quantity}, {r.case}: comparison = "
                             f"{r.comparison!r}; allowed: {', '.join(COMPARISONS)}")
        rules[(r.quantity, r.case)] = (float(r.tolerance), r.unit, r.comparison)
    tol_col, within_col = [], []
    for r in df.itertuples():
        rule = rules.get((r.quantity, r.case)) or rules.get((r.quantity, "*"))
        tol = math.nan
        if rule is not None:
            value, unit, comparison = rule
            if comparison == "rel":
                tol = value * abs(r.paper)
            elif unit != r.unit:
                raise ValueError(f"tolerances: {r.quantity}: unit {unit!r} differs from the "
                                 f"table's {r.unit!r}")
            else:
                tol = value
        tol_col.append(tol)
        if math.isnan(tol) or not math.isfinite(r.project):
            within_col.append("")
        elif rule[2] == "at_most":
            within_col.append(str(bool(r.project <= r.paper + tol)).lower())
        else:
            within_col.append(str(bool(abs(r.project - r.paper) <= tol)).lower())
    out = df.assign(tolerance=tol_col, within=within_col)
    return out[JUDGED_COLUMNS]
