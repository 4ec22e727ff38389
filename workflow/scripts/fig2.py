"""Fig. 2: the impact set-up, drawn from the study mesh and the pellet dimensions."""

from cordsim.io import save_figure, script_logging
from cordsim.mesh import load
from cordsim.reporting.plots.setup import fig2
from cordsim.units import to_si

log = script_logging(snakemake.log[0])
p = snakemake.params
save_figure(fig2(load(snakemake.input.mesh),
                 pellet_face_areas=to_si("pellet_face_areas_mm2", p.pellet_face_areas_mm2),
                 pellet_names=list(p.pellet_names),
                 pellet_height=to_si("pellet_height_mm", p.pellet_height_mm),
                 pellet_mass=to_si("pellet_mass_g", p.pellet_mass_g)),
            snakemake.output[0])
log.info("wrote %s", list(snakemake.output))
