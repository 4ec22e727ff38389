# Assembly: the reproduction table from every stage's rows (each stage's plan names its part;
# cordsim.plan.targets.Stages.reproduction_parts).

from cordsim.plan.targets import reproduction_stage

STAGES.add(reproduction_stage())


rule reproduction_table:
    input:
        parts=STAGES.reproduction_parts(),
        paper="data/paper/reported.csv",
        tolerances="data/paper/tolerances.csv",
    output:
        "results/tables/reproduction.csv",
    log:
        "results/logs/report/reproduction_table.log",
    benchmark:
        "results/benchmarks/report/reproduction_table.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/reproduction_table.py"
