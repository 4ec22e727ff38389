"""Cross-field rules of the study configuration: what no single key's schema entry can say.

The workflow checks them right after the schema (:func:`cordsim.config.workflow.check_start`), so a
dry run stops on them before any job; otherwise each surfaces only in the job that first reads
both keys, some after hours of simulation. Each broken rule is one line that starts with the key
path, e.g. ``impact.pellets[1].name = 'I': also the name of impact.pellets[0] (each pellet once)``.
The gap stage's rules apply only when ``gap.enabled`` (a disabled stage reads none of its keys).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from typing import Any

from cordsim.config.validate import ConfigError
from cordsim.gap.effects import CANDIDATES, OUTSIDE, apply
from cordsim.gap.library import cases
from cordsim.materials.params import validate, validate_variants
from cordsim.mesh.spec import catalogue, spec_from_config

#: Element-count guard of a mesh build, estimated from its section, length and element size
#: (:attr:`cordsim.mesh.spec.MeshSpec.estimated_elements`). The study's finest mesh (impact,
#: 0.2 mm, quarter) is ~0.5 million; ten times that needs gigabytes of solver state and, the
#: explicit step shrinking with the element size, weeks of CPU per impact run. A larger count is
#: taken for a slip (a size in m, a stray zero), not a study.
MAX_ELEMENTS = 5_000_000

Rule = Callable[[Mapping[str, Any]], Iterator[str]]


def check_consistency(config: Mapping[str, Any]) -> None:
    """Raise :class:`ConfigError` listing every broken cross-field rule of a configuration that
    already passed the schema (:func:`cordsim.config.validate.validate_config`)."""
    lines = [line for rule in RULES for line in rule(config)]
    if lines:
        raise ConfigError("inconsistent configuration:\n  " + "\n  ".join(lines))


def materials(config: Mapping[str, Any]) -> Iterator[str]:
    """Each material as the solver reads it: sum of the Prony G_i < 1 (in either QLV reading:
    the normalized one's equilibrium share 1 - sum G must stay positive, and the paper's fit
    holds the overstress one to the same bound), a drained Poisson's ratio <= the law's nu."""
    for name, spec in config["materials"].items():
        try:
            validate(spec, f"materials.{name}")
            validate_variants(spec, f"materials.{name}")
        except ValueError as err:
            yield str(err)


def impact_intervals(config: Mapping[str, Any]) -> Iterator[str]:
    """Every sampling interval of the impact run fits in the run."""
    imp = config["impact"]
    end_us = imp["end_time_ms"] * 1e3
    for key in ("output_interval_us", "field_interval_us", "strain_rate_interval_us"):
        if imp[key] > end_us:
            yield (f"impact.{key} = {imp[key]!r}: must be <= impact.end_time_ms = "
                   f"{imp['end_time_ms']!r} ms ({end_us:g} us), or the run records no interval")


def ranges(config: Mapping[str, Any]) -> Iterator[str]:
    """``[low, high]`` pairs in order: the fit's search box (strictly: a box of no width is no
    search), the gap nuisances (equal ends hold a nuisance fixed)."""
    pairs = [(f"fitting.bounds.{k}", v, True) for k, v in config["fitting"]["bounds"].items()]
    if config["gap"]["enabled"]:
        pairs += [(f"gap.nuisance.{k}", v, False) for k, v in config["gap"]["nuisance"].items()]
    for key, (low, high), strict in pairs:
        if low > high or (strict and low == high):
            order = "<" if strict else "<="
            yield f"{key} = {[low, high]!r}: must be [low, high] with low {order} high"


def pellets(config: Mapping[str, Any]) -> Iterator[str]:
    """Pellet names are unique: the runs are named by pellet, so a repeat would overwrite."""
    first: dict[str, int] = {}
    for i, pellet in enumerate(config["impact"]["pellets"]):
        j = first.setdefault(pellet["name"], i)
        if j != i:
            yield (f"impact.pellets[{i}].name = {pellet['name']!r}: also the name of "
                   f"impact.pellets[{j}] (each pellet once)")


def meshes(config: Mapping[str, Any]) -> Iterator[str]:
    """Every mesh build within :data:`MAX_ELEMENTS`, every mesh a stage names among the builds."""
    section = config["meshes"]
    try:
        built = catalogue(section)
    except ValueError as err:
        yield str(err)
        return
    for i, (name, entry) in enumerate(built.items()):
        n = spec_from_config(entry["case"], {k: v for k, v in entry.items() if k != "case"}
                             ).estimated_elements
        if n > MAX_ELEMENTS:
            yield (f"meshes.builds[{i}].element_size_mm = {entry['element_size_mm']!r}: about "
                   f"{n:.3g} elements for {name}, over the guard of {MAX_ELEMENTS:,} "
                   "(cordsim.config.rules.MAX_ELEMENTS)")
    for key, name in mesh_references(config):
        if name not in built:
            yield f"{key} = {name!r}: not among meshes.builds (built: {', '.join(sorted(built))})"


def mesh_references(config: Mapping[str, Any]) -> Iterator[tuple[str, str]]:
    """(key path, mesh name) of every mesh the included stages name."""
    yield "impact.mesh", config["impact"]["mesh"]
    yield "indentation.mesh", config["indentation"]["mesh"]
    lists = [("indentation.mesh_study.meshes", config["indentation"]["mesh_study"]["meshes"]),
             *((f"studies.{s}.meshes", config["studies"][s]["meshes"])
               for s in ("mesh_convergence", "pia"))]
    for key, names in lists:
        for i, name in enumerate(names):
            yield f"{key}[{i}]", name
    gap = config["gap"]
    if gap["enabled"]:  # each channel's meshes where gap.cases run it (gap.smk's inputs)
        channels = {case.channel for case in cases(gap["cases"])}
        sections = {"library": gap["library"], "virtual": gap["virtual"],
                    "library.refinement": gap["library"].get("refinement", {})}
        for section, keys in sections.items():
            for channel in ("impact", "indentation"):
                key = f"{channel}_mesh"
                # the virtual experiments always take their impact mesh
                needed = channel in channels or (section, channel) == ("virtual", "impact")
                if key in keys and needed:
                    yield f"gap.{section}.{key}", keys[key]


def gap_cases(config: Mapping[str, Any]) -> Iterator[str]:
    """The diagnosis calibrates on cases the library runs, each indentation rate has its mass
    scaling entry, and each blind case's given effect values are in range and leave valid
    materials (the values not given are drawn in range by the case's seed)."""
    gap = config["gap"]
    if not gap["enabled"]:
        return
    run = [case.key for case in cases(gap["cases"])]
    for i, key in enumerate(gap["diagnosis"]["calibration"]):
        if key not in run:
            yield (f"gap.diagnosis.calibration[{i}] = {key!r}: not a case gap.cases runs "
                   f"(runs: {', '.join(run)})")
    scaled = {float(r["rate_per_s"]) for r in gap["library"]["indentation_rates"]}
    for i, rate in enumerate(gap["cases"]["indentation_rates_per_s"]):
        if float(rate) not in scaled:
            yield (f"gap.cases.indentation_rates_per_s[{i}] = {rate!r}: no entry of that "
                   "rate_per_s in gap.library.indentation_rates")
    known = {**CANDIDATES, **OUTSIDE}
    for i, case in enumerate(gap["blind"]["cases"]):
        full = {name: {**{p.name: p.off for p in known[name].parameters}, **(given or {})}
                for name, given in case["effects"].items()}
        try:
            apply(config["materials"], full)
        except ValueError as err:
            yield f"gap.blind.cases[{i}].effects ({case['name']}): {err}"


RULES: tuple[Rule, ...] = (materials, impact_intervals, ranges, pellets, meshes, gap_cases)
