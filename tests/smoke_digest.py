"""Digest of a results directory, to prove a refactoring changed no result bit for bit.

    python tests/smoke_digest.py record RESULTS_DIR DIGEST.json
    python tests/smoke_digest.py compare RESULTS_DIR DIGEST.json

``record`` writes, for every ``.nc`` and ``.csv`` under RESULTS_DIR (recursively), one SHA-256
per part of the file:

* netCDF (read with xarray, no CF decoding: the stored values): each variable, data variable or
  coordinate, hashed from its dtype, shape, dimensions, raw bytes and attributes; each global
  attribute (name and value); the list of variables and of attributes (their order);
* CSV (read as text, every cell as written): each column's cells; the header (column order) and
  the row count.

What legitimately changes between two commits or two runs of one commit is left out, by name:
:data:`VOLATILE_ATTRS` (global and variable attributes) and :data:`VOLATILE_COLUMNS` (CSV
columns): the source hash, the git commit, thread counts, dates and every wall-clock value.

``compare`` recomputes the digest of RESULTS_DIR and prints every file and part that differs,
is missing or is new; it exits 1 if there is any, 0 (after "no difference") if none.

Not a test module (pytest collects ``test_*.py`` only; ``__test__`` says so as well): a proof
script, run on two scratch copies of the project (before and after a change) that each ran the
same workflow targets.
"""

from __future__ import annotations

import csv
import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

__test__ = False

#: attributes (global or per variable) whose values change between commits or between runs of
#: one commit: provenance (source hash, git commit), the machine (threads), dates, wall clock
VOLATILE_ATTRS = frozenset({
    "source_hash", "git_commit", "commit", "threads", "date", "created", "timestamp", "history",
    "wall_time_s", "total_wall_time_s", "relax_wall_time_s", "ns_per_element_cycle",
    "ns_per_element_update",
})
#: CSV columns of the same kind (the runs table copies a run's wall times, the Richardson table
#: those of its three meshes)
VOLATILE_COLUMNS = VOLATILE_ATTRS | {"wall_time_s1", "wall_time_s2", "wall_time_s3"}
SUFFIXES = (".nc", ".csv")


def _sha(*parts: bytes | str) -> str:
    h = hashlib.sha256()
    for part in parts:
        data = part.encode() if isinstance(part, str) else part
        h.update(len(data).to_bytes(8, "little"))  # unambiguous concatenation
        h.update(data)
    return h.hexdigest()


def _value_text(value: Any) -> str:
    """An attribute value as exact text: type and repr (floats round-trip through repr)."""
    if isinstance(value, np.ndarray):
        return f"ndarray {value.dtype.str} {value.shape} {value.tobytes().hex()}"
    if isinstance(value, np.generic):
        return f"{type(value).__name__} {value.tobytes().hex()}"
    return f"{type(value).__name__} {value!r}"


def _array_bytes(values: np.ndarray) -> bytes:
    if values.dtype.kind in "OUS":  # strings: their text, element by element
        return "\x00".join(str(v) for v in values.ravel()).encode()
    return np.ascontiguousarray(values).tobytes()


def _attrs(attrs: dict[str, Any]) -> str:
    return "\n".join(f"{k}={_value_text(v)}" for k, v in attrs.items() if k not in VOLATILE_ATTRS)


def netcdf_digest(path: Path) -> dict[str, str]:
    out = {}
    with xr.open_dataset(path, engine="h5netcdf", decode_cf=False, mask_and_scale=False,
                         decode_times=False) as ds:
        out["variables"] = _sha(" ".join(map(str, ds.variables)))
        for name, var in ds.variables.items():
            values = var.values
            out[f"var:{name}"] = _sha(values.dtype.str, str(values.shape), " ".join(var.dims),
                                      _array_bytes(values), _attrs(dict(var.attrs)))
        out["attributes"] = _sha(" ".join(k for k in ds.attrs if k not in VOLATILE_ATTRS))
        for k, v in ds.attrs.items():
            if k not in VOLATILE_ATTRS:
                out[f"attr:{k}"] = _sha(_value_text(v))
    return out


def csv_digest(path: Path) -> dict[str, str]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {"empty": _sha("")}
    header, body = rows[0], rows[1:]
    keep = [i for i, c in enumerate(header) if c not in VOLATILE_COLUMNS]
    out = {"header": _sha("\x00".join(header[i] for i in keep)), "rows": _sha(str(len(body)))}
    for i in keep:
        out[f"col:{header[i]}"] = _sha("\x00".join(r[i] if i < len(r) else "\x01" for r in body))
    return out


def digest(results: Path) -> dict[str, dict[str, str]]:
    files = sorted(p for p in results.rglob("*") if p.is_file() and p.suffix in SUFFIXES)
    return {p.relative_to(results).as_posix(): (netcdf_digest(p) if p.suffix == ".nc"
                                                else csv_digest(p)) for p in files}


def compare(now: dict[str, dict[str, str]], then: dict[str, dict[str, str]]) -> list[str]:
    """Every difference, one line each (empty: none)."""
    lines = []
    for f in sorted(set(now) | set(then)):
        if f not in now:
            lines.append(f"{f}: missing (in the recorded digest only)")
            continue
        if f not in then:
            lines.append(f"{f}: new (not in the recorded digest)")
            continue
        for part in sorted(set(now[f]) | set(then[f])):
            a, b = now[f].get(part), then[f].get(part)
            if a != b:
                what = "missing" if a is None else "new" if b is None else "differs"
                lines.append(f"{f}: {part} {what}")
    return lines


def main(argv: list[str]) -> int:
    if len(argv) != 3 or argv[0] not in ("record", "compare"):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    command, results, path = argv[0], Path(argv[1]), Path(argv[2])
    if not results.is_dir():
        print(f"{results}: not a directory", file=sys.stderr)
        return 2
    now = digest(results)
    if command == "record":
        path.write_text(json.dumps(now, indent=1, sort_keys=True) + "\n")
        print(f"recorded {len(now)} files, {sum(map(len, now.values()))} parts: {path}")
        return 0
    lines = compare(now, json.loads(path.read_text()))
    for line in lines:
        print(line)
    print(f"compared {len(now)} files, {sum(map(len, now.values()))} parts: "
          + (f"{len(lines)} difference(s)" if lines else "no difference"))
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
