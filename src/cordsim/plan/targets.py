"""What the stages a workflow includes add up to (workflow/rules/*.smk).

Each stage file builds one plan from the configuration and hands it to :class:`Stages` (the
registry of workflow/rules/common.smk) as it is read; the plans are frozen :class:`Stage`
dataclasses. The registry is read when the rules need the whole: ``rule all``'s targets, the
report's inputs, the reproduction table's parts, the impact simulations of every stage (rule
``impact_run``'s jobs) and which stage a benchmark counts for. Stages are summed in the order they
were added (the include order), so that dropping an include drops exactly that stage's part.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

#: the reproduction table, assembled from every stage's rows (workflow/rules/report.smk)
REPRODUCTION_TABLE = "results/tables/reproduction.csv"


@dataclass(frozen=True, kw_only=True)
class Stage:
    """What one stage adds to the whole run, besides what its own rules read.

    ``targets``: its final outputs (``rule all``'s inputs); ``reproduction``: its part of the
    reproduction table (``results/tables/reproduction/<stage>.csv``, rows of
    :func:`cordsim.validation.reproduction.row`), if any; ``impact_runs``: run name -> spec of the
    impact simulations it plans (:func:`cordsim.plan.impact.plan`'s spec plus its ``mesh``);
    ``benchmark_stages``: benchmark file (relative to results/benchmarks) -> this stage, for its
    jobs that another stage's rule runs (and so benchmarks under that stage's folder)."""

    targets: tuple[str, ...] = ()
    reproduction: tuple[str, ...] = ()
    impact_runs: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    benchmark_stages: Mapping[str, str] = field(default_factory=dict)


StageT = TypeVar("StageT", bound=Stage)


class Stages:
    """The plans of the included stages, in the order they were added."""

    def __init__(self) -> None:
        self._plans: list[Stage] = []

    def add(self, plan: StageT) -> StageT:
        """Register ``plan`` and return it (a stage file's one line: ``X = STAGES.add(...)``)."""
        self._plans.append(plan)
        return plan

    def targets(self) -> list[str]:
        """Every final output of the stages, stage by stage (a file may recur)."""
        return [target for plan in self._plans for target in plan.targets]

    def report_inputs(self, report: str) -> list[str]:
        """The final figures (PNG, PDF) and tables (CSV) of the stages, each once, in order; never
        the ``report`` itself."""
        return [t for t in dict.fromkeys(self.targets())
                if t != report and t.endswith((".png", ".pdf", ".csv"))]

    def reproduction_parts(self) -> list[str]:
        """Each stage's part of the reproduction table."""
        return [part for plan in self._plans for part in plan.reproduction]

    def impact_runs(self) -> dict[str, Mapping[str, Any]]:
        """Run name -> spec of every impact simulation the stages plan."""
        return {name: spec for plan in self._plans for name, spec in plan.impact_runs.items()}

    def benchmark_stages(self) -> dict[str, str]:
        """Benchmark file -> stage, for the jobs a stage runs through another stage's rule."""
        return {path: stage for plan in self._plans
                for path, stage in plan.benchmark_stages.items()}


def reproduction_stage() -> Stage:
    """The assembly stage (workflow/rules/report.smk): its one target, the reproduction table."""
    return Stage(targets=(REPRODUCTION_TABLE,))
