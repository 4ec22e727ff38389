# Materials stage: single-element responses of the Table 1 models, the material fits
# (on digitised curves in data/experimental/ when present, otherwise on virtual curves generated
# from Table 1 and labelled virtual), Table 1 fitted vs paper, and Figs 4-5.

import os

from cordsim.data.experimental import find_files

SE = config["single_element"]
FIT = config["fitting"]
RATE_TAGS = [f"{r:g}" for r in SE["cord_rates_per_s"]]
KIND = {"cord": "cord_compression", "pia": "pia_tension"}
# Digitised curves a user placed in data/experimental/<kind>/ (none ship), else virtual ones.
EXPERIMENTAL = "data/experimental"
USER_CURVES = {part: [os.path.relpath(p) for p in find_files(kind, EXPERIMENTAL)]
               for part, kind in KIND.items()}
VIRTUAL_CURVES = {
    "cord": expand("results/virtual/cord_compression/rate_{rate}.csv", rate=RATE_TAGS),
    "pia": [f"results/virtual/pia_tension/rate_{SE['pia_rate_per_s']:g}.csv"],
}
CURVES = {part: USER_CURVES[part] or VIRTUAL_CURVES[part] for part in KIND}

STAGE_TARGETS.extend([
    "results/tables/table1.csv",
    *expand("results/figures/{fig}.{ext}", fig=["fig4", "fig5"], ext=["png", "pdf"]),
    *expand("results/single_element/cord_{reading}.nc", reading=SE["readings"]),
    "results/single_element/pia.nc",
])
REPRODUCTION_PARTS.append("results/tables/reproduction/materials.csv")


wildcard_constraints:
    reading="overstress|normalized",
    part="cord|pia",


rule virtual_cord_curves:
    input:
        NUMBA_WARMUP,
    output:
        VIRTUAL_CURVES["cord"],
    params:
        spec=config["materials"]["cord"],
        rates_per_s=SE["cord_rates_per_s"],
        final_strain=SE["cord_final_strain"],
        virtual=FIT["virtual"],
        n_steps=SE["n_steps"],
        source_hash=MATERIAL_HASH,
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
        VIRTUAL_CURVES["pia"],
    params:
        spec=config["materials"]["pia"],
        rates_per_s=[SE["pia_rate_per_s"]],
        final_strain=SE["pia_final_strain"],
        virtual=FIT["virtual"],
        n_steps=SE["n_steps"],
        source_hash=MATERIAL_HASH,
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
        curves=lambda w: CURVES[w.part],
        schema=lambda w: f"{EXPERIMENTAL}/schema/{KIND[w.part]}.json",
    output:
        fit="results/fits/{part}.json",
        model="results/fits/{part}_model.nc",
    params:
        part=lambda w: w.part,
        kind=lambda w: KIND[w.part],
        spec=lambda w: config["materials"][w.part],
        fitting=FIT,
        source_hash=MATERIAL_HASH,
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
        spec=lambda w: {
            **config["materials"]["cord"],
            "viscoelastic": {**config["materials"]["cord"]["viscoelastic"], "reading": w.reading},
        },
        rates_per_s=SE["cord_rates_per_s"],
        final_strain=SE["cord_final_strain"],
        n_steps=SE["n_steps"],
        source_hash=MATERIAL_HASH,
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
        rates_per_s=[SE["pia_rate_per_s"]],
        final_strain=SE["pia_final_strain"],
        n_steps=SE["n_steps"],
        source_hash=MATERIAL_HASH,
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
        truth={p: config["materials"][p] for p in KIND if not USER_CURVES[p]},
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
        curves=CURVES["cord"],
        schema=f"{EXPERIMENTAL}/schema/cord_compression.json",
        table1=expand("results/single_element/cord_{reading}.nc", reading=SE["readings"]),
        fit="results/fits/cord.json",
        model="results/fits/cord_model.nc",
    output:
        multiext("results/figures/fig4", ".png", ".pdf"),
    params:
        readings=SE["readings"],
        default_reading=config["materials"]["cord"]["viscoelastic"]["reading"],
        plot_source=PLOT_HASH["materials"],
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
        curves=CURVES["pia"],
        schema=f"{EXPERIMENTAL}/schema/pia_tension.json",
        table1="results/single_element/pia.nc",
        fit="results/fits/pia.json",
        model="results/fits/pia_model.nc",
    output:
        multiext("results/figures/fig5", ".png", ".pdf"),
    params:
        plot_source=PLOT_HASH["materials"],
    log:
        "results/logs/materials/fig5.log",
    benchmark:
        "results/benchmarks/materials/fig5.tsv"
    threads: 1
    conda:
        "../envs/cordsim.yaml"
    script:
        "../scripts/fig5.py"
