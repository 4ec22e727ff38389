"""Fig. 4: cord single-element responses (Table 1, both readings; our fit) against the data."""

import json
from pathlib import Path

from cordsim.data.experimental import read_curve
from cordsim.fitting.fit import Curve
from cordsim.io import read_netcdf, save_figure, script_logging
from cordsim.reporting.plots.materials import fig4

log = script_logging(snakemake.log[0])
root = Path(snakemake.input.schema).parents[1]  # data/experimental
curves = [Curve.from_frame(read_curve(path, "cord_compression", root), Path(path).name)
          for path in snakemake.input.curves]
table1 = {reading: read_netcdf(path)
          for reading, path in zip(snakemake.params.readings, snakemake.input.table1)}
fit = json.loads(Path(snakemake.input.fit).read_text())
r2 = {c["strain_rate_per_s"]: c["r2"] for c in fit["curves"]}
save_figure(fig4(curves, table1, snakemake.params.default_reading,
                 read_netcdf(snakemake.input.model), r2), snakemake.output[0])
log.info("wrote %s", snakemake.output)
