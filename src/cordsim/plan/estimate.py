"""What a workflow run will do and about how long it will take, printed as it starts.

The Snakefile's ``onstart`` hands :func:`summary` the jobs the run needs (rule and wildcard
values, e.g. the ``run`` of an impact run); each is costed from ``workflow/job_costs.csv``: per rule, the first row whose
``run_pattern`` (a regular expression, empty for any) matches the job's run, with its measured
wall seconds and threads on a 2-core VM where two jobs run side by side, for the default
configuration (:data:`MEASURED_CONFIGS`; another configuration gets the job counts only). Jobs
of a rule with no row cost :data:`SMALL_JOB_S` (tables, figures: seconds each). The estimate is
the jobs' thread seconds over the cores: a floor that holds when the cores never idle.
"""

from __future__ import annotations

import csv
import re
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

#: seconds of a job whose rule has no measured cost (a table, a figure, a copy)
SMALL_JOB_S = 5.0
#: the configurations whose job times workflow/job_costs.csv holds: the default run (config.yaml
#: alone) and the paper's (with paper.yaml: the same jobs, fewer of them)
MEASURED_CONFIGS = frozenset({"config/config.yaml", "config/paper.yaml"})


@dataclass(frozen=True)
class JobCost:
    """Measured wall seconds and threads of one rule's jobs whose run matches ``pattern``."""

    rule: str
    pattern: re.Pattern[str]
    seconds: float
    threads: int


def load_costs(path: str | Path) -> list[JobCost]:
    with open(path, newline="") as fh:
        return [JobCost(r["rule"], re.compile(r["run_pattern"]), float(r["seconds"]),
                        int(r["threads"])) for r in csv.DictReader(fh)]


def job_cost(costs: Sequence[JobCost], rule: str, run: str) -> tuple[float, int]:
    """(wall seconds, threads) of one job: the first matching row, else a small job's."""
    for c in costs:
        if c.rule == rule and c.pattern.search(run):
            return c.seconds, c.threads
    return SMALL_JOB_S, 1


def _n(count: int, noun: str) -> str:
    return f"{count} {noun}{'' if count == 1 else 's'}"


def _duration(seconds: float) -> str:
    if seconds < 30.0:
        return "under a minute"
    minutes = round(seconds / 60.0)
    return "about " + (f"{minutes // 60} h {minutes % 60:02d} min" if minutes >= 60
                       else f"{minutes} min")


def summary(jobs: Iterable[tuple[str, str]], costs: Sequence[JobCost], cores: int,
            measured: bool = True) -> str:
    """The lines printed at the start: jobs per rule, costliest first, and the estimate.
    ``measured``: whether the run's configuration is the one the costs were measured for
    (:data:`MEASURED_CONFIGS`); if not, the jobs are listed without times (an overlay such as the
    smoke one makes the same runs far cheaper, another far dearer)."""
    jobs = list(jobs)
    count: Counter[str] = Counter()
    thread_s: Counter[str] = Counter()
    for rule, run in jobs:
        seconds, threads = job_cost(costs, rule, run)
        count[rule] += 1
        thread_s[rule] += seconds * threads
    if not measured:
        return "\n".join([f"This run: {_n(len(jobs), 'job')}; no time estimate for this "
                          "configuration (workflow/job_costs.csv holds job times measured for "
                          "the default one)."] +
                         [f"  {rule}: {_n(count[rule], 'job')}" for rule in
                          sorted(count, key=lambda r: (-count[r], r))[:6]])
    total = sum(thread_s.values())
    lines = [f"This run: {_n(len(jobs), 'job')}, {_duration(total / max(cores, 1))} "
             f"with {_n(cores, 'core')} (an estimate from measured job times on a 2-core VM; "
             "workflow/job_costs.csv)."]
    for rule in sorted(count, key=lambda r: (-thread_s[r], r)):
        if thread_s[rule] >= 60.0:
            lines.append(f"  {rule}: {_n(count[rule], 'job')}, {_duration(thread_s[rule])} "
                         "of thread time")
    rest = [r for r in count if thread_s[r] < 60.0]
    if rest:
        lines.append(f"  and {_n(sum(count[r] for r in rest), 'short job')} of "
                     f"{_n(len(rest), 'rule')}")
    return "\n".join(lines)
