# Gap stage: the sim-to-real gap diagnosis (docs/gap.md). A library of runs per effect
# (and the baseline), case and design point (cordsim.gap.library.plan names them
# <effect>__<case>__<d|v>_<k>: one job each), the emulators' check against the validation runs,
# the blind suite (virtual experiments with withheld effects on other meshes, each diagnosed
# without its truth, then scored), the paper's reported gap as evidence, and -- when a user has
# placed digitised curves in data/experimental/ -- their diagnosis.

import os
import re

from cordsim.data.experimental import find_files
from cordsim.gap.confirm import ROLES as GAP_CONFIRM_ROLES
from cordsim.gap.fit import model_names
from cordsim.gap.jobs import impact_section, job_params
from cordsim.gap.jobs import materials as gap_materials
from cordsim.gap.library import plan as gap_plan
from cordsim.gap.library import Case, cases, run_settings
from cordsim.gap.pipeline import emulator_options
from cordsim.gap.shipped import sample as shipped_sample
from cordsim.gap.space import BASELINE, REFINED
from cordsim.gap.virtual_experiment import trial_ids

GAP = config["gap"]
GAP_PLAN = gap_plan(GAP, [BASELINE, *GAP["candidates"]])
GAP_LIBRARY_NC = [f"results/gap/library/{run}.nc" for run in sorted(GAP_PLAN)]
GAP_BLIND = {c["name"]: c for c in GAP["blind"]["cases"]}
# each library run's job parameters (cordsim.gap.jobs.job_params: also its stamp when shipped)
GAP_JOBS = {run: job_params(config, entry) for run, entry in GAP_PLAN.items()}
GAP_MATERIALS = gap_materials(config)
GAP_HAS_INDENTATION = bool(GAP["cases"]["indentation_rates_per_s"])
# digitised curves a user placed in data/experimental/{impact,indentation}/ (none ship)
GAP_USER_CURVES = [os.path.relpath(p) for p in find_files("impact") + find_files("indentation")]
GAP_REPORT = ["gap_report.json", "gap_report.md", "gap_report.png", "gap_report.pdf"]
# Each job gets the impact / indentation section, and of gap.library the keys that runs of a
# channel read (cordsim.gap.library.RUN_SETTINGS), only for the channels of its cases (None or
# absent otherwise), so that a value of the other channel never reruns it.
GAP_CHANNELS = sorted({case.channel for case in cases(GAP["cases"])})
GAP_IMPACT = impact_section(config)

# a blind case's name, in every rule that has one (the Snakemake catalog's global constraint)
wildcard_constraints:
    bcase="|".join(re.escape(name) for name in sorted(GAP_BLIND)),


if GAP["enabled"]:
    STAGE_TARGETS.extend([
        "results/tables/gap_emulator.csv",
        "results/tables/gap_discrimination.csv",
        "results/tables/gap_recommendation.csv",
        "results/tables/gap_blind.csv",
        "results/tables/gap_blind_confusion.csv",
        "results/tables/gap_blind_thresholds.csv",
        *multiext("results/figures/gap_blind", ".png", ".pdf"),
        "results/tables/gap_paper.csv",
        *(["results/gap/experimental/gap_report.json"] if GAP_USER_CURVES else []),
    ])


rule gap_library_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{GAP_PLAN[w.run]['mesh']}.npz",
    output:
        "results/gap/library/{run}.nc",
    params:
        run=lambda w: w.run,
        case=lambda w: GAP_JOBS[w.run]["case"],
        point=lambda w: GAP_JOBS[w.run]["point"],
        impact=lambda w: GAP_JOBS[w.run]["impact"],
        indentation=lambda w: GAP_JOBS[w.run]["indentation"],
        library=lambda w: GAP_JOBS[w.run]["library"],
        materials=lambda w: GAP_JOBS[w.run]["materials"],
        source_hash=GAP_HASH,
    wildcard_constraints:
        run="[A-Za-z0-9_.]+__(impact|indentation)_[A-Za-z0-9_.]+__[dv]_[0-9]+",
    log:
        "results/logs/gap/library/{run}.log",
    benchmark:
        "results/benchmarks/gap/library/{run}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=120,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_library_run.py"


# The library copied, stamped, to data/gap_library/<gap.library.artifact>/ (cordsim.gap.shipped):
# the copy that ships, so that `cordsim diagnose` needs no library build; a named target
# (`snakemake ... -- gap_library_artifact`), never an input of another rule
rule gap_library_artifact:
    input:
        GAP_LIBRARY_NC,
    output:
        directory(f"data/gap_library/{GAP['library']['artifact']}"),
    params:
        configuration=lambda w: CONFIG_FILES,
    log:
        "results/logs/gap/library_artifact.log",
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_library_artifact.py"


# After a change of code that should alter no run: the shipped library's sample (the first
# training run of each effect and case) rerun by this checkout and compared bit for bit; the
# manifest is restamped when all are the same, else the library must be rebuilt
# (cordsim.gap.shipped.reverify); a named target like the one above
rule gap_library_reverify:
    input:
        [f"results/gap/library/{run}.nc" for run in shipped_sample(GAP_PLAN)],
    output:
        "results/gap/library_reverified.json",
    params:
        library=f"data/gap_library/{GAP['library']['artifact']}",
    log:
        "results/logs/gap/library_reverify.log",
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_library_reverify.py"


rule gap_emulator_check:
    input:
        GAP_LIBRARY_NC,
    output:
        "results/tables/gap_emulator.csv",
    params:
        nuisance=GAP["nuisance"],
        emulator=emulator_options(GAP["library"]),
    log:
        "results/logs/gap/emulator_check.log",
    benchmark:
        "results/benchmarks/gap/emulator_check.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_emulator_check.py"


# Which candidates the library's cases tell apart and which added case would (emulator-level
# synthetic data; cordsim.gap.discrimination)
rule gap_discrimination:
    input:
        GAP_LIBRARY_NC,
    output:
        matrix="results/tables/gap_discrimination.csv",
        recommendation="results/tables/gap_recommendation.csv",
    params:
        diagnosis=GAP["diagnosis"],
        candidates=GAP["candidates"],
        nuisance=GAP["nuisance"],
        emulator=emulator_options(GAP["library"]),
        discrimination=GAP["discrimination"],
    log:
        "results/logs/gap/discrimination.log",
    benchmark:
        "results/benchmarks/gap/discrimination.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_discrimination.py"


rule gap_virtual:
    input:
        warmup=NUMBA_WARMUP,
        impact_mesh=f"results/meshes/{GAP['virtual']['impact_mesh']}.npz",
        indentation_mesh=([f"results/meshes/{GAP['virtual']['indentation_mesh']}.npz"]
                          if GAP_HAS_INDENTATION else []),
    output:
        experiment=directory("results/gap/blind/{bcase}/experiment"),
        truth="results/gap/blind/{bcase}/truth/truth.json",
    params:
        name=lambda w: w.bcase,
        effects=lambda w: GAP_BLIND[w.bcase]["effects"],
        seed=lambda w: GAP_BLIND[w.bcase]["seed"],
        cases=GAP["cases"],
        nuisance=GAP["nuisance"],
        virtual=GAP["virtual"],
        impact=GAP_IMPACT if GAP["cases"]["impact_pellets"] else None,
        indentation=config["indentation"] if GAP_HAS_INDENTATION else None,
        library=run_settings(GAP["library"], GAP_CHANNELS),
        materials=GAP_MATERIALS,
        source_hash=GAP_HASH,
    log:
        "results/logs/gap/virtual/{bcase}.log",
    benchmark:
        "results/benchmarks/gap/virtual/{bcase}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=600,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_virtual.py"


GAP_DIAGNOSIS_PARAMS = dict(diagnosis=GAP["diagnosis"], candidates=GAP["candidates"],
                            nuisance=GAP["nuisance"], emulator=emulator_options(GAP["library"]))


rule gap_diagnose_blind:
    input:
        experiment="results/gap/blind/{bcase}/experiment",  # never the truth/ folder
        library=GAP_LIBRARY_NC,
    output:
        json="results/gap/blind/{bcase}/report/gap_report.json",
        other=[f"results/gap/blind/{{bcase}}/report/{f}" for f in GAP_REPORT[1:]],
    params:
        experiment_dir=lambda w: f"results/gap/blind/{w.bcase}/experiment",
        **GAP_DIAGNOSIS_PARAMS,
    log:
        "results/logs/gap/diagnose/{bcase}.log",
    benchmark:
        "results/benchmarks/gap/diagnose/{bcase}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_diagnose.py"


rule gap_diagnose_experimental:
    input:
        curves=GAP_USER_CURVES,
        library=GAP_LIBRARY_NC,
    output:
        json="results/gap/experimental/gap_report.json",
        other=[f"results/gap/experimental/{f}" for f in GAP_REPORT[1:]],
    params:
        experiment_dir="data/experimental",
        **GAP_DIAGNOSIS_PARAMS,
    log:
        "results/logs/gap/diagnose/experimental.log",
    benchmark:
        "results/benchmarks/gap/diagnose/experimental.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_diagnose.py"


# The finite-element model as the judge of each blind diagnosis (cordsim.gap.confirm): its
# baseline and best candidate simulated at their fitted values on every trial of the data
# (each its own specimen), on the library's meshes; the gap before and after from those runs
GAP_CASE_KEYS = [case.key for case in cases(GAP["cases"])]
GAP_TRIALS = {case.key: trial_ids(case, GAP["virtual"]["n_trials"])
              for case in cases(GAP["cases"])}
GAP_CONFIRM_RUNS = [f"{role}__{case}__{trial}" for role in GAP_CONFIRM_ROLES
                    for case in GAP_CASE_KEYS for trial in GAP_TRIALS[case]]
# the library runs the discretisation mode is emulated from (the baseline and its refinement)
GAP_MODE_NC = [f"results/gap/library/{run}.nc" for run in sorted(GAP_PLAN)
               if GAP_PLAN[run]["effect"] in (BASELINE, REFINED)]
GAP_LIBRARY_MESH = {channel: GAP["library"].get(f"{channel}_mesh")
                    for channel in ("impact", "indentation")}


rule gap_confirm_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{GAP_LIBRARY_MESH[Case.from_key(w.case).channel]}.npz",
        report="results/gap/blind/{bcase}/report/gap_report.json",
    output:
        "results/gap/blind/{bcase}/confirm/{role}__{case}__{trial}.nc",
    params:
        impact=lambda w: GAP_IMPACT if w.case.startswith("impact_") else None,
        indentation=lambda w: (config["indentation"] if w.case.startswith("indentation_")
                               else None),
        library=lambda w: run_settings(GAP["library"], [Case.from_key(w.case).channel]),
        materials=GAP_MATERIALS,
        nuisance=GAP["nuisance"],
        source_hash=GAP_HASH,
    wildcard_constraints:
        role="|".join(GAP_CONFIRM_ROLES),
        case="|".join(re.escape(key) for key in GAP_CASE_KEYS),
        trial="|".join(sorted({re.escape(t) for ids in GAP_TRIALS.values() for t in ids})),
    log:
        "results/logs/gap/confirm/{bcase}/{role}__{case}__{trial}.log",
    benchmark:
        "results/benchmarks/gap/confirm/{bcase}/{role}__{case}__{trial}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=120,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_confirm_run.py"


rule gap_confirm:
    input:
        experiment="results/gap/blind/{bcase}/experiment",
        report="results/gap/blind/{bcase}/report/gap_report.json",
        runs=[f"results/gap/blind/{{bcase}}/confirm/{run}.nc" for run in GAP_CONFIRM_RUNS],
        mode_runs=GAP_MODE_NC,
    output:
        "results/gap/blind/{bcase}/report/fe_confirmation.json",
    params:
        experiment_dir=lambda w: f"results/gap/blind/{w.bcase}/experiment",
        split_compression=GAP["diagnosis"]["split_compression"],
        nuisance=GAP["nuisance"],
        emulator=emulator_options(GAP["library"]),
    log:
        "results/logs/gap/confirm/{bcase}.log",
    benchmark:
        "results/benchmarks/gap/confirm/{bcase}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_confirm.py"


rule gap_blind_summary:
    input:
        reports=[f"results/gap/blind/{name}/report/gap_report.json" for name in sorted(GAP_BLIND)],
        truths=[f"results/gap/blind/{name}/truth/truth.json" for name in sorted(GAP_BLIND)],
        confirmations=[f"results/gap/blind/{name}/report/fe_confirmation.json"
                       for name in sorted(GAP_BLIND)],
    output:
        table="results/tables/gap_blind.csv",
        confusion="results/tables/gap_blind_confusion.csv",
        thresholds="results/tables/gap_blind_thresholds.csv",
        figure=multiext("results/figures/gap_blind", ".png", ".pdf"),
        benchmark="results/tables/gap_benchmark.csv",
        strata="results/tables/gap_benchmark_strata.csv",
        reliability="results/tables/gap_benchmark_reliability.csv",
        brier="results/tables/gap_benchmark_brier.csv",
        benchmark_figure=multiext("results/figures/gap_benchmark", ".png", ".pdf"),
    params:
        cases=sorted(GAP_BLIND),
        threshold_sweep=GAP["blind"]["threshold_sweep"],
    log:
        "results/logs/gap/blind_summary.log",
    benchmark:
        "results/benchmarks/gap/blind_summary.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_blind_summary.py"


rule gap_paper:
    input:
        library=GAP_LIBRARY_NC,
        paper="data/paper/reported.csv",
    output:
        "results/tables/gap_paper.csv",
    params:
        # every candidate and, as the diagnosis ranks them, every pair
        models=model_names(GAP["candidates"], GAP["diagnosis"]["pairs"])[1:],
        nuisance=GAP["nuisance"],
        emulator=emulator_options(GAP["library"]),
        split_compression=GAP["diagnosis"]["split_compression"],
        max_compression=config["indentation"]["final_compression"],  # the experiments' range
        seed=GAP["diagnosis"]["seed"],
        **GAP["paper"],
    log:
        "results/logs/gap/paper.log",
    benchmark:
        "results/benchmarks/gap/paper.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_paper.py"
