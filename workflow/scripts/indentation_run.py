"""One indentation run (preload, then constant-velocity indentation) -> indentation/<run>.nc."""

import numba

from cordsim.io import script_logging, write_netcdf
from cordsim.mesh import load
from cordsim.plan.indentation import run_summary
from cordsim.scenarios.indentation import run_indentation
from cordsim.scenarios.indentation_settings import IndentationSetup

log = script_logging(snakemake.log[0])
numba.set_num_threads(snakemake.threads)
p = snakemake.params
setup = IndentationSetup.from_config(p.setup)
ds = run_indentation(load(snakemake.input.mesh), p.materials, setup, progress=False)
ds.attrs.update(run=p.run, source_hash=p.source_hash, threads=snakemake.threads)
write_netcdf(ds, snakemake.output[0])
log.info("%s", run_summary(p.run, ds))
