"""The named targets of a shipped library, run on the smoke run's library: the copy
gap_library_artifact writes is current for the configuration that made it, and
gap_library_reverify checks it against the sample and records the check."""

import subprocess

import pytest

from cordsim.gap import shipped
from cordsim.gap.pipeline import load_config

pytestmark = pytest.mark.workflow


def test_artifact_target_writes_a_current_stamped_copy(smoke_dir):
    out = subprocess.run(["snakemake", "-j1", "--configfile", "config/smoke.yaml", "--",
                          "gap_library_artifact"], cwd=smoke_dir, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    artifact = smoke_dir / "data" / "gap_library" / "smoke"
    manifest = shipped.read_manifest(artifact)
    assert manifest["configuration"] == ["config/config.yaml", "config/smoke.yaml"]
    assert len(manifest["runs"]) == len(list((smoke_dir / "results/gap/library").glob("*.nc")))
    cfg = load_config([smoke_dir / f for f in manifest["configuration"]])
    assert shipped.problems(artifact, cfg) == []


def test_reverify_target_checks_the_sample_and_records_it(smoke_dir):
    """Run after the artifact test: the smoke library's sample exists and is this code's, so
    the check finds every trajectory the same and records it."""
    out = subprocess.run(["snakemake", "-j1", "--configfile", "config/smoke.yaml", "--",
                          "gap_library_reverify"], cwd=smoke_dir, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    artifact = smoke_dir / "data" / "gap_library" / "smoke"
    manifest = shipped.read_manifest(artifact)
    assert manifest["verified"][-1]["runs"] == shipped.sample(manifest["runs"])
    assert manifest["code"] == shipped.code_hashes()
