"""The gap diagnosis of one experiment folder: gap_report.json, gap_report.md and figures."""

from pathlib import Path

from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.pipeline import diagnose_dir, read_library
from cordsim.io import script_logging

log = script_logging(snakemake.log[0])
p = snakemake.params
library = read_library(snakemake.input.library)
settings = DiagnosisSettings.from_config(p.diagnosis, p.candidates)
rep = diagnose_dir(p.experiment_dir, Path(snakemake.output.json).parent, library, settings,
                   {k: tuple(v) for k, v in p.nuisance.items()}, p.emulator)
log.info("cause: %s (%s)", rep.cause, rep.cause_reason)
