"""The figures and report stage's plan (workflow/rules/figures.smk): Figs 1-2, the model set-ups
drawn from the study's own meshes and rigid bodies (their values come from the ``indentation``
and ``impact`` sections, never from a copy), and results/report.html, the page a person reads
first: what a complete study gives it, and which of its figures rest on virtual data."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from cordsim.data.experimental import find_files
from cordsim.plan.gap import EXAMPLE_TABLE
from cordsim.plan.impact import QLV_TABLE, compares_readings
from cordsim.plan.targets import REPRODUCTION_TABLE, Stage, Stages

#: the report page
REPORT = "results/report.html"
#: what a complete study gives the report: every figure of the paper and the tables it is read
#: with (the report names each one that is absent)
FIGURES = tuple(f"fig{i}" for i in range(1, 14))
TABLES = {
    "Table 1: material parameters, fitted vs paper": "results/tables/table1.csv",
    "Mesh quality": "results/meshes/quality.csv",
    "QLV reading: both readings vs the paper's impact numbers": QLV_TABLE,
    "Mesh convergence: Richardson extrapolation and GCI (Celik et al. 2008)":
        "results/tables/richardson.csv",
    "Pia study: thickness and linear elastic pia": "results/tables/pia_study.csv",
    "Velocity sensitivity: the paper's min / average / max pellet velocities":
        "results/tables/velocity_study.csv",
}
#: the gap diagnosis's tables when its stage is enabled: every row comes from virtual
#: experiments or the emulated model (their headings and ``source`` column say so)
GAP_TABLES = {
    "Gap diagnosis, blind suite on virtual experiments (shrinkage per case)":
        "results/tables/gap_blind.csv",
    "Gap diagnosis, blind suite confusion table (virtual)":
        "results/tables/gap_blind_confusion.csv",
    "Gap diagnosis, blind suite outcome against gap_threshold (virtual, post hoc)":
        "results/tables/gap_blind_thresholds.csv",
    "Gap diagnosis: the paper's reported gap, which candidates can produce it (emulated "
    "model)": "results/tables/gap_paper.csv",
    "Gap diagnosis: emulator error on fresh simulations (virtual)":
        "results/tables/gap_emulator.csv",
    "Gap diagnosis: which candidates the library's cases tell apart (emulator-level, "
    "virtual)": "results/tables/gap_discrimination.csv",
    "Gap diagnosis: the added case that would separate what the calibration cannot "
    "(emulator-level, virtual)": "results/tables/gap_recommendation.csv",
}
#: the default run's gap stage (gap.example): a virtual experiment's diagnosis beside its truth
EXAMPLE_TABLES = {
    "Gap diagnosis of the shipped example: virtual trials with a known hidden effect, "
    "diagnosed through the shipped library, beside the truth (virtual)": EXAMPLE_TABLE,
}
#: the figures whose stage falls back to virtual (generated) data when data/experimental/<kind>
#: holds no user files: the material fits (Figs 4-5) and the trial averages of Fig. 3 (the
#: figures that only compare with experiment, 6-13, draw no data instead, which is not virtual)
FIGURE_DATA_KIND = {"fig3": "impact", "fig4": "cord_compression", "fig5": "pia_tension"}
#: the gap stage's figure: the blind suite runs on virtual experiments only
GAP_FIGURE = "gap_blind"


@dataclass(frozen=True, kw_only=True)
class FiguresPlan(Stage):
    """``report``: :data:`REPORT`; ``fig1_mesh``, ``fig2_mesh``: the indentation and impact
    study meshes the set-up figures draw; ``pellet_names``, ``pellet_face_areas_mm2``: the
    impact pellets'; ``verdict``: the reproduction table, which the report shows first;
    ``expected``: every figure (PNG) and table a complete study gives the report; ``tables``:
    heading -> table; ``virtual_figures``: the figures drawn from virtual data, which the report
    flags; ``stage_benchmarks``: benchmark file -> stage, for the jobs a stage runs through
    another stage's rule (:meth:`cordsim.plan.targets.Stages.benchmark_stages`: the studies'
    simulations are impact_run jobs)."""

    report: str
    fig1_mesh: str
    fig2_mesh: str
    pellet_names: list[str]
    pellet_face_areas_mm2: list[float]
    verdict: str
    expected: list[str]
    tables: dict[str, str]
    virtual_figures: list[str]
    stage_benchmarks: dict[str, str]


def figures_plan(config: Mapping[str, Any], stages: Stages,
                 meshes: Mapping[str, Mapping[str, Any]]) -> FiguresPlan:
    """The figures and report stage of ``config``, after the other stages in ``stages``
    (whose benchmarks it attributes); ``meshes``: the mesh catalogue, which must build the two
    study meshes (a ValueError names the key otherwise)."""
    indentation, impact = config["indentation"], config["impact"]
    for key, mesh in (("indentation.mesh", indentation["mesh"]), ("impact.mesh", impact["mesh"])):
        if mesh not in meshes:
            raise ValueError(f"{key} = {mesh!r} is not a built mesh; "
                             f"allowed: one of {sorted(meshes)} (meshes.builds)")
    gap = config["gap"]["enabled"]
    figures = [*FIGURES, *([GAP_FIGURE] if gap else [])]
    tables = {heading: table for heading, table in TABLES.items()
              if table != QLV_TABLE or compares_readings(impact)}
    tables = {**tables, **(GAP_TABLES if gap else {}),
              **(EXAMPLE_TABLES if config["gap"]["example"]["enabled"] else {})}
    virtual = sorted((f for f, kind in FIGURE_DATA_KIND.items() if not find_files(kind)),
                     key=lambda f: int(f[3:]))
    return FiguresPlan(
        report=REPORT, fig1_mesh=f"results/meshes/{indentation['mesh']}.npz",
        fig2_mesh=f"results/meshes/{impact['mesh']}.npz",
        pellet_names=[p["name"] for p in impact["pellets"]],
        pellet_face_areas_mm2=[p["face_area_mm2"] for p in impact["pellets"]],
        verdict=REPRODUCTION_TABLE,
        expected=[f"results/figures/{f}.png" for f in figures]
        + [REPRODUCTION_TABLE, *tables.values()],
        tables=tables, virtual_figures=[*virtual, *([GAP_FIGURE] if gap else [])],
        stage_benchmarks=stages.benchmark_stages(),
        targets=("results/figures/fig1.png", "results/figures/fig1.pdf",
                 "results/figures/fig2.png", "results/figures/fig2.pdf", REPORT))


def unbenchmarked(rules: Iterable[Any]) -> list[str]:
    """The names of the ``rules`` (Snakemake's) whose jobs write no benchmark, rule ``all``
    aside: the costs the report's per-stage sums miss."""
    return sorted(r.name for r in rules if r.benchmark is None and r.name != "all")
