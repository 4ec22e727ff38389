"""The studies' rows of the reproduction table: results/tables/reproduction/studies.csv."""

import pandas as pd

from cordsim.data.experimental import read_curve
from cordsim.io import script_logging, write_csv
from cordsim.validation.reproduction import table
from cordsim.studies.impact import reproduction_rows

log = script_logging(snakemake.log[0])
inp = snakemake.input
curves = [read_curve(path, "impact") for path in inp.curves]
quality = pd.concat([pd.read_csv(path) for path in inp.pia_meshes], ignore_index=True)
df = table(reproduction_rows(pd.read_csv(inp.richardson), pd.read_csv(inp.pia), curves,
                             quality))
write_csv(df, snakemake.output[0])
log.info("wrote %s\n%s", snakemake.output[0], df.to_string(index=False))
