"""The impact case's rows of the reproduction table: results/tables/reproduction/impact.csv."""

import pandas as pd

from cordsim.data.experimental import read_curve
from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.validation.reproduction import table
from cordsim.validation.impact import reproduction_rows

log = script_logging(snakemake.log[0])
inp = snakemake.input
runs = {run: read_netcdf(path) for run, path in zip(snakemake.params.runs, inp.runs)}
curves = [read_curve(path, "impact") for path in inp.curves]
quality = pd.read_csv(inp.mesh_quality).iloc[0]
df = table(reproduction_rows(runs, curves, quality))
write_csv(df, snakemake.output[0])
log.info("wrote %s (%d digitised trials)\n%s", snakemake.output[0], len(curves),
         df.to_string(index=False))
