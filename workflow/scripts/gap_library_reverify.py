"""The shipped library's sample rerun by this checkout, compared bit for bit: the manifest is
restamped (or the job fails saying to rebuild); the check's record in
results/gap/library_reverified.json."""

import json

from cordsim.gap import shipped
from cordsim.io import script_logging
from cordsim.reporting.report import git_commit

log = script_logging(snakemake.log[0])
manifest = shipped.reverify(snakemake.params.library, snakemake.input, snakemake.config,
                            git_commit())
with open(snakemake.output[0], "w") as fh:
    json.dump(manifest["verified"][-1], fh, indent=1)
log.info("%s: %d runs the same with code %s; restamped", snakemake.params.library,
         len(snakemake.input), manifest["code"])
