"""An LS-DYNA keyword deck of one impact validation run: results/lsdyna/impact_<pellet>.k."""

from cordsim.io import script_logging
from cordsim.mesh import load
from cordsim.scenarios.deck import ImpactCase, write_deck

log = script_logging(snakemake.log[0])
p = snakemake.params
write_deck(load(snakemake.input.mesh), p.materials, ImpactCase.from_config(p.section, p.pellet),
           snakemake.output[0])
log.info("wrote %s (pellet %s, run %s)", snakemake.output[0], p.pellet, p.run)
