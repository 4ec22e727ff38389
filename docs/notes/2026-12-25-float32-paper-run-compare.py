"""Compare the ``project`` column of reproduction tables, row by row (the float32 paper run's
table first, then ``name=path`` references; a reference may hold only some of the rows).

    python docs/notes/2026-12-25-float32-paper-run-compare.py NEW.csv f64=OLD.csv [...]
"""

import sys

import pandas as pd

KEY = ["quantity", "case"]


def compare(new: pd.DataFrame, refs: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """``new``'s values beside each reference's and their differences, rows with a value."""
    out = new[KEY + ["project"]].rename(columns={"project": "new"})
    for name, ref in refs.items():
        out = out.merge(ref[KEY + ["project"]].rename(columns={"project": name}), on=KEY,
                        how="left")
        out[f"new - {name}"] = out["new"] - out[name]
    return out.dropna(subset=["new"])


if __name__ == "__main__":
    references = {name: pd.read_csv(path) for name, path in (a.split("=", 1) for a in sys.argv[2:])}
    table = compare(pd.read_csv(sys.argv[1]), references)
    print(table.to_string(index=False, float_format=lambda v: f"{v:.4f}"))
