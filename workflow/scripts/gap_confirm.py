"""A blind diagnosis's gap before and after from finite-element runs at the fitted values
(cordsim.gap.confirm): results/gap/blind/<case>/report/fe_confirmation.json."""

from pathlib import Path

from cordsim.gap import report as gap_report
from cordsim.gap.confirm import confirmation
from cordsim.gap.diagnose import emulators_from_library
from cordsim.gap.pipeline import read_library
from cordsim.gap.space import REFINED, nuisance_bounds
from cordsim.gap.trials import read_experiment
from cordsim.io import read_netcdf, script_logging, write_json

log = script_logging(snakemake.log[0])
p = snakemake.params
report = gap_report.read(snakemake.input.report)
curves = {}
for f in snakemake.input.runs:  # <role>__<case>__<trial>.nc: the run of trial <case>#<trial>
    role, case, trial = Path(f).stem.split("__")
    ds = read_netcdf(f)
    curves[(role, f"{case}#{trial}")] = (ds.x.values, ds.y.values)
ems, _ = emulators_from_library(read_library(snakemake.input.mode_runs),
                                nuisance_bounds(p.nuisance), **p.emulator)
modes = {case: em for (effect, case), em in ems.items() if effect == REFINED}
out = confirmation(read_experiment(p.experiment_dir), report, curves, modes,
                   p.split_compression)
write_json(out, snakemake.output[0])
log.info("%s: %s", out["model"], {k: v for k, v in out.items() if k in ("calibration",
                                                                         "held_out")})
