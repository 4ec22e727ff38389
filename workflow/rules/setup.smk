# Compile the Numba kernels once, before any fan-out, so parallel jobs hit the on-disk cache
# instead of compiling (and racing to write) the same kernels.


rule numba_warmup:
    output:
        touch(NUMBA_WARMUP),
    params:
        source_hash=COMMON.jit_hash,
    log:
        "results/logs/setup/numba_warmup.log",
    benchmark:
        "results/benchmarks/setup/numba_warmup.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/numba_warmup.py"
