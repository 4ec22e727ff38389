"""Write virtual (Table 1 + noise) curves in the experimental CSV schema, one file per rate."""

import numba

from cordsim.fitting.fit import single_element_response
from cordsim.io import script_logging, write_csv
from cordsim.fitting.virtual_curves import virtual_curves

log = script_logging(snakemake.log[0])
numba.set_num_threads(snakemake.threads)
p = snakemake.params
frames = virtual_curves(single_element_response, p.spec, p.rates_per_s, p.final_strain,
                        p.virtual["n_points"], p.virtual["noise_fraction"], p.virtual["seed"],
                        p.n_steps)
for (rate, df), path in zip(frames.items(), snakemake.output):
    write_csv(df, path)
    log.info("virtual curve %g /s -> %s (%d points)", rate, path, len(df))
