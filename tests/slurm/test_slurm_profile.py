"""The SLURM profile against a real scheduler: the smoke workflow, every job submitted with sbatch.

Marked ``slurm`` and deselected from the plain ``pytest`` run; ``tests/slurm/run.sh`` starts a
single-node SLURM (``tests/slurm/start_slurm.sh``) and runs this module (~50 min on 2 busy
cores: 109 sbatch jobs; docs/cluster.md). It skips only where there is no scheduler (no
``sinfo``). ``SMOKE_DIR``, if it names a completed local smoke run, adds a bit-for-bit
comparison of the two runs' results (``tests/smoke_digest.py``); ``CORDSIM_SLURM_DIR`` (a
directory that does not exist yet) keeps the run there instead of in a temporary one.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slurm

ROOT = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
#: the smoke run's final targets: the report and every table it embeds
KEY_OUTPUTS = ("results/report.html", "results/tables/reproduction.csv",
               "results/tables/impact_runs.csv", "results/tables/table1.csv")
SUBMITTED = re.compile(r"Job (\d+) has been submitted with SLURM jobid (\d+) \(log: (.+)\)\.")


def _sinfo(fmt: str) -> list[str]:
    out = subprocess.run(["sinfo", "-h", "-o", fmt], check=True, capture_output=True, text=True)
    return out.stdout.split()


@pytest.fixture(scope="module")
def slurm_run(tmp_path_factory):
    """The smoke workflow run through config/profiles/slurm: (run directory, its output)."""
    if shutil.which("sinfo") is None:
        pytest.skip("no SLURM scheduler here (sinfo not found); tests/slurm/start_slurm.sh "
                    "starts a single-node one")
    partition = next(p.rstrip("*") for p in _sinfo("%P") if p.endswith("*"))
    cpus = min(int(c.rstrip("+")) for c in _sinfo("%c"))  # CPUs of the smallest node
    work = Path(os.environ.get("CORDSIM_SLURM_DIR") or tmp_path_factory.mktemp("slurm")).resolve()
    work.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "workflow", "config", "data"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, work / name)
    cmd = [str(SNAKEMAKE), "--profile", "config/profiles/slurm",
           "--configfile", "config/smoke.yaml", "-j", "2",
           # the option replaces the profile's default-resources: repeat its mem_mb and runtime
           "--default-resources", "mem_mb=4000", "runtime=30",
           f"slurm_partition={partition}", "slurm_account=smoke",
           # the profile asks 4 threads of a simulation; a job may not ask more than a node has
           "--max-threads", str(cpus),
           # no accounting database on a test cluster: squeue answers for finished jobs
           "--slurm-status-command", "squeue",
           "--slurm-init-seconds-before-status-checks", "5",
           "--slurm-keep-successful-logs"]
    with open(work / "snakemake.log", "w") as log:
        proc = subprocess.run(cmd, cwd=work, stdout=log, stderr=subprocess.STDOUT,
                              timeout=3 * 3600)
    output = (work / "snakemake.log").read_text()
    assert proc.returncode == 0, f"snakemake failed in {work}:\n{output[-6000:]}"
    return work, output


def test_smoke_outputs_exist(slurm_run):
    work, _ = slurm_run
    missing = [p for p in KEY_OUTPUTS if not (work / p).is_file()]
    assert not missing, f"missing in {work}: {missing}"


def test_every_job_went_through_slurm(slurm_run):
    """One sbatch submission per planned job (the target rule `all` runs in place), one SLURM
    log each, and the scheduler reports every one of them COMPLETED."""
    work, output = slurm_run
    planned = re.search(r"^total\s+(\d+)$", output, re.MULTILINE)
    assert planned, "no job table in the snakemake output"
    submissions = SUBMITTED.findall(output)
    assert len({job for job, _, _ in submissions}) == int(planned.group(1)) - 1
    for _, slurm_id, log in submissions:
        assert Path(log).is_file() and Path(log).name == f"{slurm_id}.log"
        assert Path(log).is_relative_to(work / ".snakemake" / "slurm_logs")
    run_id = re.search(r"SLURM run ID: (\S+)", output).group(1)
    states = subprocess.run(["squeue", "--states=all", "--noheader", "--format=%i|%T",
                             "--name", run_id], check=True, capture_output=True, text=True)
    state_of = dict(line.split("|") for line in states.stdout.split())
    last = {job: slurm_id for job, slurm_id, _ in submissions}  # a retried job: its last try
    assert {state_of.get(slurm_id) for slurm_id in last.values()} == {"COMPLETED"}


def test_results_equal_a_local_smoke_run(slurm_run, tmp_path):
    """Bit for bit, except wall clock, thread counts and provenance (tests/smoke_digest.py)."""
    local = Path(os.environ.get("SMOKE_DIR", "")).resolve()
    if not os.environ.get("SMOKE_DIR") or not (local / "results" / "report.html").is_file():
        pytest.skip("SMOKE_DIR names no completed local smoke run to compare with")
    work, _ = slurm_run
    digest = ROOT / "tests" / "smoke_digest.py"
    subprocess.run([sys.executable, digest, "record", local / "results", tmp_path / "local.json"],
                   check=True, capture_output=True)
    cmp = subprocess.run([sys.executable, digest, "compare", work / "results",
                          tmp_path / "local.json"], capture_output=True, text=True)
    assert cmp.returncode == 0 and cmp.stdout.rstrip().endswith("no difference"), \
        cmp.stdout[-4000:] + cmp.stderr
