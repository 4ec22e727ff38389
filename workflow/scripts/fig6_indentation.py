"""Fig. 6: force vs compression at the three rates, both QLV readings, digitised data if any."""

from pathlib import Path

from cordsim.data.experimental import read_curve
from cordsim.io import read_netcdf, save_figure, script_logging
from cordsim.data.paper import reported_value
from cordsim.reporting.plots.indentation import fig6

log = script_logging(snakemake.log[0])
p = snakemake.params
runs = {(rate, reading): read_netcdf(path)
        for (rate, reading), path in zip(p.run_keys, snakemake.input.runs)}
curves = [read_curve(path, "indentation") for path in snakemake.input.curves]
# the paper: model stiffer than experiment above this compression (a fraction)
divergence = reported_value("indentation_divergence_onset_compression", "all_rates",
                            directory=Path(snakemake.input.paper).parent)
save_figure(fig6(runs, p.default_reading, curves, divergence), snakemake.output[0])
log.info("wrote %s (%d experimental curves)", snakemake.output, len(curves))
