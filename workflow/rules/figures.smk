# Figures and report stage: Figs 1-2 (the model set-ups, drawn from the study
# meshes and the rigid bodies) and results/report.html, the page a person reads first
# (cordsim.plan.figures). Include it after every other stage: its report takes every final
# figure and table of the stages (cordsim.plan.targets.Stages.report_inputs, read when the DAG
# is built) and attributes their benchmarks.

from cordsim.plan.figures import figures_plan, unbenchmarked

FIGURES = STAGES.add(figures_plan(config, STAGES, MESHES.catalogue))


rule fig1:
    input:
        mesh=FIGURES.fig1_mesh,
    output:
        multiext("results/figures/fig1", ".png", ".pdf"),
    params:
        indenter_face_area_mm2=config["indentation"]["model"]["face_area_mm2"],
        indenter_height_mm=config["indentation"]["model"]["indenter_length_mm"],
        plot_source=COMMON.plot_hash["setup"],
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
        mesh=FIGURES.fig2_mesh,
    output:
        multiext("results/figures/fig2", ".png", ".pdf"),
    params:
        pellet_names=FIGURES.pellet_names,
        pellet_face_areas_mm2=FIGURES.pellet_face_areas_mm2,
        pellet_mass_g=config["impact"]["pellet_mass_g"],
        pellet_height_mm=config["impact"]["pellet_length_mm"],
        plot_source=COMMON.plot_hash["setup"],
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
        # a function: the stages' targets once all are included
        results=lambda w: STAGES.report_inputs(FIGURES.report),
        assumptions="data/paper/assumptions.csv",
    output:
        report=FIGURES.report,
        run_record="results/bench/paper_run.json",
    params:
        title=config["figures"]["report"]["title"],
        config_files=COMMON.config_files,
        verdict=FIGURES.verdict,
        open_questions=config["figures"]["report"]["open_questions"],
        expected=FIGURES.expected,
        tables=FIGURES.tables,
        virtual_figures=FIGURES.virtual_figures,
        benchmark_root="results/benchmarks",
        own_benchmark="report/report.tsv",  # an earlier report's, left out of the run record
        # rules whose cost the stage sums miss (a function: rules included later count too)
        unbenchmarked=lambda w: unbenchmarked(workflow.rules),
        benchmark_stages=FIGURES.stage_benchmarks,
    log:
        "results/logs/report/report.log",
    benchmark:
        "results/benchmarks/report/report.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/report.py"
