"""The material rows of the reproduction table (fit quality and Table 1, paper vs fitted)."""

from pathlib import Path

import pandas as pd

from cordsim.fitting.table1 import reproduction_rows
from cordsim.io import script_logging, write_csv
from cordsim.validation.reproduction import table

log = script_logging(snakemake.log[0])
table1 = pd.read_csv(snakemake.input.table1, keep_default_na=False, na_values=[""])
rows = reproduction_rows(table1, Path(snakemake.input.paper_reported).parent)
write_csv(table(rows), snakemake.output[0])
log.info("%d material reproduction rows", len(rows))
