"""One finite-element run of a blind diagnosis's baseline or best candidate at its fitted values
for one trial (cordsim.gap.confirm): results/gap/blind/<case>/confirm/<role>__<case>__<trial>.nc."""

import numba

from cordsim.gap import report as gap_report
from cordsim.gap.confirm import model_of, run_point
from cordsim.gap.library import Case, run_case
from cordsim.gap.space import nuisance_bounds
from cordsim.io import script_logging, write_netcdf
from cordsim.mesh import load

log = script_logging(snakemake.log[0])
numba.set_num_threads(snakemake.threads)
p, w = snakemake.params, snakemake.wildcards
report = gap_report.read(snakemake.input.report)
trial = f"{w.case}#{w.trial}"
point = run_point(report, w.role, trial, nuisance_bounds(p.nuisance))
ds = run_case(Case.from_key(w.case), load(snakemake.input.mesh), p.materials, point, p.impact,
              p.indentation, p.library)
ds.attrs.update(role=w.role, model=model_of(report, w.role), source_hash=p.source_hash,
                threads=snakemake.threads)
write_netcdf(ds, snakemake.output[0])
log.info("%s %s (%s) at %s: %.1f s", w.role, trial, model_of(report, w.role), point,
         ds.attrs["wall_time_s"])
