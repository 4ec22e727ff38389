# Impact stage: the Persson et al. (2009) pellet impacts. Every run (pellets x both QLV
# readings on the study mesh) is named by cordsim.plan.impact.plan as <pellet>_<reading>;
# each starts from a relaxed pre-stretched state that every run of the same mesh, materials and
# relaxation settings shares (rule impact_relax); then the runs table (results, cost), the QLV
# reading comparison, Figs 7-9, 12, 13, this case's reproduction rows (from the default reading,
# the digitised trials where present and the impact mesh's element counts) and each validation
# run's field frames for ParaView (results/fields/<run>.xdmf).

import os

from cordsim.data.experimental import find_files
from cordsim.data.paper import load_table
from cordsim.plan.impact import plan, relax_group, relax_groups
from cordsim.studies.impact import impact_run_resources

IMP = config["impact"]
IMP_PLAN = plan(IMP, config["materials"], load_table("velocities"))
IMP_DEFAULT_READING = config["materials"]["cord"]["viscoelastic"]["reading"]
IMP_DEFAULT_RUNS = sorted(r for r, p in IMP_PLAN.items() if p["reading"] == IMP_DEFAULT_READING)
# digitised Persson (2009) trials a user placed in data/experimental/impact/ (none ship)
IMP_CURVES = [os.path.relpath(p) for p in find_files("impact")]
IMP_FIGURES = ["fig7", "fig8", "fig9", "fig12", "fig13"]
IMP_ALL_NC = [f"results/impact/{run}.nc" for run in sorted(IMP_PLAN)]
IMP_DEFAULT_NC = [f"results/impact/{run}.nc" for run in IMP_DEFAULT_RUNS]

# the LS-DYNA deck of each validation run in the default reading, by pellet
IMP_DECKS = {IMP_PLAN[run]["pellet"]: run for run in IMP_DEFAULT_RUNS}

STAGE_TARGETS.extend([
    "results/tables/impact_runs.csv",
    "results/tables/qlv_reading.csv",
    *[f"results/figures/{fig}{ext}" for fig in IMP_FIGURES for ext in (".png", ".pdf")],
    *[f"results/lsdyna/impact_{pellet}.k" for pellet in sorted(IMP_DECKS)],
    *[f"results/fields/{run}.xdmf" for run in sorted(IMP_PLAN)],
])
REPRODUCTION_PARTS.append("results/tables/reproduction/impact.csv")


# Every impact simulation: run name -> IMP_PLAN's spec plus its mesh. The validation runs are
# these; stages included later (studies.smk) add their variants (another mesh, velocity or pia
# material) before the DAG is built, so impact_run looks runs up by name, not by pattern (an
# unplanned name stops the DAG with a KeyError naming it).
IMP_RUNS = {run: {**spec, "mesh": IMP["mesh"]} for run, spec in IMP_PLAN.items()}

# a relaxation's cluster resources, by its mesh (a lambda: its group is known once IMP_RUNS is
# complete, after the studies stage added its runs)
RELAX_COST = lambda w: impact_run_resources(MESHES[relax_groups(IMP_RUNS)[w.group]["mesh"]])


rule impact_relax:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{relax_groups(IMP_RUNS)[w.group]['mesh']}.npz",
    output:
        "results/impact/relaxed/{group}.nc",
    params:
        materials=lambda w: relax_groups(IMP_RUNS)[w.group]["materials"],
        section=lambda w: relax_groups(IMP_RUNS)[w.group]["section"],
        source_hash=IMPACT_HASH,
    wildcard_constraints:
        group=r"[A-Za-z0-9_.]+",
    log:
        "results/logs/impact/relaxed/{group}.log",
    benchmark:
        "results/benchmarks/impact/relaxed/{group}.tsv"
    threads: lambda w: RELAX_COST(w)["threads"]
    resources:
        mem_mb=lambda w: RELAX_COST(w)["mem_mb"],
        runtime=lambda w: RELAX_COST(w)["runtime"],
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_relax.py"


rule impact_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{IMP_RUNS[w.run]['mesh']}.npz",
        relaxed=lambda w: f"results/impact/relaxed/{relax_group(IMP_RUNS[w.run])}.nc",
    output:
        nc="results/impact/{run}.nc",
        # temporary: deleted once its XDMF is written (or at once, for a run that takes none)
        frames=temp("results/impact/frames/{run}.nc"),
    params:
        run=lambda w: w.run,
        pellet=lambda w: IMP_RUNS[w.run]["pellet"],
        section=lambda w: IMP_RUNS[w.run]["section"],
        materials=lambda w: IMP_RUNS[w.run]["materials"],
        source_hash=IMPACT_HASH,
    wildcard_constraints:
        run=r"[A-Za-z0-9_.]+",
    log:
        "results/logs/impact/{run}.log",
    benchmark:
        "results/benchmarks/impact/{run}.tsv"
    threads: lambda w: impact_run_resources(MESHES[IMP_RUNS[w.run]["mesh"]])["threads"]
    resources:  # by the run's mesh: a 0.2 mm run costs ~256x a 0.8 mm one
        mem_mb=lambda w: impact_run_resources(MESHES[IMP_RUNS[w.run]["mesh"]])["mem_mb"],
        runtime=lambda w: impact_run_resources(MESHES[IMP_RUNS[w.run]["mesh"]])["runtime"],
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_run.py"


# the field frames of a validation run on its mesh, as XDMF + HDF5 (the studies' runs take none)
rule impact_fields:
    input:
        frames="results/impact/frames/{run}.nc",
        mesh=lambda w: f"results/meshes/{IMP_RUNS[w.run]['mesh']}.npz",
    output:
        xdmf="results/fields/{run}.xdmf",
        h5="results/fields/{run}.h5",
    wildcard_constraints:
        run="|".join(sorted(IMP_PLAN)),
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
        mesh=lambda w: f"results/meshes/{IMP_RUNS[IMP_DECKS[w.pellet]]['mesh']}.npz",
    output:
        "results/lsdyna/impact_{pellet}.k",
    params:
        pellet=lambda w: w.pellet,
        run=lambda w: IMP_DECKS[w.pellet],
        section=lambda w: IMP_RUNS[IMP_DECKS[w.pellet]]["section"],
        materials=lambda w: IMP_RUNS[IMP_DECKS[w.pellet]]["materials"],
    wildcard_constraints:
        pellet="|".join(sorted(IMP_DECKS)),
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
        IMP_ALL_NC,
    output:
        "results/tables/impact_runs.csv",
    params:
        runs=sorted(IMP_PLAN),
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
        runs=IMP_ALL_NC,
        paper="data/paper/reported.csv",
    output:
        "results/tables/qlv_reading.csv",
    params:
        runs=sorted(IMP_PLAN),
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
        runs=IMP_DEFAULT_NC,
        curves=IMP_CURVES,
        mesh_quality=f"results/meshes/quality/{IMP['mesh']}.csv",
        paper="data/paper/reported.csv",
    output:
        "results/tables/reproduction/impact.csv",
    params:
        runs=IMP_DEFAULT_RUNS,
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
        runs=IMP_DEFAULT_NC,
        curves=IMP_CURVES,
        paper="data/paper/reported.csv",
    output:
        multiext("results/figures/{fig}", ".png", ".pdf"),
    params:
        figure=lambda w: w.fig,
        runs=IMP_DEFAULT_RUNS,
        reading=IMP_DEFAULT_READING,
        rate_threshold_per_s=IMP["rate_threshold_per_s"],
        plot_source=PLOT_HASH["impact"],
    wildcard_constraints:
        fig="|".join(IMP_FIGURES),
    log:
        "results/logs/impact/{fig}.log",
    benchmark:
        "results/benchmarks/impact/{fig}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/impact_figure.py"
