"""The checks the workflow runs as the Snakefile is read (workflow/rules/common.smk): a bad
configuration or command line stops `snakemake -n` before the DAG, with one line that names it."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def dry_run(*args):
    """`snakemake -n` in the repository with ``args``: (return code, stdout + stderr)."""
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", *args], cwd=ROOT,
                         capture_output=True, text=True)
    return out.returncode, out.stdout + out.stderr


@pytest.mark.parametrize("overlay, expected", [
    ("impact: {velocity_m_s: .nan}",
     "impact.velocity_m_s = nan: must be a finite number > 0 and < 100"),
    ("gap: {enabled: true, cases: {impact_pellets: [I, II]},"
     " diagnosis: {calibration: [impact_III]}}",
     "gap.diagnosis.calibration[0] = 'impact_III': not a case gap.cases runs"),
])
def test_dry_run_stops_before_any_job(tmp_path, overlay, expected):
    """The schema check and the cross-field rules (cordsim.config_rules) both run: no DAG."""
    (tmp_path / "bad.yaml").write_text(overlay + "\n")
    rc, text = dry_run("--configfile", str(tmp_path / "bad.yaml"))
    assert rc != 0 and expected in text and "Building DAG" not in text


def test_zero_threads_for_a_rule_stops_before_any_job():
    """Not a Numba error inside the first impact job."""
    rc, text = dry_run("--set-threads", "impact_run=0")
    assert rc != 0 and "--set-threads impact_run=0: a rule needs threads >= 1" in text
    assert "Building DAG" not in text
