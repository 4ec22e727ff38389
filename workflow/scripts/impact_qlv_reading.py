"""Both QLV readings against the paper's compressions and area reductions:
results/tables/qlv_reading.csv (the reading with the smaller mean |rel_diff| reproduces it)."""

import pandas as pd

from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.data.paper import reported_value
from cordsim.validation.impact import reading_comparison

log = script_logging(snakemake.log[0])
runs = {run: read_netcdf(path) for run, path in zip(snakemake.params.runs, snakemake.input.runs)}
paper = {(q, f"pellet_{ds.attrs['pellet']}"): reported_value(q, f"pellet_{ds.attrs['pellet']}")
         for ds in runs.values()
         for q in ("transverse_compression", "cross_section_area_reduction")}
df = pd.DataFrame(reading_comparison(runs, paper))
write_csv(df, snakemake.output[0])
log.info("%s", df[df.quantity == "mean_abs_rel_diff"].to_string(index=False))
