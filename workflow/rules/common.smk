# Shared by every stage: the checks before the DAG (cordsim.config.workflow), the simulation
# source hashes (cordsim.plan.common) and the registry of the stages' plans
# (cordsim.plan.targets). Numba's on-disk cache: importing cordsim points it at
# .numba_cache/<COMMON.jit_hash>.

from cordsim.config.workflow import check_start
from cordsim.plan.common import NUMBA_WARMUP, common_plan
from cordsim.plan.targets import Stages
from cordsim.reporting.plots import sources as plot_sources

# Fail before any job starts, with one line per offending key (key, value, allowed range), then
# one per broken cross-field rule, each prefixed by the file that sets the key; and for a rule
# given --set-threads RULE=0.
check_start(config, workflow.source_path("../schemas/config.schema.yaml"),
            workflow.config_settings.configfiles, workflow.config_settings.config,
            workflow.resource_settings.overwrite_threads)

COMMON = common_plan(workflow.configfiles, workflow.overwrite_configfiles, plot_sources)

# each stage file adds its plan: its targets, its reproduction rows, the impact runs it plans
STAGES = Stages()
