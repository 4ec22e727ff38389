"""The studies stage's plan (workflow/rules/studies.smk): mesh convergence, pellet velocity and
pia thickness / material on the impact case (:func:`cordsim.studies.impact.plan`), every run a
variant of a validation run and a job of rule impact_run (a variant identical to a validation
run is that run), and the figures drawn from them."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from cordsim.data.paper import load_table
from cordsim.plan.impact import ImpactPlan, relax_group, run_file
from cordsim.plan.targets import Stage
from cordsim.studies.impact import STUDY_NAMES
from cordsim.studies.impact import plan as study_plan

#: figure -> the study whose runs it draws
FIGURES = {"fig3": "velocity", "fig10": "pia", "fig11": "velocity"}


@dataclass(frozen=True, kw_only=True)
class StudiesPlan(Stage):
    """``members``: study -> pellet -> [(variant, run name)] in the study's order (names may be
    validation runs); ``run_files``: study -> its runs' datasets, pellet by pellet; ``pia``:
    study -> each of its runs -> its pia, ``{"model", "thickness_mm"}``; ``reading``: the QLV
    reading the studies vary (the cord's configured one); ``figures``: figure -> the study it
    draws (:data:`FIGURES`) and ``figure_pattern`` the ``fig`` constraint;
    ``pia_mesh_quality``: the quality tables of the pia study's meshes; ``curves``: the
    digitised Persson (2009) trials (none ship; Fig. 3 averages them, else the velocity runs as
    virtual trials; Figs 10-11 draw them and the linear-pia row compares with their mean). The
    runs no validation run is are the stage's ``impact_runs``;
    their benchmarks and those of the relaxations no validation run shares count for this
    stage, though rule impact_run writes them under impact/ (``benchmark_stages``)."""

    members: dict[str, dict[str, list[tuple[str, str]]]]
    run_files: dict[str, list[str]]
    pia: dict[str, dict[str, dict[str, Any]]]
    reading: str
    figures: dict[str, str]
    figure_pattern: str
    pia_mesh_quality: list[str]
    curves: list[str]


def studies_plan(config: Mapping[str, Any], impact: ImpactPlan,
                 meshes: Mapping[str, Mapping[str, Any]]) -> StudiesPlan:
    """The studies of ``config["studies"]``, as variants of ``impact``'s validation runs on the
    meshes of the catalogue ``meshes``, at the pellets' speeds of the paper's velocity table."""
    reading = config["materials"]["cord"]["viscoelastic"]["reading"]
    study = study_plan(config["studies"], impact.impact_runs, reading, config["materials"],
                       meshes, load_table("velocities"))
    validation_groups = {relax_group(spec) for spec in impact.impact_runs.values()}
    benchmarks = {f"impact/{run}.tsv": "studies" for run in sorted(study.runs)}
    benchmarks.update({f"impact/relaxed/{group}.tsv": "studies" for group in sorted(
        {relax_group(spec) for spec in study.runs.values()} - validation_groups)})
    every_run = {**impact.impact_runs, **study.runs}
    return StudiesPlan(
        members=study.members,
        run_files={name: [run_file(run) for run in study.run_names(name)]
                   for name in STUDY_NAMES},
        pia={name: {run: study.pia[run] for run in study.run_names(name)}
             for name in STUDY_NAMES},
        reading=reading, figures=dict(FIGURES), figure_pattern="|".join(FIGURES),
        pia_mesh_quality=[f"results/meshes/quality/{mesh}.csv" for mesh in sorted(
            {every_run[run]["mesh"] for run in study.run_names("pia")})],
        curves=impact.curves, impact_runs=study.runs, benchmark_stages=benchmarks,
        targets=("results/tables/richardson.csv", "results/tables/velocity_study.csv",
                 "results/tables/pia_study.csv",
                 *(f"results/figures/{fig}{ext}" for fig in FIGURES for ext in (".png", ".pdf"))),
        reproduction=("results/tables/reproduction/studies.csv",))
