# Figures and report stage: Figs 1-2 (the model set-ups, drawn from the study
# meshes and the rigid bodies) and results/report.html, the page a person reads first. Include it
# after every other stage: its report takes every final figure and table the stages list in
# STAGE_TARGETS (common.smk), read when the DAG is built.

import os

from cordsim.data.experimental import find_files

FIGS = config["figures"]
# The set-up figures draw the study's own meshes and rigid bodies: their values come from the
# indentation and impact sections, never from a copy.
INDENTATION_CFG = config["indentation"]
IMPACT_CFG = config["impact"]
for _key, _mesh in (("indentation.mesh", INDENTATION_CFG["mesh"]), ("impact.mesh", IMPACT_CFG["mesh"])):
    if _mesh not in MESHES:
        raise ValueError(f"{_key} = {_mesh!r} is not a built mesh; "
                         f"allowed: one of {sorted(MESHES)} (meshes.builds)")

REPORT = "results/report.html"
# Benchmark file (relative to results/benchmarks) -> the stage whose cost it is, for jobs a stage
# runs through another stage's rule: the studies' simulations are impact_run jobs (studies.smk,
# included before this file, names them); empty when no such stage is included.
BENCHMARK_STAGES = globals().get("STUDY_BENCHMARK_STAGES", {})
# What a complete study gives the report: every figure of the paper and the tables it is read
# with. The report names each one that is absent.
EXPECTED_FIGURES = [f"fig{i}" for i in range(1, 14)]
# the reproduction table, which the report shows first as its verdict
VERDICT_TABLE = "results/tables/reproduction.csv"
EXPECTED_TABLES = {
    "Table 1: material parameters, fitted vs paper": "results/tables/table1.csv",
    "Mesh quality": "results/meshes/quality.csv",
    "QLV reading: both readings vs the paper's impact numbers": "results/tables/qlv_reading.csv",
    "Mesh convergence: Richardson extrapolation and GCI (Celik et al. 2008)":
        "results/tables/richardson.csv",
    "Pia study: thickness and linear elastic pia": "results/tables/pia_study.csv",
    "Velocity sensitivity: the paper's min / average / max pellet velocities":
        "results/tables/velocity_study.csv",
}
# The gap diagnosis (gap.smk) when its stage is enabled: every row of these tables comes
# from virtual experiments or the emulated model (their headings and `source` column say so).
if config["gap"]["enabled"]:
    EXPECTED_TABLES.update({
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
    })
# Figures whose stage falls back to virtual (generated) data when data/experimental/<kind> holds
# no user files: the material fits (Figs 4-5, materials.smk) and the trial averages of Fig. 3.
# The figures that only compare with experiment (6-13) draw no data instead, which is
# not virtual. The report flags these figures.
FIGURE_DATA_KIND = {"fig3": "impact", "fig4": "cord_compression", "fig5": "pia_tension"}
VIRTUAL_FIGURES = sorted((f for f, kind in FIGURE_DATA_KIND.items() if not find_files(kind)),
                         key=lambda f: int(f[3:]))
if config["gap"]["enabled"]:  # the blind suite runs on virtual experiments only
    EXPECTED_FIGURES.append("gap_blind")
    VIRTUAL_FIGURES.append("gap_blind")

# The config files this run merged, the base (Snakefile's configfile:) first, then each
# --configfile overlay in order: the report's banner names the configuration from them.
_OVERLAYS = [os.path.relpath(f) for f in workflow.overwrite_configfiles]
CONFIG_FILES = [os.path.relpath(f) for f in workflow.configfiles
                if os.path.relpath(f) not in _OVERLAYS] + _OVERLAYS

STAGE_TARGETS.extend([
    *multiext("results/figures/fig1", ".png", ".pdf"),
    *multiext("results/figures/fig2", ".png", ".pdf"),
    REPORT,
])


# Every final figure (PNG, PDF) and table (CSV) of the included stages, never the report itself;
# an input function, so stages included after this file are counted too.
REPORT_INPUTS = lambda wildcards: [t for t in dict.fromkeys(STAGE_TARGETS)
                                   if t != REPORT and t.endswith((".png", ".pdf", ".csv"))]


rule fig1:
    input:
        mesh=f"results/meshes/{INDENTATION_CFG['mesh']}.npz",
    output:
        multiext("results/figures/fig1", ".png", ".pdf"),
    params:
        indenter_face_area_mm2=INDENTATION_CFG["model"]["face_area_mm2"],
        indenter_height_mm=INDENTATION_CFG["model"]["indenter_length_mm"],
        plot_source=PLOT_HASH["setup"],
    log:
        "results/logs/figures/fig1.log",
    benchmark:
        "results/benchmarks/figures/fig1.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/fig1.py"


rule fig2:
    input:
        mesh=f"results/meshes/{IMPACT_CFG['mesh']}.npz",
    output:
        multiext("results/figures/fig2", ".png", ".pdf"),
    params:
        pellet_names=[p["name"] for p in IMPACT_CFG["pellets"]],
        pellet_face_areas_mm2=[p["face_area_mm2"] for p in IMPACT_CFG["pellets"]],
        pellet_mass_g=IMPACT_CFG["pellet_mass_g"],
        pellet_height_mm=IMPACT_CFG["pellet_length_mm"],
        plot_source=PLOT_HASH["setup"],
    log:
        "results/logs/figures/fig2.log",
    benchmark:
        "results/benchmarks/figures/fig2.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/fig2.py"


rule report:
    input:
        results=REPORT_INPUTS,
        assumptions="data/paper/assumptions.csv",
    output:
        REPORT,
    params:
        title=FIGS["report"]["title"],
        config_files=CONFIG_FILES,
        verdict=VERDICT_TABLE,
        open_questions=FIGS["report"]["open_questions"],
        expected=[f"results/figures/{f}.png" for f in EXPECTED_FIGURES]
        + [VERDICT_TABLE, *EXPECTED_TABLES.values()],
        tables=EXPECTED_TABLES,
        virtual_figures=VIRTUAL_FIGURES,
        benchmark_root="results/benchmarks",
        # rules whose cost the stage sums miss (a function: rules included later count too)
        unbenchmarked=lambda w: sorted(r.name for r in workflow.rules
                                       if r.benchmark is None and r.name != "all"),
        benchmark_stages=BENCHMARK_STAGES,
    log:
        "results/logs/report/report.log",
    benchmark:
        "results/benchmarks/report/report.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/report.py"
