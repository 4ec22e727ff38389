# Gap stage: the sim-to-real gap diagnosis (docs/gap.md). A library of runs per effect
# (and the baseline), case and design point (cordsim.gap.library.plan names them
# <effect>__<case>__<d|v>_<k>: one job each), the emulators' check against the validation runs,
# the blind suite (virtual experiments with withheld effects on other meshes, each diagnosed
# without its truth, then scored), the paper's reported gap as evidence, and -- when a user has
# placed digitised curves in data/experimental/ -- their diagnosis (cordsim.plan.gap). Each job
# gets the impact / indentation section, and of gap.library the keys that runs of a channel read
# (cordsim.gap.library.RUN_SETTINGS), only for the channels of its cases (None or absent
# otherwise), so that a value of the other channel never reruns it.

from cordsim.plan.gap import EXAMPLE_TABLE, gap_plan

GAP = STAGES.add(gap_plan(config))


# a blind case's name, in every rule that has one (the Snakemake catalog's global constraint)
wildcard_constraints:
    bcase=GAP.blind_pattern,


rule gap_library_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: f"results/meshes/{GAP.library[w.run]['mesh']}.npz",
    output:
        "results/gap/library/{run}.nc",
    params:
        run=lambda w: w.run,
        case=lambda w: GAP.jobs[w.run]["case"],
        point=lambda w: GAP.jobs[w.run]["point"],
        impact=lambda w: GAP.jobs[w.run]["impact"],
        indentation=lambda w: GAP.jobs[w.run]["indentation"],
        library=lambda w: GAP.jobs[w.run]["library"],
        materials=lambda w: GAP.jobs[w.run]["materials"],
        source_hash=COMMON.gap_hash,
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
        GAP.library_files,
    output:
        directory(GAP.artifact),
    params:
        configuration=COMMON.config_files,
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
        GAP.reverify_files,
    output:
        "results/gap/library_reverified.json",
    params:
        library=GAP.artifact,
    log:
        "results/logs/gap/library_reverify.log",
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_library_reverify.py"


rule gap_emulator_check:
    input:
        GAP.library_files,
    output:
        "results/tables/gap_emulator.csv",
    params:
        nuisance=config["gap"]["nuisance"],
        emulator=GAP.emulator,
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
        GAP.library_files,
    output:
        matrix="results/tables/gap_discrimination.csv",
        recommendation="results/tables/gap_recommendation.csv",
    params:
        diagnosis=config["gap"]["diagnosis"],
        candidates=config["gap"]["candidates"],
        nuisance=config["gap"]["nuisance"],
        emulator=GAP.emulator,
        discrimination=config["gap"]["discrimination"],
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
        impact_mesh=GAP.virtual_impact_mesh,
        indentation_mesh=GAP.virtual_indentation_mesh,
    output:
        experiment=directory("results/gap/blind/{bcase}/experiment"),
        truth="results/gap/blind/{bcase}/truth/truth.json",
    params:
        name=lambda w: w.bcase,
        effects=lambda w: GAP.blind[w.bcase]["effects"],
        seed=lambda w: GAP.blind[w.bcase]["seed"],
        cases=config["gap"]["cases"],
        nuisance=config["gap"]["nuisance"],
        virtual=config["gap"]["virtual"],
        impact=GAP.virtual_impact,
        indentation=GAP.virtual_indentation,
        library=GAP.virtual_library,
        materials=GAP.materials,
        source_hash=COMMON.gap_hash,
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


rule gap_diagnose_blind:
    input:
        experiment="results/gap/blind/{bcase}/experiment",  # never the truth/ folder
        library=GAP.library_files,
    output:
        json="results/gap/blind/{bcase}/report/gap_report.json",
        other=GAP.blind_report_files,
    params:
        experiment_dir=lambda w: f"results/gap/blind/{w.bcase}/experiment",
        **GAP.diagnosis_params,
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
        curves=GAP.user_curves,
        library=GAP.library_files,
    output:
        json="results/gap/experimental/gap_report.json",
        other=GAP.experimental_report_files,
    params:
        experiment_dir="data/experimental",
        **GAP.diagnosis_params,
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


# The default run's gap stage (gap.example): the shipped example folder, virtual trials with a
# known hidden effect, diagnosed through the shipped library, and the answer beside the truth
rule gap_example:
    input:
        curves=GAP.example["curves"],
        truth=GAP.example["truth"],
        library=GAP.example["library_files"],
    output:
        json="results/gap/example/gap_report.json",
        other=GAP.example["report_files"],
        table=EXAMPLE_TABLE,
    params:
        # the folders, from the files they hold (the curves lie in <folder>/impact/)
        experiment_dir=lambda w, input: os.path.dirname(os.path.dirname(input.curves[0])),
        library=lambda w, input: os.path.dirname(input.library[0]),
    log:
        "results/logs/gap/example.log",
    benchmark:
        "results/benchmarks/gap/example.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/gap_example.py"


# The finite-element model as the judge of each blind diagnosis (cordsim.gap.confirm): its
# baseline and best candidate simulated at their fitted values on every trial of the data
# (each its own specimen), on the library's meshes; the gap before and after from those runs
rule gap_confirm_run:
    input:
        warmup=NUMBA_WARMUP,
        mesh=lambda w: GAP.confirm[w.case]["mesh"],
        report="results/gap/blind/{bcase}/report/gap_report.json",
    output:
        "results/gap/blind/{bcase}/confirm/{role}__{case}__{trial}.nc",
    params:
        impact=lambda w: GAP.confirm[w.case]["impact"],
        indentation=lambda w: GAP.confirm[w.case]["indentation"],
        library=lambda w: GAP.confirm[w.case]["library"],
        materials=GAP.materials,
        nuisance=config["gap"]["nuisance"],
        source_hash=COMMON.gap_hash,
    wildcard_constraints:
        role=GAP.role_pattern,
        case=GAP.case_pattern,
        trial=GAP.trial_pattern,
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
        runs=GAP.confirm_files,
        mode_runs=GAP.mode_files,
    output:
        "results/gap/blind/{bcase}/report/fe_confirmation.json",
    params:
        experiment_dir=lambda w: f"results/gap/blind/{w.bcase}/experiment",
        split_compression=config["gap"]["diagnosis"]["split_compression"],
        nuisance=config["gap"]["nuisance"],
        emulator=GAP.emulator,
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
        reports=GAP.blind_reports,
        truths=GAP.blind_truths,
        confirmations=GAP.blind_confirmations,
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
        cases=GAP.blind_names,
        threshold_sweep=config["gap"]["blind"]["threshold_sweep"],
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
        library=GAP.library_files,
        paper="data/paper/reported.csv",
    output:
        "results/tables/gap_paper.csv",
    params:
        # every candidate and, as the diagnosis ranks them, every pair
        models=GAP.paper_models,
        nuisance=config["gap"]["nuisance"],
        emulator=GAP.emulator,
        split_compression=config["gap"]["diagnosis"]["split_compression"],
        max_compression=config["indentation"]["final_compression"],  # the experiments' range
        seed=config["gap"]["diagnosis"]["seed"],
        **config["gap"]["paper"],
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
