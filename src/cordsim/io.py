"""Atomic output writers shared by the workflow scripts and the CLI.

Every result file is written to a temporary sibling and renamed into place, so an interrupted or
failed job never leaves a file that looks complete (Snakemake would otherwise treat it as done).

netCDF results follow the CF conventions (:data:`CONVENTIONS`): a ``Conventions`` and a
``source`` global attribute (:data:`SOURCES`), ``long_name`` on every variable and ``units`` on
every numeric one (a string label such as a part name has no unit). Numeric attributes stay
numbers. netCDF and CF have no boolean type, and CF writes flags as integers, so a boolean
attribute is stored as an ``int8`` 0 / 1 and named in the ``boolean_attributes`` global
attribute; :func:`read_netcdf` turns those back into ``bool``, so ``if ds.attrs[...]`` reads as
it was written (a JSON string ``'false'`` would be truthy). Mappings, sequences and ``None`` are
stored as JSON strings.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _umask()


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` only on success."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~_UMASK)  # mkstemp makes 0600; results are for others too
        os.replace(tmp_path, target)
    finally:
        tmp_path.unlink(missing_ok=True)


def listed(directory: str | os.PathLike, pattern: str) -> list[Path]:
    """The files of ``directory`` matching ``pattern``, sorted, without hidden ones: the
    ``.<name>.XXXX<suffix>`` an :func:`atomic_path` write killed before its rename leaves (and
    editors' and the OS's dot files) are never results."""
    return sorted(p for p in Path(directory).glob(pattern) if not p.name.startswith("."))


CONVENTIONS = "CF-1.10"
#: what a dataset's ``source`` attribute may say: a cordsim simulation; one built on virtual
#: (generated, not measured) data; a simulation of the smoke configuration (coarse and short,
#: not a study result, whatever its data)
SOURCES = ("simulated", "virtual", "smoke")
#: the global attribute naming the attributes stored as int8 0 / 1 booleans
BOOLEANS = "boolean_attributes"

log = logging.getLogger(__name__)


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike, source: str = "simulated") -> None:
    """Write ``ds`` as CF netCDF-4 (h5netcdf engine) atomically, its ``source`` one of
    :data:`SOURCES` (the module doc says how attributes are stored)."""
    if source not in SOURCES:
        raise ValueError(f"write_netcdf: source = {source!r}; allowed: {', '.join(SOURCES)}")
    ds = ds.copy()
    booleans = sorted(k for k, v in ds.attrs.items() if isinstance(v, (bool, np.bool_)))
    ds.attrs = {**{k: _attr_value(v) for k, v in ds.attrs.items()},
                "Conventions": CONVENTIONS, "source": source, BOOLEANS: " ".join(booleans)}
    no_units = []
    for name, var in ds.variables.items():
        var.attrs.setdefault("long_name", str(name).replace("_", " "))
        if var.dtype.kind in "iufc" and "units" not in var.attrs:
            no_units.append(name)
    if no_units:  # a producer's omission: named, not invented
        log.warning("%s: variables without units: %s", path, ", ".join(map(str, no_units)))
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")


def read_netcdf(path: str | os.PathLike) -> xr.Dataset:
    """Load a dataset written by :func:`write_netcdf` fully into memory (the file is closed),
    its boolean attributes as ``bool``. An unreadable file (truncated, not netCDF) is an
    :class:`OSError` that names it."""
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
    except (OSError, ValueError) as err:  # h5py's messages name no file
        raise OSError(f"{path}: not a readable netCDF file ({err}); a run interrupted while "
                      "copying it? Delete it and rerun the job that writes it") from err
    for name in str(ds.attrs.get(BOOLEANS, "")).split():
        ds.attrs[name] = bool(ds.attrs[name])
    return ds


def write_csv(df: pd.DataFrame, path: str | os.PathLike) -> None:
    """Write ``df`` as CSV (no index) atomically."""
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False)


def write_json(obj: Any, path: str | os.PathLike) -> None:
    """Write ``obj`` as indented JSON atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=True, default=_json_default) + "\n")


def save_figure(fig, path: str | os.PathLike, formats: tuple[str, ...] = ("png", "pdf")) -> None:
    """Save a matplotlib figure as ``<stem>.png`` and ``<stem>.pdf`` atomically.

    ``path`` may carry any of the suffixes or none; the stem is what counts.
    """
    stem = Path(path).with_suffix("")
    for fmt in formats:
        with atomic_path(stem.with_suffix(f".{fmt}")) as tmp:
            fig.savefig(tmp, format=fmt, dpi=200, bbox_inches="tight")


def script_logging(log_path: str | os.PathLike | None) -> logging.Logger:
    """Send the ``cordsim`` logger (and uncaught exceptions) of a workflow script to its log file."""
    logger = logging.getLogger("cordsim")
    logger.setLevel(logging.INFO)
    if log_path is not None:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handler = logging.FileHandler(log_path, mode="w")
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
        logger.addHandler(handler)

        def _log_uncaught(exc_type, exc, tb):
            logger.error("uncaught exception", exc_info=(exc_type, exc, tb))
            sys.__excepthook__(exc_type, exc, tb)

        sys.excepthook = _log_uncaught
    return logger


def _attr_value(value: Any) -> Any:
    if isinstance(value, (bool, np.bool_)):
        return np.int8(value)
    if isinstance(value, (dict, list, tuple)) or value is None:
        return json.dumps(value, default=_json_default)
    return value


def _json_default(obj: Any) -> Any:
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")
