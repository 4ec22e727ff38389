"""What a workflow run cost, from its own records: the Snakemake benchmark TSV each job writes.

:func:`stage_costs` sums the jobs' wall and CPU time per stage (the report's "Cost of each
stage"); :func:`run_record` adds when the run started and finished and how busy it kept the
cores, the record ``results/bench/paper_run.json`` keeps. A job's end is its benchmark file's
modification time (Snakemake writes the file as the job finishes) and its start that end less
its wall time ``s``, so the record holds for the tree the run wrote, not for a copy that did not
keep the files' times (``cp -p``, ``rsync -t`` keep them).
"""

from __future__ import annotations

import datetime
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

#: the benchmark TSV columns the cost table needs (Snakemake writes more)
BENCHMARK_COLUMNS = ("s", "max_rss", "cpu_time")


def read_benchmark(path: str | Path) -> dict[str, float]:
    """One job's cost from its Snakemake benchmark TSV: wall time ``s`` and ``cpu_time`` (mean
    over the repeats, one row each) and peak ``max_rss`` (MB). Snakemake writes ``-`` where it
    could not measure; that becomes NaN."""
    df = pd.read_csv(path, sep="\t", na_values=["-", "NA"])
    missing = [c for c in BENCHMARK_COLUMNS if c not in df.columns]
    if missing or df.empty:
        raise ValueError(f"{path}: benchmark columns {missing or 'rows'} missing; expected a "
                         f"Snakemake benchmark TSV with columns {list(BENCHMARK_COLUMNS)}")
    return {"wall_s": float(df["s"].mean()), "cpu_s": float(df["cpu_time"].mean()),
            "max_rss_mb": float(df["max_rss"].max())}


def job_costs(benchmark_root: str | Path, stage_of: Mapping[str, str] | None = None,
              exclude: Sequence[str] = ()) -> pd.DataFrame:
    """One row per ``<root>/<stage>/**/*.tsv`` but the paths in ``exclude`` (relative to the
    root): ``path`` (relative), ``stage`` (the first path component, or ``stage_of[path]`` for a
    job one stage runs for another: the studies' impact runs, benchmarked under ``impact/``),
    the job's costs (:func:`read_benchmark`) and ``end``, the file's modification time (s since
    the epoch)."""
    root = Path(benchmark_root)
    stage_of = dict(stage_of or {})
    rows = []
    for path in sorted(root.glob("**/*.tsv")):
        rel = path.relative_to(root)
        if len(rel.parts) < 2:
            raise ValueError(f"{path}: benchmark outside a stage folder; expected "
                             f"{root}/<stage>/.../<job>.tsv")
        if rel.as_posix() in exclude:
            continue
        rows.append({"path": rel.as_posix(), "stage": stage_of.get(rel.as_posix(), rel.parts[0]),
                     **read_benchmark(path), "end": path.stat().st_mtime})
    return pd.DataFrame(rows, columns=["path", "stage", "wall_s", "cpu_s", "max_rss_mb", "end"])


def stage_costs(benchmark_root: str | Path, stage_of: Mapping[str, str] | None = None
                ) -> pd.DataFrame:
    """Cost per stage (:func:`job_costs`): number of jobs, summed wall and CPU time (the
    serial-equivalent cost; parallel jobs overlap in elapsed time) and the largest peak
    memory."""
    df = job_costs(benchmark_root, stage_of)
    columns = ["stage", "n_jobs", "wall_s", "cpu_s", "max_rss_mb"]
    if df.empty:
        return pd.DataFrame(columns=columns)
    out = df.groupby("stage", sort=True).agg(
        n_jobs=("wall_s", "size"), wall_s=("wall_s", "sum"),
        cpu_s=("cpu_s", lambda s: s.sum(min_count=1)), max_rss_mb=("max_rss_mb", "max"))
    return out.reset_index()[columns]


def _number(x: float, digits: int) -> float | None:
    """``x`` rounded, or None where it was not measured (NaN)."""
    return None if math.isnan(x) else round(x, digits)


def _iso(epoch_s: float) -> str:
    return datetime.datetime.fromtimestamp(epoch_s, datetime.timezone.utc).isoformat(
        timespec="seconds")


def run_record(benchmark_root: str | Path, *, commit: str | None, machine: str, cores: int,
               config_files: Sequence[str], stage_of: Mapping[str, str] | None = None,
               exclude: Sequence[str] = ()) -> dict[str, Any]:
    """The run's record (``results/bench/paper_run.json``): ``commit``, ``machine``, ``cores``
    (the machine's CPUs), ``config_files``, ``started`` and ``finished`` (UTC, the first job's
    start and the last job's end), ``elapsed_s`` between them, ``jobs``, per stage ``jobs``,
    ``wall_s`` and ``cpu_s``, and ``load``: ``busy``, the jobs' CPU time over elapsed time x
    cores (1: the cores never idled for want of a job; a run resumed after a pause reads low),
    and ``loadavg``, the machine's 1, 5 and 15-minute load averages as the record is written
    (the system's, other work included). ``exclude``: benchmark paths left out (the writing
    job's own, from an earlier run)."""
    df = job_costs(benchmark_root, stage_of, exclude)
    if df.empty:
        raise ValueError(f"{benchmark_root}: no benchmark TSVs; a run record needs the jobs' "
                         "Snakemake benchmark files")
    started = float((df["end"] - df["wall_s"]).min())
    finished = float(df["end"].max())
    elapsed = finished - started
    cpu = float(df["cpu_s"].sum(min_count=1))
    stages = {stage: {"jobs": int(len(g)), "wall_s": _number(float(g["wall_s"].sum()), 2),
                      "cpu_s": _number(float(g["cpu_s"].sum(min_count=1)), 2)}
              for stage, g in df.groupby("stage", sort=True)}
    return {"commit": commit, "machine": machine, "cores": int(cores),
            "config_files": list(config_files), "started": _iso(started),
            "finished": _iso(finished), "elapsed_s": round(elapsed, 2), "jobs": int(len(df)),
            "stages": stages,
            "load": {"busy": _number(cpu / (elapsed * cores), 3) if elapsed > 0 else None,
                     "loadavg": [round(x, 2) for x in os.getloadavg()]}}
