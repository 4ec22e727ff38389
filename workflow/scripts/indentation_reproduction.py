"""This case's rows of the reproduction table: results/tables/reproduction/indentation.csv."""

from pathlib import Path

from cordsim.data.experimental import read_curve
from cordsim.io import read_netcdf, script_logging, write_csv
from cordsim.data.paper import reported_value
from cordsim.validation.indentation import reproduction_rows
from cordsim.validation.reproduction import table

log = script_logging(snakemake.log[0])
p = snakemake.params
runs = {rate: read_netcdf(path) for rate, path in zip(p.rates, snakemake.input.runs)}
curves = [read_curve(path, "indentation") for path in snakemake.input.curves]
paper_dir = Path(snakemake.input.paper).parent
paper = {q: 100.0 * reported_value(q, case, directory=paper_dir)
         for q, case in p.quantities.items()}
df = table(reproduction_rows(runs, curves, paper))
write_csv(df, snakemake.output[0])
log.info("\n%s", df.to_string())
