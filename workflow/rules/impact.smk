# Impact stage: the Persson et al. (2009) pellet impacts. Every run (pellets x both QLV
# readings on the study mesh) is named by cordsim.plan.impact.plan as <pellet>_<reading>;
# each starts from a relaxed pre-stretched state that every run of the same mesh, materials and
# relaxation settings shares (rule impact_relax); then the runs table (results, cost), the QLV
# reading comparison, Figs 7-9, 12, 13, this case's reproduction rows (from the default reading,
# the digitised trials where present and the impact mesh's element counts) and each validation
# run's field frames for ParaView (results/fields/<run>.xdmf).

from cordsim.plan.impact import impact_plan

# Every impact simulation is a job of rule impact_run, looked up by name among every stage's runs
# (IMPACT.run): the validation runs and those studies.smk adds (another mesh, velocity or pia
# material); an unplanned name stops the DAG with a KeyError naming it.
IMPACT = STAGES.add(impact_plan(config, STAGES, MESHES.catalogue))


rule impact_relax:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{IMPACT.relaxation(w.group)['mesh']}.npz",
    output:
        "results/impact/relaxed/{group}.nc",
    params:
        materials=lambda w: IMPACT.relaxation(w.group)["materials"],
        section=lambda w: IMPACT.relaxation(w.group)["section"],
        source_hash=COMMON.impact_hash,
    wildcard_constraints:
        group=r"[A-Za-z0-9_.]+",
    log:
        "results/logs/impact/relaxed/{group}.log",
    benchmark:
        "results/benchmarks/impact/relaxed/{group}.tsv"
    threads: lambda w: IMPACT.relax_resources(w.group)["threads"]
    priority: lambda w: IMPACT.relax_resources(w.group)["priority"]
    resources:
        mem_mb=lambda w: IMPACT.relax_resources(w.group)["mem_mb"],
        runtime=lambda w: IMPACT.relax_resources(w.group)["runtime"],
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_relax.py"


rule impact_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{IMPACT.run(w.run)['mesh']}.npz",
        relaxed=lambda w: f"results/impact/relaxed/{IMPACT.relax_group(w.run)}.nc",
    output:
        nc="results/impact/{run}.nc",
        # temporary: deleted once its XDMF is written (or at once, for a run that takes none)
        frames=temp("results/impact/frames/{run}.nc"),
    params:
        run=lambda w: w.run,
        pellet=lambda w: IMPACT.run(w.run)["pellet"],
        section=lambda w: IMPACT.run(w.run)["section"],
        materials=lambda w: IMPACT.run(w.run)["materials"],
        source_hash=COMMON.impact_hash,
    wildcard_constraints:
        run=r"[A-Za-z0-9_.]+",
    log:
        "results/logs/impact/{run}.log",
    benchmark:
        "results/benchmarks/impact/{run}.tsv"
    threads: lambda w: IMPACT.run_resources(w.run)["threads"]
    priority: lambda w: IMPACT.run_resources(w.run)["priority"]
    resources:  # by the run's mesh: a 0.2 mm run costs ~256x a 0.8 mm one
        mem_mb=lambda w: IMPACT.run_resources(w.run)["mem_mb"],
        runtime=lambda w: IMPACT.run_resources(w.run)["runtime"],
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_run.py"


# the field frames of a validation run on its mesh, as XDMF + HDF5 (the studies' runs take none)
rule impact_fields:
    input:
        frames="results/impact/frames/{run}.nc",
        mesh=lambda w: f"results/meshes/{IMPACT.run(w.run)['mesh']}.npz",
    output:
        xdmf="results/fields/{run}.xdmf",
        h5="results/fields/{run}.h5",
    wildcard_constraints:
        run=IMPACT.run_pattern,
    log:
        "results/logs/impact/fields_{run}.log",
    benchmark:
        "results/benchmarks/impact/fields_{run}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_fields.py"


rule lsdyna_deck:
    input:
        mesh=lambda w: f"results/meshes/{IMPACT.deck_run(w.pellet)['mesh']}.npz",
    output:
        "results/lsdyna/impact_{pellet}.k",
    params:
        pellet=lambda w: w.pellet,
        run=lambda w: IMPACT.decks[w.pellet],
        section=lambda w: IMPACT.deck_run(w.pellet)["section"],
        materials=lambda w: IMPACT.deck_run(w.pellet)["materials"],
    wildcard_constraints:
        pellet=IMPACT.deck_pattern,
    log:
        "results/logs/impact/lsdyna_{pellet}.log",
    benchmark:
        "results/benchmarks/impact/lsdyna_{pellet}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/lsdyna_deck.py"


rule impact_runs_table:
    input:
        IMPACT.run_files,
    output:
        "results/tables/impact_runs.csv",
    params:
        runs=IMPACT.run_names,
    log:
        "results/logs/impact/runs_table.log",
    benchmark:
        "results/benchmarks/impact/runs_table.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_runs_table.py"


rule impact_qlv_reading:
    input:
        runs=IMPACT.run_files,
        paper="data/paper/reported.csv",
    output:
        "results/tables/qlv_reading.csv",
    params:
        runs=IMPACT.run_names,
    log:
        "results/logs/impact/qlv_reading.log",
    benchmark:
        "results/benchmarks/impact/qlv_reading.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_qlv_reading.py"


rule impact_reproduction:
    input:
        runs=IMPACT.default_files,
        curves=IMPACT.curves,
        mesh_quality=IMPACT.mesh_quality,
        paper="data/paper/reported.csv",
    output:
        "results/tables/reproduction/impact.csv",
    params:
        runs=IMPACT.default_runs,
    log:
        "results/logs/impact/reproduction.log",
    benchmark:
        "results/benchmarks/impact/reproduction.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_reproduction.py"


rule impact_figure:
    input:
        runs=IMPACT.default_files,
        curves=IMPACT.curves,
        paper="data/paper/reported.csv",
    output:
        multiext("results/figures/{fig}", ".png", ".pdf"),
    params:
        figure=lambda w: w.fig,
        runs=IMPACT.default_runs,
        reading=IMPACT.default_reading,
        rate_threshold_per_s=config["impact"]["rate_threshold_per_s"],
        plot_source=COMMON.plot_hash["impact"],
    wildcard_constraints:
        fig=IMPACT.figure_pattern,
    log:
        "results/logs/impact/{fig}.log",
    benchmark:
        "results/benchmarks/impact/{fig}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_figure.py"
