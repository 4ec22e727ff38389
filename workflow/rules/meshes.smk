# Meshes stage: Gmsh all-hex O-grid cord-pia meshes for both validation cases, every
# mesh size, each as .msh + compact .npz, and the quality table results/meshes/quality.csv.
# Mesh names: <case>_h<element size mm>_t<pia thickness mm>_<symmetry> (cordsim.mesh.spec).

import re

from cordsim.mesh.spec import catalogue

MESH_CFG = config["meshes"]
# mesh name -> its flat, unit-suffixed parameters; scenario stages take
# f"results/meshes/{name}.npz" for a name in MESHES (cordsim.mesh.spec names them)
MESHES = catalogue(MESH_CFG)

STAGE_TARGETS.extend([
    "results/meshes/quality.csv",
    *expand("results/meshes/{mesh}.{ext}", mesh=sorted(MESHES), ext=["npz", "msh"]),
])


rule build_mesh:
    output:
        msh="results/meshes/{mesh}.msh",
        npz="results/meshes/{mesh}.npz",
        quality="results/meshes/quality/{mesh}.csv",
    params:
        spec=lambda wildcards: MESHES[wildcards.mesh],
        quality_bar=MESH_CFG["quality_bar"],
    wildcard_constraints:
        mesh="|".join(re.escape(name) for name in sorted(MESHES)),
    log:
        "results/logs/meshes/{mesh}.log",
    benchmark:
        "results/benchmarks/meshes/{mesh}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/build_mesh.py"


rule mesh_quality_table:
    input:
        expand("results/meshes/quality/{mesh}.csv", mesh=sorted(MESHES)),
    output:
        "results/meshes/quality.csv",
    log:
        "results/logs/meshes/quality_table.log",
    benchmark:
        "results/benchmarks/meshes/quality_table.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/mesh_quality_table.py"
