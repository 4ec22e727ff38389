"""The default run's gap stage: the shipped example folder diagnosed through the shipped library
(gap_report.json, .md and figures), and its answer beside the truth (results/tables/
gap_example.csv)."""

import json
from pathlib import Path

from cordsim.gap.example import truth_table
from cordsim.gap.pipeline import diagnose_through
from cordsim.io import script_logging, write_csv

log = script_logging(snakemake.log[0])
p = snakemake.params
rep = diagnose_through(p.experiment_dir, Path(snakemake.output.json).parent, p.library)
with open(snakemake.input.truth) as fh:
    table = truth_table(rep, json.load(fh))
write_csv(table, snakemake.output.table)
log.info("example: answer %s, truth %s", rep.answer.label, table.truth.iloc[0])
