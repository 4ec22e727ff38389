"""One study figure: fig3 (trajectory phases and average), fig10 (pia) or fig11 (velocity)."""

from pathlib import Path

from cordsim.data.experimental import read_curve
from cordsim.io import read_netcdf, save_figure, script_logging
from cordsim.reporting.plots import studies as plots

log = script_logging(snakemake.log[0])
p = snakemake.params
runs = {Path(path).stem: read_netcdf(path) for path in snakemake.input.runs}
curves = [read_curve(path, "impact") for path in snakemake.input.curves]
draw = {"fig3": plots.fig3, "fig10": plots.fig10, "fig11": plots.fig11}[p.figure]
fig = draw(runs, p.members, p.pia, curves, p.reading)
save_figure(fig, snakemake.output[0])
log.info("wrote %s from %d runs and %d digitised trials", snakemake.output[0], len(runs),
         len(curves))
