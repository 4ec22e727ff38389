"""A virtual experiment of the blind suite (hidden effects): results/gap/blind/<case>/experiment
(trials, labelled virtual) and .../truth/truth.json (never an input of the diagnosis)."""

from pathlib import Path

import numba

from cordsim.gap.library import cases
from cordsim.gap.virtual_experiment import VirtualSettings, generate
from cordsim.io import script_logging
from cordsim.mesh import load

log = script_logging(snakemake.log[0])
numba.set_num_threads(snakemake.threads)
p = snakemake.params
meshes = {"impact": load(snakemake.input.impact_mesh)}
indentation_mesh = snakemake.input.get("indentation_mesh") or []  # [] without that channel
if indentation_mesh:
    meshes["indentation"] = load(indentation_mesh if isinstance(indentation_mesh, str)
                                 else indentation_mesh[0])
out = Path(snakemake.output.truth).parents[1]
truth = generate(out, p.effects, p.seed, cases(p.cases), meshes, p.materials, p.impact,
                 p.indentation, p.library, {k: tuple(v) for k, v in p.nuisance.items()},
                 VirtualSettings.from_config(p.virtual))
log.info("%s: %s, %d specimens", p.name, truth["label"], len(truth["trials"]))
