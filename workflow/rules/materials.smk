# Materials stage: single-element responses of the Table 1 models, the material fits
# (on digitised curves in data/experimental/ when present, otherwise on virtual curves generated
# from Table 1 and labelled virtual), Table 1 fitted vs paper, and Figs 4-5
# (cordsim.plan.materials).

from cordsim.plan.materials import KIND, materials_plan

MATERIALS = STAGES.add(materials_plan(config))


wildcard_constraints:
    reading=MATERIALS.reading_pattern,
    part=MATERIALS.part_pattern,


rule virtual_cord_curves:
    input:
        NUMBA_WARMUP,
    output:
        MATERIALS.virtual_curves["cord"],
    params:
        spec=config["materials"]["cord"],
        rates_per_s=config["single_element"]["cord_rates_per_s"],
        final_strain=config["single_element"]["cord_final_strain"],
        virtual=config["fitting"]["virtual"],
        n_steps=config["single_element"]["n_steps"],
        source_hash=COMMON.material_hash,
    log:
        "results/logs/materials/virtual_cord_curves.log",
    benchmark:
        "results/benchmarks/materials/virtual_cord_curves.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/virtual_curves.py"


rule virtual_pia_curves:
    input:
        NUMBA_WARMUP,
    output:
        MATERIALS.virtual_curves["pia"],
    params:
        spec=config["materials"]["pia"],
        rates_per_s=[config["single_element"]["pia_rate_per_s"]],
        final_strain=config["single_element"]["pia_final_strain"],
        virtual=config["fitting"]["virtual"],
        n_steps=config["single_element"]["n_steps"],
        source_hash=COMMON.material_hash,
    log:
        "results/logs/materials/virtual_pia_curves.log",
    benchmark:
        "results/benchmarks/materials/virtual_pia_curves.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/virtual_curves.py"


rule fit_material:
    input:
        warmup=NUMBA_WARMUP,
        curves=lambda w: MATERIALS.curves[w.part],
        schema=lambda w: MATERIALS.schemas[w.part],
    output:
        fit="results/fits/{part}.json",
        model="results/fits/{part}_model.nc",
    params:
        part=lambda w: w.part,
        kind=lambda w: KIND[w.part],
        spec=lambda w: config["materials"][w.part],
        fitting=config["fitting"],
        source_hash=COMMON.material_hash,
    log:
        "results/logs/materials/fit_{part}.log",
    benchmark:
        "results/benchmarks/materials/fit_{part}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/fit_material.py"


rule single_element_cord:
    input:
        NUMBA_WARMUP,
    output:
        "results/single_element/cord_{reading}.nc",
    params:
        # the cord spec with its QLV reading replaced: both readings are written
        spec=lambda w: MATERIALS.cord_specs[w.reading],
        rates_per_s=config["single_element"]["cord_rates_per_s"],
        final_strain=config["single_element"]["cord_final_strain"],
        n_steps=config["single_element"]["n_steps"],
        source_hash=COMMON.material_hash,
    log:
        "results/logs/materials/single_element_cord_{reading}.log",
    benchmark:
        "results/benchmarks/materials/single_element_cord_{reading}.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/single_element.py"


rule single_element_pia:
    input:
        NUMBA_WARMUP,
    output:
        "results/single_element/pia.nc",
    params:
        spec=config["materials"]["pia"],
        rates_per_s=[config["single_element"]["pia_rate_per_s"]],
        final_strain=config["single_element"]["pia_final_strain"],
        n_steps=config["single_element"]["n_steps"],
        source_hash=COMMON.material_hash,
    log:
        "results/logs/materials/single_element_pia.log",
    benchmark:
        "results/benchmarks/materials/single_element_pia.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/single_element.py"


rule table1:
    input:
        fits=expand("results/fits/{part}.json", part=["cord", "pia"]),
        paper_materials="data/paper/materials.csv",
        paper_reported="data/paper/reported.csv",
    output:
        "results/tables/table1.csv",
    params:
        parts=["cord", "pia"],
        # the material the virtual curves came from (absent for parts fitted to user data)
        truth=MATERIALS.truth,
    log:
        "results/logs/materials/table1.log",
    benchmark:
        "results/benchmarks/materials/table1.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/table1.py"


rule materials_reproduction:
    input:
        table1="results/tables/table1.csv",
        paper_reported="data/paper/reported.csv",
    output:
        "results/tables/reproduction/materials.csv",
    log:
        "results/logs/materials/reproduction.log",
    benchmark:
        "results/benchmarks/materials/reproduction.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/materials_reproduction.py"


rule fig4:
    input:
        curves=MATERIALS.curves["cord"],
        schema=MATERIALS.schemas["cord"],
        table1=MATERIALS.cord_single_element,
        fit="results/fits/cord.json",
        model="results/fits/cord_model.nc",
    output:
        multiext("results/figures/fig4", ".png", ".pdf"),
    params:
        readings=config["single_element"]["readings"],
        default_reading=config["materials"]["cord"]["viscoelastic"]["reading"],
        plot_source=COMMON.plot_hash["materials"],
    log:
        "results/logs/materials/fig4.log",
    benchmark:
        "results/benchmarks/materials/fig4.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/fig4.py"


rule fig5:
    input:
        curves=MATERIALS.curves["pia"],
        schema=MATERIALS.schemas["pia"],
        table1="results/single_element/pia.nc",
        fit="results/fits/pia.json",
        model="results/fits/pia_model.nc",
    output:
        multiext("results/figures/fig5", ".png", ".pdf"),
    params:
        plot_source=COMMON.plot_hash["materials"],
    log:
        "results/logs/materials/fig5.log",
    benchmark:
        "results/benchmarks/materials/fig5.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/fig5.py"
