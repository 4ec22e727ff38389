"""Cost, mass scaling and inertia of every indentation run: results/tables/indentation_runs.csv."""

import pandas as pd

from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.plan.indentation import run_summary

log = script_logging(snakemake.log[0])
df = pd.DataFrame([run_summary(name, read_netcdf(path))
                   for name, path in zip(snakemake.params.runs, snakemake.input)])
write_csv(df, snakemake.output[0])
log.info("\n%s", df.to_string())
