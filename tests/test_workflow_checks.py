"""The checks the workflow runs as the Snakefile is read (cordsim.config.workflow.check_start):
a bad configuration or command line stops `snakemake -n` before the DAG, with one line that names
it."""

import re
import shutil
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
    """The schema check and the cross-field rules (cordsim.config.rules) both run: no DAG."""
    (tmp_path / "bad.yaml").write_text(overlay + "\n")
    rc, text = dry_run("--configfile", str(tmp_path / "bad.yaml"))
    assert rc != 0 and expected in text and "Building DAG" not in text


def test_zero_threads_for_a_rule_stops_before_any_job():
    """Not a Numba error inside the first impact job."""
    rc, text = dry_run("--set-threads", "impact_run=0")
    assert rc != 0 and "--set-threads impact_run=0: a rule needs threads >= 1" in text
    assert "Building DAG" not in text


def test_yaml_syntax_error_in_the_default_configuration_names_file_and_line(tmp_path):
    """config/config.yaml broken in a copy of the workflow: one line with the file, the line
    and column of the error, before the DAG (Snakemake's own message names neither)."""
    for name in ("Snakefile", "workflow", "config", "data"):
        copy = shutil.copytree if (ROOT / name).is_dir() else shutil.copy
        copy(ROOT / name, tmp_path / name)
    cfg = tmp_path / "config" / "config.yaml"
    text = cfg.read_text()
    cfg.write_text(text.replace(text[text.index("  cord:"):text.index("\n", text.index(
        "  cord:"))], "  cord: [", 1))
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n"], cwd=tmp_path,
                         capture_output=True, text=True)
    text = out.stdout + out.stderr
    assert out.returncode != 0 and "Building DAG" not in text
    # where the parser stops: two lines on, the first key that cannot follow in the list
    line = cfg.read_text().splitlines().index("  cord: [") + 1 + 2
    assert re.search(rf"config/config\.yaml: YAML syntax error at line {line}, column \d+: "
                     r"expected ',' or '\]'", text), text
