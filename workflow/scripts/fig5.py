"""Fig. 5: pia single-element tension (Table 1; our fit) against the data."""

import json
from pathlib import Path

from cordsim.data.experimental import read_curve
from cordsim.fitting.fit import Curve
from cordsim.io import read_netcdf, save_figure, script_logging
from cordsim.reporting.plots.materials import fig5

log = script_logging(snakemake.log[0])
root = Path(snakemake.input.schema).parents[1]  # data/experimental
curves = [Curve.from_frame(read_curve(path, "pia_tension", root), Path(path).name)
          for path in snakemake.input.curves]
fit = json.loads(Path(snakemake.input.fit).read_text())
save_figure(fig5(curves, read_netcdf(snakemake.input.table1),
                 read_netcdf(snakemake.input.model), [c["r2"] for c in fit["curves"]]),
            snakemake.output[0])
log.info("wrote %s", snakemake.output)
