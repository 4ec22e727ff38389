"""Uniaxial single-element response of one material at each configured rate (Figs 4-5)."""

import numba

from cordsim.fitting.fit import rate_sweep, single_element_response
from cordsim.io import script_logging, write_netcdf

log = script_logging(snakemake.log[0])
numba.set_num_threads(snakemake.threads)
p = snakemake.params
ds = rate_sweep(single_element_response, p.spec, p.rates_per_s, p.final_strain, p.n_steps)
ds.attrs.update(spec=dict(p.spec), source_hash=p.source_hash, n_steps=p.n_steps,
                forward_model="single_element")
write_netcdf(ds, snakemake.output[0])
log.info("wrote %s at rates %s", snakemake.output[0], p.rates_per_s)
