# Indentation stage: the Fradet et al. (2016) transverse indentation case. Every run
# (three rates x both QLV readings on the study mesh, the mesh study, the mass-scaling check) is
# named by cordsim.plan.indentation.plan; then the mesh-study table, the runs table (cost,
# inertia), the mass-scaling check, Fig. 6 and this case's reproduction rows.

import os
import re

from cordsim.data.experimental import find_files
from cordsim.plan.indentation import plan

IND = config["indentation"]
IND_PLAN = plan(IND, config["materials"])
IND_DEFAULT_READING = config["materials"]["cord"]["viscoelastic"]["reading"]
# digitised Fradet 2016 curves a user placed in data/experimental/indentation/ (none ship)
IND_CURVES = [os.path.relpath(p) for p in find_files("indentation")]
IND_MAIN_KEYS = sorted(IND_PLAN.main)
IND_DEFAULT_RATES = sorted(r for r, reading in IND_PLAN.main if reading == IND_DEFAULT_READING)
IND_NC = "results/indentation/{}.nc"  # one run's dataset, by run name


STAGE_TARGETS.extend([
    "results/tables/indentation_convergence.csv",
    "results/tables/indentation_runs.csv",
    "results/tables/indentation_mass_scaling.csv",
    *multiext("results/figures/fig6", ".png", ".pdf"),
])
REPRODUCTION_PARTS.append("results/tables/reproduction/indentation.csv")


rule indentation_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{IND_PLAN.runs[w.run]['mesh']}.npz",
    output:
        "results/indentation/{run}.nc",
    params:
        run=lambda w: w.run,
        setup=lambda w: IND_PLAN.runs[w.run]["setup"],
        materials=lambda w: IND_PLAN.runs[w.run]["materials"],
        source_hash=INDENTATION_HASH,
    wildcard_constraints:
        run="|".join(re.escape(name) for name in sorted(IND_PLAN.runs)),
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
        [IND_NC.format(name) for name in sorted(IND_PLAN.runs)],
    output:
        "results/tables/indentation_runs.csv",
    params:
        runs=sorted(IND_PLAN.runs),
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
        [IND_NC.format(name) for name in IND_PLAN.mesh_study.values()],
    output:
        "results/tables/indentation_convergence.csv",
    params:
        compressions=IND["mesh_study"]["compressions"],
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
        scaled=IND_NC.format(IND_PLAN.mass_check[0]),
        reference=IND_NC.format(IND_PLAN.mass_check[1]),
    output:
        "results/tables/indentation_mass_scaling.csv",
    params:
        checkpoint=IND["mass_scaling_check"]["checkpoint_compression"],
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
        runs=[IND_NC.format(IND_PLAN.main[key]) for key in IND_MAIN_KEYS],
        curves=IND_CURVES,
        paper="data/paper/reported.csv",
    output:
        multiext("results/figures/fig6", ".png", ".pdf"),
    params:
        run_keys=IND_MAIN_KEYS,
        default_reading=IND_DEFAULT_READING,
        plot_source=PLOT_HASH["indentation"],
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
        runs=[IND_NC.format(IND_PLAN.main[(rate, IND_DEFAULT_READING)])
              for rate in IND_DEFAULT_RATES],
        curves=IND_CURVES,
        paper="data/paper/reported.csv",
    output:
        "results/tables/reproduction/indentation.csv",
    params:
        rates=IND_DEFAULT_RATES,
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
