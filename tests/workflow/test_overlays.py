"""Configuration overlays shipped in config/ (what a user picks) and config/experiments/ (records
of past experiments) stay valid against the full configuration: their dry run plans the jobs
they are documented to run."""

import subprocess

import pytest

from snakemake_dry_run import parse_job_stats

pytestmark = pytest.mark.workflow

GAP_RULES = ("gap_library_run", "gap_virtual", "gap_diagnose_blind", "gap_blind_summary")


def planned_gap_jobs(smoke_dir, overlays):
    """Jobs per gap rule of the dry run of the blind summary with these config overlays."""
    out = subprocess.run(["snakemake", "-n", "--configfile", *overlays,
                          "--", "results/tables/gap_blind.csv"],
                         cwd=smoke_dir, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    jobs = parse_job_stats(out.stdout + out.stderr)
    return {rule: jobs.get(rule) for rule in GAP_RULES}


EXPERIMENTS = "config/experiments"


def planned_jobs(smoke_dir, overlays, targets=(), force=False):
    """Jobs per rule of the dry run with these config overlays (none: config/config.yaml alone)
    of ``targets`` (none: `rule all`), every job of their DAG with ``force``."""
    cmd = ["snakemake", "-n", *(["--forceall"] if force else [])]
    if overlays:
        cmd += ["--configfile", *overlays]
    out = subprocess.run([*cmd, "--", *targets], cwd=smoke_dir, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    return parse_job_stats(out.stdout + out.stderr)


def test_default_run_is_the_papers_stages_and_the_gap_example(smoke_dir):
    """`snakemake -j2` with no config file (config/config.yaml: gap.enabled false,
    gap.example on) plans the paper's stages and of the gap stage only its example (the shipped
    folder through the shipped library); config/paper.yaml the paper's stages alone, in one
    QLV reading (no reading comparison, half the validation runs); config/smoke.yaml turns the
    whole gap stage on for CI, and config/gap_medium.yaml and config/gap_full.yaml for a user."""
    default = planned_jobs(smoke_dir, [], force=True)
    paper = planned_jobs(smoke_dir, ["config/paper.yaml"], force=True)
    for jobs, gap_jobs in ((default, {"gap_example": 1}), (paper, {})):
        assert "impact_run" in jobs and "report" in jobs, jobs
        assert {r: n for r, n in jobs.items() if r.startswith("gap_")} == gap_jobs, jobs
    assert default["impact_qlv_reading"] == 1 and "impact_qlv_reading" not in paper
    assert default["impact_run"] - paper["impact_run"] == 3  # I-III in the second reading
    assert default["indentation_run"] > paper["indentation_run"]
    for overlay in ("config/smoke.yaml", "config/gap_medium.yaml", "config/gap_full.yaml"):
        jobs = planned_jobs(smoke_dir, [overlay], force=True)
        assert jobs.get("gap_blind_summary") == 1, (overlay, jobs)


def test_full_gap_overlay_plans_the_690_run_library(smoke_dir):
    """config/gap_full.yaml: the gap stage of config/config.yaml switched on, 690 library runs
    (docs/gap.md, "Cost") and the 16 blind cases."""
    jobs = planned_jobs(smoke_dir, ["config/gap_full.yaml"], ["results/tables/gap_blind.csv"])
    assert {rule: jobs.get(rule) for rule in GAP_RULES} == {
        "gap_library_run": 690, "gap_virtual": 16, "gap_diagnose_blind": 16,
        "gap_blind_summary": 1}


@pytest.mark.parametrize("extra", [[], [f"{EXPERIMENTS}/gap_blind_fresh.yaml"],
                                   [f"{EXPERIMENTS}/gap_blind_third.yaml",
                                    f"{EXPERIMENTS}/gap_anisotropic.yaml",
                                    f"{EXPERIMENTS}/gap_pair_margin.yaml"],
                                   [f"{EXPERIMENTS}/gap_blind_fourth.yaml"],
                                   [f"{EXPERIMENTS}/gap_blind_fifth.yaml"]])
def test_mid_size_gap_overlay_plans_the_blind_suite(smoke_dir, extra):
    """config/gap_medium.yaml (docs/gap.md): 16 blind cases, each one virtual job and one
    diagnosis, and per case of 2 pellets 4 baseline, 3 candidates x 8, pia_failure 24 and 5
    validation runs, and the baseline's 5 again on the refinement mesh; the same with the other
    four blind suites' seeds, the anisotropic emulators and the pair margin, which share its
    library."""
    assert planned_gap_jobs(smoke_dir, ["config/gap_medium.yaml", *extra]) == {
        "gap_library_run": 124, "gap_virtual": 16, "gap_diagnose_blind": 16,
        "gap_blind_summary": 1}


@pytest.mark.parametrize("extra", [[], [f"{EXPERIMENTS}/gap_deep_indentation.yaml"]])
def test_indentation_overlay_adds_the_indentation_library_to_the_mid_size_suite(smoke_dir,
                                                                                extra):
    """config/experiments/gap_indentation.yaml on gap_medium.yaml: the impact library's 124 runs
    and, for the one indentation rate, 4 baseline, 3 candidates x 8, pia_failure 24 and 5
    validation runs and the baseline's 5 again on the refinement mesh (62 more); 16 virtual jobs
    and diagnoses; the same with the deeper indentation on finer meshes (the tenth run)."""
    assert planned_gap_jobs(smoke_dir, ["config/gap_medium.yaml",
                                        f"{EXPERIMENTS}/gap_indentation.yaml", *extra]) == {
        "gap_library_run": 186, "gap_virtual": 16, "gap_diagnose_blind": 16,
        "gap_blind_summary": 1}
