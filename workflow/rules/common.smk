# Shared by every stage: configuration validation, the simulation source hash, target lists.

from cordsim import JIT_SOURCES, source_hash
from cordsim.gap.jobs import SIMULATION_SOURCES as GAP_SIMULATION_SOURCES
from cordsim.config.validate import ConfigError, locate, type_command_line_values, validate_config
from cordsim.config.rules import check_consistency
from cordsim.reporting.plots import sources as plot_sources

# Fail before any job starts, with one line per offending key (key, value, allowed range), then
# one per broken cross-field rule (sums, orders, references to pellets, cases and meshes); the
# nested values of --config 'impact={velocity_m_s: 4.2}' typed first (Snakemake leaves strings).
# Each line is prefixed by the file that sets the key (config/config.yaml, the --configfile
# overlays in order, then --config).
type_command_line_values(config, workflow.config_settings.config)
try:
    validate_config(config, workflow.source_path("../schemas/config.schema.yaml"))
    check_consistency(config)
except ConfigError as err:
    raise locate(err, ["config/config.yaml", *workflow.config_settings.configfiles],
                 workflow.config_settings.config) from None

# --set-threads RULE=0 would reach numba.set_num_threads in the job: refuse it as the run starts
for _rule, _threads in workflow.resource_settings.overwrite_threads.items():
    _n = getattr(_threads, "raw", _threads)  # a Resource from the command line; expressions pass
    if isinstance(_n, int) and _n < 1:
        raise WorkflowError(f"--set-threads {_rule}={_n}: a rule needs threads >= 1")

NUMBA_WARMUP = "results/.warmup/numba.done"

# Source hashes, a param of each simulation rule: the sources its results depend on (solver,
# laws, and the scenario that builds the model and computes the outputs), so an edit reruns
# exactly the simulations it can change. The warm-up's is that of the compiled code, as the Numba
# cache directory's is (cordsim.JIT_SOURCES): every simulation takes the warm-up as input, so an
# edit that reran it would rerun them all.
_SOLVER = JIT_SOURCES  # the solver and the material laws
_SCENARIO = (*_SOLVER, "scenarios/common.py")
MATERIAL_HASH = source_hash(*_SOLVER, "fitting/fit.py")
# the impact case's modules (settings, model, run, its metrics; not cordsim.plan.impact: the plan
# reaches the runs as their params)
IMPACT_HASH = source_hash(*_SCENARIO, "scenarios/impact.py", "scenarios/impact_settings.py",
                          "scenarios/impact_model.py", "scenarios/impact_metrics.py",
                          "scenarios/metrics.py", "analysis")
# the indentation case's modules (settings, model, run, its metrics; not cordsim.plan.indentation
# nor cordsim.validation.indentation: the plan reaches the runs as their params, the comparison
# reads their results)
INDENTATION_HASH = source_hash(*_SCENARIO, "scenarios/indentation.py",
                               "scenarios/indentation_settings.py",
                               "scenarios/indentation_model.py",
                               "scenarios/indentation_metrics.py")
# the gap library's and the virtual experiments' sources, not the diagnosis modules (fit, stats,
# where, report ...): like every analysis rule the diagnoses follow their scripts, so an edit of
# those modules is rerun with --forcerun gap_diagnose_blind, and no simulation reruns for it
GAP_HASH = source_hash(*GAP_SIMULATION_SOURCES)
JIT_HASH = source_hash(*JIT_SOURCES)
# a figure rule's param: the hash of the plotting module that draws it and the plotting modules
# it imports (cordsim.reporting.plots.sources), so an edit there redraws exactly its figures (and no
# simulation)
PLOT_HASH = {name: source_hash(*plot_sources(name))
             for name in ("setup", "materials", "indentation", "impact", "studies")}

# Numba's on-disk cache: importing cordsim points it at .numba_cache/<JIT_HASH>.

STAGE_TARGETS = []
# each stage appends its results/tables/reproduction/<stage>.csv (rows:
# cordsim.validation.reproduction.row)
REPRODUCTION_PARTS = []


def study_targets():
    """Every final output of the included stages (each stage appends its own)."""
    return STAGE_TARGETS
