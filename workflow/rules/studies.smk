# Studies stage: mesh convergence (Richardson / GCI, Celik et al. 2008), pellet velocity
# sensitivity (Fig. 11) and pia thickness / material (Fig. 10) on the impact case, the trajectory
# phases and trial average (Fig. 3), and the studies' reproduction rows. Include after
# impact.smk: every simulation is a run of rule impact_run, added to IMP_RUNS here
# (cordsim.studies.impact.plan; a variant identical to a validation run is that run).

from cordsim.data.paper import load_table
from cordsim.studies.impact import plan as study_plan

STUDY_CFG = config["studies"]
STUDY_READING = config["materials"]["cord"]["viscoelastic"]["reading"]
STUDY = study_plan(STUDY_CFG, IMP_RUNS, STUDY_READING, config["materials"], MESHES,
                   load_table("velocities"))
IMP_RUNS.update(STUDY.runs)
# their cost is this stage's, though rule impact_run benchmarks them under impact/ (figures.smk)
STUDY_BENCHMARK_STAGES = {f"impact/{run}.tsv": "studies" for run in sorted(STUDY.runs)}
STUDY_BENCHMARK_STAGES.update({  # relaxations no validation run shares
    f"impact/relaxed/{group}.tsv": "studies"
    for group in sorted({relax_group(spec) for spec in STUDY.runs.values()}
                        - {relax_group(IMP_RUNS[run]) for run in IMP_PLAN})})
STUDY_FIGURES = {"fig3": "velocity", "fig10": "pia", "fig11": "velocity"}  # figure -> its runs
# digitised Persson (2009) trials (none ship): Fig. 3 averages them, else the velocity runs as
# virtual trials; Figs 10-11 draw them and the linear-pia row compares with their mean
STUDY_CURVES = IMP_CURVES


STAGE_TARGETS.extend([
    "results/tables/richardson.csv",
    "results/tables/velocity_study.csv",
    "results/tables/pia_study.csv",
    *[f"results/figures/{fig}{ext}" for fig in STUDY_FIGURES for ext in (".png", ".pdf")],
])
REPRODUCTION_PARTS.append("results/tables/reproduction/studies.csv")


rule study_richardson:
    input:
        runs=expand("results/impact/{run}.nc", run=STUDY.run_names("mesh_convergence")),
        paper="data/paper/reported.csv",
    output:
        "results/tables/richardson.csv",
    params:
        members=STUDY.members["mesh_convergence"],
        safety_factor=STUDY_CFG["mesh_convergence"]["safety_factor"],
        asymptotic_tolerance=STUDY_CFG["mesh_convergence"]["asymptotic_tolerance"],
    log:
        "results/logs/studies/richardson.log",
    benchmark:
        "results/benchmarks/studies/richardson.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/study_richardson.py"


rule study_table:
    input:
        lambda w: expand("results/impact/{run}.nc", run=STUDY.run_names(w.study)),
    output:
        "results/tables/{study}_study.csv",
    params:
        members=lambda w: STUDY.members[w.study],
        pia=lambda w: {run: STUDY.pia[run] for run in STUDY.run_names(w.study)},
    wildcard_constraints:
        study="velocity|pia",
    log:
        "results/logs/studies/{study}_table.log",
    benchmark:
        "results/benchmarks/studies/{study}_table.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/study_table.py"


rule study_figure:
    input:
        runs=lambda w: expand("results/impact/{run}.nc",
                              run=STUDY.run_names(STUDY_FIGURES[w.fig])),
        curves=STUDY_CURVES,
    output:
        multiext("results/figures/{fig}", ".png", ".pdf"),
    params:
        figure=lambda w: w.fig,
        members=lambda w: STUDY.members[STUDY_FIGURES[w.fig]],
        pia=lambda w: {run: STUDY.pia[run] for run in STUDY.run_names(STUDY_FIGURES[w.fig])},
        reading=STUDY_READING,
        plot_source=PLOT_HASH["studies"],
    wildcard_constraints:
        fig="|".join(STUDY_FIGURES),
    log:
        "results/logs/studies/{fig}.log",
    benchmark:
        "results/benchmarks/studies/{fig}.tsv"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=15,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/study_figure.py"


rule study_reproduction:
    input:
        richardson="results/tables/richardson.csv",
        pia="results/tables/pia_study.csv",
        pia_meshes=expand("results/meshes/quality/{mesh}.csv",
                          mesh=sorted({IMP_RUNS[run]["mesh"] for run in STUDY.run_names("pia")})),
        curves=STUDY_CURVES,
        paper="data/paper/reported.csv",
    output:
        "results/tables/reproduction/studies.csv",
    log:
        "results/logs/studies/reproduction.log",
    benchmark:
        "results/benchmarks/studies/reproduction.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/study_reproduction.py"
