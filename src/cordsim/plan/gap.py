"""The gap stage's plan (workflow/rules/gap.smk; docs/gap.md): the library's runs
(:func:`cordsim.gap.library.plan`, ``<effect>__<case>__<d|v>_<k>``, one job each, with the
parameters :func:`cordsim.gap.jobs.job_params` gives them), the blind suite's cases and the
finite-element confirmation runs of each diagnosis, what the diagnosis rules share, and the
default run's gap stage (``gap.example``: the shipped example through the shipped library)."""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cordsim.data.experimental import find_files
from cordsim.gap import shipped
from cordsim.gap.confirm import ROLES
from cordsim.gap.fit import model_names
from cordsim.gap.jobs import impact_section, job_params, materials
from cordsim.gap.library import Case, cases, plan, run_settings
from cordsim.gap.pipeline import emulator_options
from cordsim.gap.shipped import sample
from cordsim.gap.space import BASELINE, REFINED
from cordsim.gap.virtual_experiment import trial_ids
from cordsim.io import listed
from cordsim.plan.targets import Stage

#: the files of a diagnosis report, the JSON first (its rule's named output)
REPORT_FILES = ("gap_report.json", "gap_report.md", "gap_report.png", "gap_report.pdf")


def library_file(run: str) -> str:
    """A library run's dataset."""
    return f"results/gap/library/{run}.nc"


def mesh_file(mesh: str | None) -> str:
    """A mesh's arrays (results/meshes/<name>.npz)."""
    return f"results/meshes/{mesh}.npz"


def blind_file(case: str, name: str) -> str:
    """File ``name`` of blind case ``case``'s folder (results/gap/blind/<case>/)."""
    return f"results/gap/blind/{case}/{name}"


@dataclass(frozen=True, kw_only=True)
class GapPlan(Stage):
    """The gap stage as its rules take it; its ``targets`` are empty unless ``gap.enabled``.

    Library: ``library``: run name -> ``{"effect", "case", "point", "mesh"}``; ``jobs``: run name
    -> its job parameters (also its stamp when shipped); ``library_files``: every run's dataset,
    sorted; ``artifact``: the folder the library ships in; ``reverify_files``: the runs a
    reverification reruns (:func:`cordsim.gap.shipped.sample`); ``mode_files``: the runs the
    discretisation mode is emulated from (the baseline and its refinement).

    Blind suite: ``blind``: case name -> its ``gap.blind.cases`` entry, ``blind_names`` sorted,
    ``blind_pattern`` the ``bcase`` constraint; ``virtual_impact_mesh``,
    ``virtual_indentation_mesh`` (a list, empty without indentation cases): the virtual
    experiments' meshes; ``virtual_impact``, ``virtual_indentation``: the sections they read
    (None for a channel no case runs); ``virtual_library``: the ``gap.library`` keys a run of
    those channels reads (:func:`cordsim.gap.library.run_settings`), so that a value of another
    channel reruns nothing; ``materials``: the cord and pia every gap run is built from;
    ``blind_report_files``, ``experimental_report_files``: a diagnosis report's files after its
    JSON (the blind ones with the ``{bcase}`` wildcard); ``blind_reports``, ``blind_truths``,
    ``blind_confirmations``: those files of every case.

    Confirmation: ``confirm``: case key -> what its runs are given (``mesh``, the library's
    mesh of its channel; ``impact``, ``indentation``: the section of its channel, None for the
    other; ``library``: its channel's ``gap.library`` keys); ``confirm_files``: a blind case's
    runs, every role x case x trial (with the ``{bcase}`` wildcard); ``role_pattern``,
    ``case_pattern``, ``trial_pattern``: their constraints.

    Diagnosis: ``emulator``: the emulators' options (:func:`cordsim.gap.pipeline.
    emulator_options`); ``diagnosis_params``: what every diagnosis rule takes (diagnosis,
    candidates, nuisance, emulator); ``paper_models``: every candidate and, as the diagnosis
    ranks them, every pair; ``user_curves``: the digitised curves a user placed in
    data/experimental/{impact,indentation}/ (none ship), diagnosed when present.

    Example (``gap.example``; its targets stand when it is enabled, whether or not the gap
    stage is): ``example``: ``experiment_dir`` and ``truth`` (as configured), ``curves`` (the
    folder's trial files), ``library_files`` (the shipped library's manifest and runs; the rule
    finds the folders from its files) and ``report_files`` (its report after the JSON)."""

    library: dict[str, dict[str, Any]]
    jobs: dict[str, dict[str, Any]]
    library_files: list[str]
    artifact: str
    reverify_files: list[str]
    mode_files: list[str]
    blind: dict[str, dict[str, Any]]
    blind_names: list[str]
    blind_pattern: str
    virtual_impact_mesh: str
    virtual_indentation_mesh: list[str]
    virtual_impact: dict[str, Any] | None
    virtual_indentation: dict[str, Any] | None
    virtual_library: dict[str, Any]
    materials: dict[str, Any]
    blind_report_files: list[str]
    experimental_report_files: list[str]
    blind_reports: list[str]
    blind_truths: list[str]
    blind_confirmations: list[str]
    confirm: dict[str, dict[str, Any]]
    confirm_files: list[str]
    role_pattern: str
    case_pattern: str
    trial_pattern: str
    emulator: dict[str, Any]
    diagnosis_params: dict[str, Any]
    paper_models: list[str]
    user_curves: list[str]
    example: dict[str, Any]


#: the example's table (its rows set the diagnosis beside the truth: cordsim.gap.example)
EXAMPLE_TABLE = "results/tables/gap_example.csv"


def _example(gap: Mapping[str, Any]) -> dict[str, Any]:
    """What rule gap_example takes of ``gap.example``."""
    ex = gap["example"]
    folder, library = Path(ex["experiment_dir"]), Path(ex["library"])
    return {"experiment_dir": str(folder), "truth": ex["truth"],
            "curves": [str(p) for kind in ("impact", "indentation")
                       for p in listed(folder / kind, "*.csv")],
            "library_files": [str(library / shipped.MANIFEST),
                              *(str(p) for p in listed(library / "runs", "*.nc"))],
            "report_files": [f"results/gap/example/{f}" for f in REPORT_FILES[1:]]}


def _confirm_case(config: Mapping[str, Any], case: Case) -> dict[str, Any]:
    """What a confirmation run of ``case`` is given."""
    gap = config["gap"]
    return {"mesh": mesh_file(gap["library"].get(f"{case.channel}_mesh")),
            "impact": impact_section(config) if case.channel == "impact" else None,
            "indentation": config["indentation"] if case.channel == "indentation" else None,
            "library": run_settings(gap["library"], [case.channel])}


def gap_plan(config: Mapping[str, Any]) -> GapPlan:
    """The gap stage of ``config`` (its ``gap`` section, and the ``impact``, ``indentation``
    and materials sections its runs read)."""
    gap = config["gap"]
    library = plan(gap, [BASELINE, *gap["candidates"]])
    runs = sorted(library)
    case_list = cases(gap["cases"])
    channels = sorted({case.channel for case in case_list})
    has_indentation = bool(gap["cases"]["indentation_rates_per_s"])
    blind = {c["name"]: c for c in gap["blind"]["cases"]}
    names = sorted(blind)
    trials = {case.key: trial_ids(case, gap["virtual"]["n_trials"]) for case in case_list}
    confirm_runs = [f"{role}__{case.key}__{trial}" for role in ROLES for case in case_list
                    for trial in trials[case.key]]
    emulator = emulator_options(gap["library"])
    user_curves = [os.path.relpath(p) for p in find_files("impact") + find_files("indentation")]
    targets = ("results/tables/gap_emulator.csv", "results/tables/gap_discrimination.csv",
               "results/tables/gap_recommendation.csv", "results/tables/gap_blind.csv",
               "results/tables/gap_blind_confusion.csv",
               "results/tables/gap_blind_thresholds.csv", "results/figures/gap_blind.png",
               "results/figures/gap_blind.pdf", "results/tables/gap_paper.csv",
               *(["results/gap/experimental/gap_report.json"] if user_curves else []))
    example = _example(gap)
    if gap["example"]["enabled"] and not example["curves"]:
        raise ValueError(f"gap.example.experiment_dir = {example['experiment_dir']!r} holds no "
                         "impact/*.csv or indentation/*.csv; allowed: an experiment folder "
                         "(examples/diagnose/experiment ships), or gap.example.enabled: false")
    example_targets = (("results/gap/example/gap_report.json", EXAMPLE_TABLE)
                       if gap["example"]["enabled"] else ())
    return GapPlan(
        library=library, jobs={run: job_params(config, entry) for run, entry in library.items()},
        library_files=[library_file(run) for run in runs],
        artifact=f"data/gap_library/{gap['library']['artifact']}",
        reverify_files=[library_file(run) for run in sample(library)],
        mode_files=[library_file(run) for run in runs
                    if library[run]["effect"] in (BASELINE, REFINED)],
        blind=blind, blind_names=names,
        blind_pattern="|".join(re.escape(name) for name in names),
        virtual_impact_mesh=mesh_file(gap["virtual"]["impact_mesh"]),
        virtual_indentation_mesh=([mesh_file(gap["virtual"]["indentation_mesh"])]
                                  if has_indentation else []),
        virtual_impact=impact_section(config) if gap["cases"]["impact_pellets"] else None,
        virtual_indentation=config["indentation"] if has_indentation else None,
        virtual_library=run_settings(gap["library"], channels),
        materials=materials(config),
        blind_report_files=[blind_file("{bcase}", f"report/{f}") for f in REPORT_FILES[1:]],
        experimental_report_files=[f"results/gap/experimental/{f}" for f in REPORT_FILES[1:]],
        blind_reports=[blind_file(name, "report/gap_report.json") for name in names],
        blind_truths=[blind_file(name, "truth/truth.json") for name in names],
        blind_confirmations=[blind_file(name, "report/fe_confirmation.json") for name in names],
        confirm={case.key: _confirm_case(config, case) for case in case_list},
        confirm_files=[blind_file("{bcase}", f"confirm/{run}.nc") for run in confirm_runs],
        role_pattern="|".join(ROLES),
        case_pattern="|".join(re.escape(case.key) for case in case_list),
        trial_pattern="|".join(sorted({re.escape(t) for ids in trials.values() for t in ids})),
        emulator=emulator,
        diagnosis_params={"diagnosis": gap["diagnosis"], "candidates": gap["candidates"],
                          "nuisance": gap["nuisance"], "emulator": emulator},
        paper_models=model_names(gap["candidates"], gap["diagnosis"]["pairs"])[1:],
        user_curves=user_curves, example=example,
        targets=(*(targets if gap["enabled"] else ()), *example_targets))
