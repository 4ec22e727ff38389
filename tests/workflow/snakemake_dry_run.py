"""Run `snakemake -n` in a completed smoke run and read which jobs it would run."""

import subprocess
from collections.abc import Mapping
from pathlib import Path


def dry_run(smoke_dir: Path, *overlays: Path, env: Mapping[str, str] | None = None
            ) -> dict[str, int]:
    """Jobs (rule -> count) that `snakemake -n` would run with the given config overlays (and
    environment ``env``, default this process's)."""
    cmd = ["snakemake", "-n", "--configfiles", "config/smoke.yaml"]
    cmd += [str(p) for p in overlays]
    out = subprocess.run(cmd, cwd=smoke_dir, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        raise AssertionError(f"snakemake -n failed:\n{out.stdout}\n{out.stderr}")
    return parse_job_stats(out.stdout + out.stderr)


def parse_job_stats(text: str) -> dict[str, int]:
    """Parse Snakemake's 'Job stats:' table; an up-to-date workflow gives {}."""
    lines = text.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == "Job stats:")
    except StopIteration:
        return {}
    jobs = {}
    for line in lines[start + 3 :]:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit() or parts[0] == "total":
            break
        jobs[parts[0]] = int(parts[1])
    return jobs
