"""The paper's reported gap as evidence: results/tables/gap_paper.csv (which candidates can
produce it, with what parameters; through the library's emulators)."""

from pathlib import Path

import pandas as pd

from cordsim.gap import paper_gap
from cordsim.gap.diagnose import emulators_from_library
from cordsim.gap.pipeline import read_library
from cordsim.gap.space import fixed_nuisances
from cordsim.io import script_logging, write_csv

log = script_logging(snakemake.log[0])
p = snakemake.params
nuisance = {k: tuple(v) for k, v in p.nuisance.items()}
library = read_library(snakemake.input.library)
ems, _ = emulators_from_library(library, nuisance, **p.emulator)
rows = paper_gap.assess(ems, p.models, fixed_nuisances(nuisance),
                        paper_gap.targets(Path(snakemake.input.paper).parent), p.n_search,
                        p.seed, p.ratio_tolerance, p.split_compression, p.force_tolerance,
                        p.max_compression)
df = pd.DataFrame([{**{k: v for k, v in r.items() if k != "parameters"},
                    "parameters": ";".join(f"{k}={v:.4g}" for k, v in r["parameters"].items())}
                   for r in rows])
write_csv(df, snakemake.output[0])
log.info("consistent with the reported gap: %s", list(df.model[df.consistent]))
