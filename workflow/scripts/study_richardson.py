"""Mesh convergence of the impact case (Celik et al. 2008): results/tables/richardson.csv."""

from pathlib import Path

from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.data.paper import reported_value
from cordsim.studies.impact import richardson_rows

log = script_logging(snakemake.log[0])
p = snakemake.params
runs = {Path(path).stem: read_netcdf(path) for path in snakemake.input.runs}
df = richardson_rows(runs, p.members, p.safety_factor, p.asymptotic_tolerance,
                     reported_value("impact_mesh_difference_max", "0.8_0.4_0.2_mm"))
write_csv(df, snakemake.output[0])
log.info("wrote %s\n%s", snakemake.output[0], df.to_string(index=False))
