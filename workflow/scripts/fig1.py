"""Fig. 1: the indentation set-up, drawn from the study mesh and the indenter (its diameter from
the configured face area)."""

from cordsim.io import save_figure, script_logging
from cordsim.mesh import load
from cordsim.reporting.plots.setup import fig1, pellet_diameter
from cordsim.units import to_si

log = script_logging(snakemake.log[0])
p = snakemake.params
save_figure(fig1(load(snakemake.input.mesh),
                 indenter_diameter=pellet_diameter(to_si("indenter_face_area_mm2",
                                                         p.indenter_face_area_mm2)),
                 indenter_height=to_si("indenter_height_mm", p.indenter_height_mm)),
            snakemake.output[0])
log.info("wrote %s", list(snakemake.output))
