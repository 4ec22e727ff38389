"""Mass-scaling check: scaled run vs a run with less scaling at the checkpoint compression."""

import pandas as pd

from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.plan.indentation import mass_scaling_check

log = script_logging(snakemake.log[0])
row = mass_scaling_check(read_netcdf(snakemake.input.scaled),
                         read_netcdf(snakemake.input.reference), snakemake.params.checkpoint)
write_csv(pd.DataFrame([row]), snakemake.output[0])
log.info("%s", row)
