# Indentation stage: the Fradet et al. (2016) transverse indentation case. Every run
# (three rates x both QLV readings on the study mesh, the mesh study, the mass-scaling check) is
# named by cordsim.plan.indentation.plan; then the mesh-study table, the runs table (cost,
# inertia), the mass-scaling check, Fig. 6 and this case's reproduction rows
# (cordsim.plan.indentation.indentation_plan).

from cordsim.plan.indentation import indentation_plan

INDENTATION = STAGES.add(indentation_plan(config))


rule indentation_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{INDENTATION.runs[w.run]['mesh']}.npz",
    output:
        "results/indentation/{run}.nc",
    params:
        run=lambda w: w.run,
        setup=lambda w: INDENTATION.runs[w.run]["setup"],
        materials=lambda w: INDENTATION.runs[w.run]["materials"],
        source_hash=COMMON.indentation_hash,
    wildcard_constraints:
        run=INDENTATION.run_pattern,
    log:
        "results/logs/indentation/{run}.log",
    benchmark:
        "results/benchmarks/indentation/{run}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/indentation_run.py"


rule indentation_runs_table:
    input:
        INDENTATION.run_files,
    output:
        "results/tables/indentation_runs.csv",
    params:
        runs=INDENTATION.run_names,
    log:
        "results/logs/indentation/runs_table.log",
    benchmark:
        "results/benchmarks/indentation/runs_table.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/indentation_runs_table.py"


rule indentation_convergence:
    input:
        INDENTATION.convergence_files,
    output:
        "results/tables/indentation_convergence.csv",
    params:
        compressions=config["indentation"]["mesh_study"]["compressions"],
    log:
        "results/logs/indentation/convergence.log",
    benchmark:
        "results/benchmarks/indentation/convergence.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/indentation_convergence.py"


rule indentation_mass_scaling:
    input:
        scaled=INDENTATION.mass_scaling_files[0],
        reference=INDENTATION.mass_scaling_files[1],
    output:
        "results/tables/indentation_mass_scaling.csv",
    params:
        checkpoint=config["indentation"]["mass_scaling_check"]["checkpoint_compression"],
    log:
        "results/logs/indentation/mass_scaling.log",
    benchmark:
        "results/benchmarks/indentation/mass_scaling.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/indentation_mass_scaling.py"


rule fig6:
    input:
        runs=INDENTATION.main_files,
        curves=INDENTATION.curves,
        paper="data/paper/reported.csv",
    output:
        multiext("results/figures/fig6", ".png", ".pdf"),
    params:
        run_keys=INDENTATION.main_keys,
        default_reading=INDENTATION.default_reading,
        plot_source=COMMON.plot_hash["indentation"],
    log:
        "results/logs/indentation/fig6.log",
    benchmark:
        "results/benchmarks/indentation/fig6.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/fig6_indentation.py"


rule indentation_reproduction:
    input:
        runs=INDENTATION.default_files,
        curves=INDENTATION.curves,
        paper="data/paper/reported.csv",
    output:
        "results/tables/reproduction/indentation.csv",
    params:
        rates=INDENTATION.default_rates,
        quantities={
            "pia_area_fraction": "indentation_0.13_mm",
            "indentation_within_one_sd_limit_compression": "all_rates",
            "indentation_agreement_limit_compression": "all_rates",
            "indentation_divergence_onset_compression": "all_rates",
        },
    log:
        "results/logs/indentation/reproduction.log",
    benchmark:
        "results/benchmarks/indentation/reproduction.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/indentation_reproduction.py"
