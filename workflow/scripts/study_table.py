"""One study's runs side by side (results, cost): results/tables/<study>_study.csv."""

from pathlib import Path

from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.studies.impact import study_table

log = script_logging(snakemake.log[0])
p = snakemake.params
runs = {Path(path).stem: read_netcdf(path) for path in snakemake.input}
df = study_table(runs, p.members, p.pia)
write_csv(df, snakemake.output[0])
log.info("wrote %s\n%s", snakemake.output[0], df.to_string(index=False))
