"""The emulators against the library's validation runs: results/tables/gap_emulator.csv."""

import pandas as pd

from cordsim.gap.diagnose import emulators_from_library
from cordsim.gap.pipeline import read_library
from cordsim.io import script_logging, write_csv

log = script_logging(snakemake.log[0])
p = snakemake.params
library = read_library(snakemake.input)
_, checks = emulators_from_library(library, {k: tuple(v) for k, v in p.nuisance.items()},
                                   **p.emulator)
rows = [{"emulator": k, "n_train": v["n_train"], "n_validation": v["n_runs"], "kind": v["kind"],
         "scales": " ".join(f"{x:g}" for x in v["scales"]),
         "rms_error_rel_peak": v["rms_rel"], "max_error_rel_peak": v["max_rel"],
         "loo_rms_error_rel_peak": v["loo_rms_rel"], "loo_max_error_rel_peak": v["loo_max_rel"],
         "source": "virtual (simulation library)"} for k, v in sorted(checks.items())]
write_csv(pd.DataFrame(rows), snakemake.output[0])
log.info("wrote %s (%d emulators)", snakemake.output[0], len(rows))
