"""One impact figure (fig7, fig8, fig9, fig12 or fig13) from the default-reading runs."""

from cordsim.data.experimental import read_curve
from cordsim.io import read_netcdf, save_figure, script_logging
from cordsim.data.paper import reported_value
from cordsim.reporting.plots import impact as plots

log = script_logging(snakemake.log[0])
p = snakemake.params
runs = {run: read_netcdf(path) for run, path in zip(p.runs, snakemake.input.runs)}
curves = [read_curve(path, "impact") for path in snakemake.input.curves]
pellets = [ds.attrs["pellet"] for ds in runs.values()]
if p.figure == "fig7":
    fig = plots.fig7(runs, curves, p.reading)
elif p.figure == "fig8":
    rel = {n: reported_value("max_deformation_rel_diff", f"pellet_{n}") for n in pellets}
    fig = plots.fig8(runs, curves, rel, p.reading)
elif p.figure == "fig9":
    fig = plots.fig9(runs, curves, p.reading)
elif p.figure == "fig12":
    frac = {n: reported_value("cord_volume_fraction_above_77.22_per_s", f"pellet_{n}")
            for n in pellets}
    fig = plots.fig12(runs, frac, p.rate_threshold_per_s, p.reading)
else:
    fig = plots.fig13(runs, p.reading)
save_figure(fig, snakemake.output[0])
log.info("wrote %s from %s", snakemake.output[0], list(runs))
