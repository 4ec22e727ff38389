# Studies stage: mesh convergence (Richardson / GCI, Celik et al. 2008), pellet velocity
# sensitivity (Fig. 11) and pia thickness / material (Fig. 10) on the impact case, the trajectory
# phases and trial average (Fig. 3), and the studies' reproduction rows. Include after
# impact.smk: every simulation is a run of rule impact_run, which finds the runs this stage plans
# among the stages' (cordsim.plan.studies; a variant identical to a validation run is that run).

from cordsim.plan.studies import studies_plan

STUDIES = STAGES.add(studies_plan(config, IMPACT, MESHES.catalogue))


rule study_richardson:
    input:
        runs=STUDIES.run_files["mesh_convergence"],
        paper="data/paper/reported.csv",
    output:
        "results/tables/richardson.csv",
    params:
        members=STUDIES.members["mesh_convergence"],
        safety_factor=config["studies"]["mesh_convergence"]["safety_factor"],
        asymptotic_tolerance=config["studies"]["mesh_convergence"]["asymptotic_tolerance"],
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
        lambda w: STUDIES.run_files[w.study],
    output:
        "results/tables/{study}_study.csv",
    params:
        members=lambda w: STUDIES.members[w.study],
        pia=lambda w: STUDIES.pia[w.study],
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
        runs=lambda w: STUDIES.run_files[STUDIES.figures[w.fig]],
        curves=STUDIES.curves,
    output:
        multiext("results/figures/{fig}", ".png", ".pdf"),
    params:
        figure=lambda w: w.fig,
        members=lambda w: STUDIES.members[STUDIES.figures[w.fig]],
        pia=lambda w: STUDIES.pia[STUDIES.figures[w.fig]],
        reading=STUDIES.reading,
        plot_source=COMMON.plot_hash["studies"],
    wildcard_constraints:
        fig=STUDIES.figure_pattern,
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
        pia_meshes=STUDIES.pia_mesh_quality,
        curves=STUDIES.curves,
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
