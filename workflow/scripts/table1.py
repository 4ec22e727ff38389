"""Table 1, fitted vs paper, with R^2 and RMSE per curve and the data source."""

import json
from pathlib import Path

from cordsim.fitting.table1 import comparison_table
from cordsim.io import script_logging, write_csv

log = script_logging(snakemake.log[0])
fits = {part: json.loads(Path(path).read_text())
        for part, path in zip(snakemake.params.parts, snakemake.input.fits)}
paper_dir = Path(snakemake.input.paper_materials).parent
table = comparison_table(fits, dict(snakemake.params.truth), paper_dir)
write_csv(table, snakemake.output[0])
log.info("table1: %d rows", len(table))
