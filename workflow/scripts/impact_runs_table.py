"""Every impact run's results and cost in one table: results/tables/impact_runs.csv."""

import pandas as pd

from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.plan.impact import summary_row

log = script_logging(snakemake.log[0])
rows = [summary_row(run, read_netcdf(path))
        for run, path in zip(snakemake.params.runs, snakemake.input)]
write_csv(pd.DataFrame(rows), snakemake.output[0])
log.info("wrote %s (%d runs)", snakemake.output[0], len(rows))
