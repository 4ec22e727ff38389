# Assembly: the reproduction table from every stage's rows (each stage appends its table to
# REPRODUCTION_PARTS in common.smk's namespace).


rule reproduction_table:
    input:
        parts=REPRODUCTION_PARTS,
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


STAGE_TARGETS.append("results/tables/reproduction.csv")
