"""The configuration's library, stamped, as the shipped copy: data/gap_library/<artifact>/."""

from cordsim.gap import shipped
from cordsim.io import script_logging
from cordsim.reporting.report import git_commit

log = script_logging(snakemake.log[0])
manifest = shipped.write(snakemake.input, snakemake.output[0], snakemake.config,
                         snakemake.params.configuration, git_commit())
log.info("wrote %s: %d runs, %.0f s of simulation", snakemake.output[0], len(manifest["runs"]),
         manifest["simulation_wall_time_s"])
