"""Mesh study: force at 10-50% compression per mesh: results/tables/indentation_convergence.csv."""

from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.plan.indentation import convergence_table

log = script_logging(snakemake.log[0])
runs = {ds.attrs["element_size_mm"]: ds for ds in map(read_netcdf, snakemake.input)}
df = convergence_table(runs, snakemake.params.compressions)
write_csv(df, snakemake.output[0])
log.info("\n%s", df.to_string())
