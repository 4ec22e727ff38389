"""Which candidates the library's cases tell apart, and which added case would:
results/tables/gap_discrimination.csv and gap_recommendation.csv (cordsim.gap.discrimination)."""

from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.discrimination import from_library
from cordsim.gap.pipeline import read_library
from cordsim.gap.space import nuisance_bounds
from cordsim.io import script_logging, write_csv

log = script_logging(snakemake.log[0])
p = snakemake.params
d = p.discrimination
settings = DiagnosisSettings.from_config(p.diagnosis, p.candidates)
table, rec = from_library(read_library(snakemake.input), nuisance_bounds(p.nuisance), p.emulator,
                          settings, d["noise_rel"], d["n_draws"], d["seed"], d["required"])
write_csv(table, snakemake.output.matrix)
write_csv(rec, snakemake.output.recommendation)
log.info("%d pairs not separable on %s; %d of them by an added case", len(rec),
         "+".join(settings.calibration), int((rec["protocol"] != "none").sum()))
