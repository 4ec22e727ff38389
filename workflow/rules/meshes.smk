# Meshes stage: Gmsh all-hex O-grid cord-pia meshes for both validation cases, every
# mesh size, each as .msh + compact .npz, and the quality table results/meshes/quality.csv.
# Mesh names: <case>_h<element size mm>_t<pia thickness mm>_<symmetry> (cordsim.mesh.spec);
# scenario stages take f"results/meshes/{name}.npz" for a name in MESHES.catalogue
# (cordsim.plan.meshes).

from cordsim.plan.meshes import meshes_plan

MESHES = STAGES.add(meshes_plan(config))


rule build_mesh:
    output:
        msh="results/meshes/{mesh}.msh",
        npz="results/meshes/{mesh}.npz",
        quality="results/meshes/quality/{mesh}.csv",
    params:
        spec=lambda wildcards: MESHES.catalogue[wildcards.mesh],
        quality_bar=config["meshes"]["quality_bar"],
    wildcard_constraints:
        mesh=MESHES.name_pattern,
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
        MESHES.quality_tables,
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
