"""Configuration overlays shipped in config/ stay valid against the full configuration: their dry
run plans the jobs they are documented to run."""

import subprocess

import pytest

from snakemake_dry_run import parse_job_stats

pytestmark = pytest.mark.workflow


@pytest.mark.parametrize("extra", [[], ["config/gap_blind_fresh.yaml"],
                                   ["config/gap_blind_third.yaml", "config/gap_anisotropic.yaml",
                                    "config/gap_pair_margin.yaml"],
                                   ["config/gap_blind_fourth.yaml"]])
def test_mid_size_gap_overlay_plans_the_blind_suite(smoke_dir, extra):
    """config/gap_medium.yaml (docs/gap.md): 16 blind cases, each one virtual job and one
    diagnosis, and per case of 2 pellets 4 baseline, 3 candidates x 8, pia_failure 24 and 5
    validation runs, and the baseline's 5 again on the refinement mesh; the same with the other
    three blind suites' seeds, the anisotropic emulators and the pair margin, which share its
    library."""
    out = subprocess.run(["snakemake", "-n", "--configfile", "config/gap_medium.yaml", *extra,
                          "--", "results/tables/gap_blind.csv"],
                         cwd=smoke_dir, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    jobs = parse_job_stats(out.stdout + out.stderr)
    gap = {rule: jobs.get(rule) for rule in ("gap_library_run", "gap_virtual",
                                             "gap_diagnose_blind", "gap_blind_summary")}
    assert gap == {"gap_library_run": 124, "gap_virtual": 16, "gap_diagnose_blind": 16,
                   "gap_blind_summary": 1}
