"""The start-of-run estimate (cordsim.plan.estimate): each measured row costs the runs it is
written for, the total is the jobs' thread time over the cores, and the table names real rules."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from cordsim.plan.estimate import SMALL_JOB_S, JobCost, job_cost, load_costs, summary

ROOT = Path(__file__).resolve().parents[1]
COSTS = load_costs(ROOT / "workflow" / "job_costs.csv")


def row(rule: str, pattern: str) -> tuple[float, int]:
    """(seconds, threads) of the table's row for ``rule`` with ``pattern`` (its measured values
    change with each measurement; which row a run gets does not)."""
    (found,) = [c for c in COSTS if c.rule == rule and c.pattern.pattern == pattern]
    return found.seconds, found.threads


@pytest.mark.parametrize("rule, run, pattern", [
    ("impact_run", "III_mesh_h0.2", r"_mesh_h0\.2$"),
    ("impact_run", "I_mesh_h0.4", r"_mesh_h0\.4$"),
    ("impact_run", "I_pia_t0", r"_pia_t0$"),          # the bare cord, not the 0.13 mm pia
    ("impact_run", "I_pia_t0.13", r"_(pia|velocity)_"),
    ("impact_run", "II_velocity_max", r"_(pia|velocity)_"),
    ("impact_run", "II_overstress", ""),
    ("impact_relax", "impact_h0.2_t0.13_quarter_ffa664f6e833", r"_h0\.2_"),
    ("impact_relax", "impact_h0.8_t0.13_quarter_28b43da5bb6f", ""),
    ("indentation_run", "indentation_h0.45_t0.13_quarter_overstress_r0.5_dt40us",
     r"_r0\.5_dt40us$"),
    ("indentation_run", "indentation_h0.45_t0.13_quarter_normalized_r5", r"_r5$"),
    ("indentation_run", "indentation_h0.45_t0.13_quarter_normalized_r0.5", r"_r0\.5"),
    ("indentation_run", "indentation_h0.8_t0.13_quarter_overstress_r50", r"h0\.8_.*_r50$"),
    ("indentation_run", "indentation_h0.45_t0.13_quarter_overstress_r50", r"_r50$"),
])
def test_each_run_gets_its_rows_cost(rule, run, pattern):
    assert job_cost(COSTS, rule, run) == row(rule, pattern)


def test_a_rule_without_a_row_is_a_short_job():
    assert job_cost(COSTS, "fig7", "") == (SMALL_JOB_S, 1)


def test_summary_is_thread_time_over_cores():
    """Three 0.2 mm runs (2800 thread-s each), six validation runs (285 s) and 10 small jobs
    (5 s): 8,400 + 1,710 + 50 = 10,160 thread-s, over 2 cores 5,080 s = 1 h 25 min; a rule
    under a minute of thread time is counted among the short jobs."""
    costs = [JobCost("impact_run", re.compile(r"_mesh_h0\.2$"), 2800.0, 1),
             JobCost("impact_run", re.compile(""), 285.0, 1)]
    jobs = ([("impact_run", f"{p}_mesh_h0.2") for p in ("I", "II", "III")]
            + [("impact_run", f"{p}_{r}") for p in ("I", "II", "III")
               for r in ("overstress", "normalized")] + [("fig7", "")] * 10)
    text = summary(jobs, costs, 2)
    assert text.startswith("This run: 19 jobs, about 1 h 25 min with 2 cores")
    assert "  impact_run: 9 jobs, about 2 h 48 min of thread time" in text
    assert text.endswith("and 10 short jobs of 1 rule")


def test_the_table_names_rules_of_the_workflow():
    rules = set()
    for path in [ROOT / "Snakefile", *(ROOT / "workflow" / "rules").glob("*.smk")]:
        rules |= set(re.findall(r"^(?:local)?rule (\w+):", path.read_text(), re.M))
    assert {c.rule for c in COSTS} <= rules


def test_another_configuration_gets_the_jobs_without_a_time():
    """The costs are the default configuration's: a smoke run (the same run names, far cheaper
    runs) is told its jobs, not a time."""
    jobs = [("impact_run", "I_overstress")] * 2 + [("fig7", "")]
    text = summary(jobs, COSTS, 2, measured=False)
    assert text.splitlines() == [
        "This run: 3 jobs; no time estimate for this configuration (workflow/job_costs.csv "
        "holds job times measured for the default one).", "  impact_run: 2 jobs", "  fig7: 1 job"]
