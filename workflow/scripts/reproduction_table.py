"""Concatenate the stages' reproduction rows into results/tables/reproduction.csv, with a row
for every reported number no stage wrote (saying why), each row judged against its tolerance."""

from cordsim.io import script_logging, write_csv
from cordsim.data.paper import load_table
from cordsim.validation.reproduction import combine, complete, judge

log = script_logging(snakemake.log[0])
df = judge(complete(combine(snakemake.input.parts), load_table("reported")),
           load_table("tolerances"))
write_csv(df, snakemake.output[0])
log.info("%d rows from %d stage tables", len(df), len(snakemake.input.parts))
