"""Compile every cached Numba kernel once (the warm-up rule before the fan-out)."""

from cordsim.io import script_logging
from cordsim.plan.warmup import compile_kernels

log = script_logging(snakemake.log[0])
log.info("compiled: %s", ", ".join(compile_kernels()))
