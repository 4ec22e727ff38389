"""Command line: ``cordsim run SCENARIO.yaml`` runs a model described in a file and writes its
results dataset (netCDF); ``cordsim diagnose EXPERIMENT_DIR --out OUT_DIR`` runs the sim-to-real
gap diagnosis on digitised (or virtual) curves; ``cordsim virtual-experiment --effect NAME
[--params K=V ...] --seed N --out DIR`` makes a virtual data set with a hidden effect
(docs/gap.md). Subcommands are registered in :data:`COMMANDS`, each with what it does and an
example for its ``--help``. A user error (a bad value, an unknown or missing key, a YAML syntax
error, a missing file) stops with one line ``cordsim <command>: error: ...`` naming the file,
key or option and the value (exit status 2); a failed simulation with one line naming what
failed, where and when (exit status 1).

Scenario file (unit suffixes as everywhere in the configuration; examples/box_compression.yaml)::

    mesh: {box: {size_mm: [2, 2, 10], divisions: [2, 2, 10]}}   # or {path: mesh.npz}
    parts: {box: {formulation: full, material: {model: linear_elastic, E_Pa: 1.0e+6,
                                                nu: 0.3, density_kg_m3: 1000}}}
    bcs:
      - {node_set: zmin, components: [0, 1, 2], kind: fixed}
      - {node_set: zmax, components: [2], kind: velocity, value_m_s: -0.1}
    run: {end_time_ms: 1.0, output_interval_ms: 0.05}
    output: results/box.nc
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from cordsim.config.validate import yaml_syntax_error
from cordsim.solver.errors import SimulationError
from cordsim.units import si_mapping

_REQUIRED = ("mesh", "parts", "run", "output")
_TOP_KEYS = {*_REQUIRED, "bcs"}
_BC_VALUE = {"velocity": "value_m_s", "displacement": "value_mm"}
_ENGINE_KEYS = {"dt_safety", "bulk_q1", "bulk_q2", "target_dt", "gravity"}
_SETTINGS_KEYS = {"end_time", "output_interval", "field_times", "energy_tolerance",
                  "max_cycles"}


def _mapping(section: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(section, Mapping):
        raise ValueError(f"{where} = {section!r}; allowed: a mapping (key: value)")
    return section


def _keys(section: Any, where: str, allowed: Collection[str],
          required: Collection[str] = ()) -> Mapping[str, Any]:
    """``section``, checked to be a mapping with only ``allowed`` keys and every ``required``."""
    unknown = set(_mapping(section, where)) - set(allowed)
    if unknown:
        raise ValueError(f"{where}: unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}")
    missing = [k for k in required if k not in section]
    if missing:
        raise ValueError(f"{where}: missing keys {missing}")
    return section


def _numbers(section: Mapping[str, Any], where: str) -> dict[str, Any]:
    """``section`` in SI (unit suffixes dropped), every value checked to be a finite number or a
    list of them."""
    for key, value in section.items():
        for v in value if isinstance(value, list) else [value]:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{where}.{key} = {value!r}; allowed: a finite number "
                                 "(or a list of them)")
    return si_mapping(section)


def _mesh(spec: Any):
    spec = _keys(spec, "mesh", {"box", "path"})
    if len(spec) != 1:
        raise ValueError(f"mesh: {sorted(spec)}; allowed: one of 'box', 'path'")
    if "path" in spec:
        from cordsim.mesh import load
        return load(spec["path"])
    from cordsim.solver.boxmesh import box_mesh
    box = _keys(spec["box"], "mesh.box", {"size_mm", "divisions"}, {"size_mm", "divisions"})
    for key, value in box.items():
        if not isinstance(value, list) or len(value) != 3:
            raise ValueError(f"mesh.box.{key} = {value!r}; allowed: a list of 3 numbers")
    box = _numbers(box, "mesh.box")
    return box_mesh(tuple(box["size"]), tuple(box["divisions"]))


def _parts(specs: Any) -> dict[str, Any]:
    from cordsim.materials import build
    from cordsim.solver.model import PartSpec
    parts = {}
    for name, p in _mapping(specs, "parts").items():
        where = f"parts.{name}"
        p = _keys(p, where, {"formulation", "material", "hourglass_coefficient"}, {"material"})
        parts[name] = PartSpec(build(p["material"], f"{where}.material"),
                               p.get("formulation", "full"), p.get("hourglass_coefficient", 0.1))
    return parts


def _bcs(mesh, specs: Any) -> list:
    from cordsim.solver.model import BC_KINDS, NodalBC
    if not isinstance(specs, list):
        raise ValueError(f"bcs = {specs!r}; allowed: a list of boundary conditions")
    out = []
    for i, bc in enumerate(specs):
        where = f"bcs[{i}]"
        kind = bc.get("kind", "fixed") if isinstance(bc, Mapping) else None
        if kind not in BC_KINDS:
            raise ValueError(f"{where}.kind = {kind!r}; allowed: {BC_KINDS}")
        value_key = {_BC_VALUE[kind]} if kind in _BC_VALUE else set()
        _keys(bc, where, {"node_set", "components", "kind"} | value_key,
              {"node_set", "components"} | value_key)
        if bc["node_set"] not in mesh.node_sets:
            raise ValueError(f"{where}.node_set = {bc['node_set']!r}; allowed: "
                             f"{sorted(mesh.node_sets)}")
        try:
            components = tuple(bc["components"])
        except TypeError:
            raise ValueError(f"{where}.components = {bc['components']!r}; allowed: a list of "
                             "0, 1, 2") from None
        fn = None
        if value_key:
            value = _numbers({k: bc[k] for k in value_key}, where)["value"]
            fn = (lambda t, v=value: v)
        out.append(NodalBC(mesh.node_sets[bc["node_set"]], components, kind, fn))
    return out


def _model(cfg: Mapping[str, Any]):
    """The engine and run settings of a scenario (``cfg``: its top-level keys checked)."""
    from cordsim.solver.engine import Engine
    from cordsim.solver.model import RunSettings
    mesh = _mesh(cfg["mesh"])
    parts = _parts(cfg["parts"])
    bcs = _bcs(mesh, cfg.get("bcs", []))
    run = _numbers(_mapping(cfg["run"], "run"), "run")
    unknown = set(run) - _ENGINE_KEYS - _SETTINGS_KEYS
    if unknown:
        raise ValueError(f"run: unknown keys {sorted(unknown)} (unit suffixes dropped); allowed: "
                         f"{sorted(_ENGINE_KEYS | _SETTINGS_KEYS)}")
    try:
        settings = RunSettings(**{k: v for k, v in run.items() if k in _SETTINGS_KEYS})
        eng = Engine(mesh, parts, bcs=bcs, **{k: v for k, v in run.items() if k in _ENGINE_KEYS})
    except ValueError as err:
        raise ValueError(f"run (values in SI): {err}") from None
    return eng, settings


def run_scenario(path: str) -> str:
    """Build, run and write the scenario in ``path``; returns the output path. Any earlier
    result at the output path is removed before anything else, and the new one is written
    (atomically) only when the run has finished, so a failed run leaves no result."""
    from cordsim.io import write_netcdf
    from cordsim.solver.dynamics import run_dynamic

    with open(path) as fh:
        cfg = yaml.safe_load(fh)
    output = cfg.get("output") if isinstance(cfg, Mapping) else None
    if not isinstance(output, str):
        raise ValueError(f"{path}: output = {output!r}; allowed: the path of the results file "
                         "(.nc)")
    Path(output).unlink(missing_ok=True)
    _keys(cfg, path, _TOP_KEYS, _REQUIRED)
    try:
        eng, settings = _model(cfg)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None
    ds = run_dynamic(eng, settings)
    ds.attrs["scenario"] = yaml.safe_dump(cfg)
    write_netcdf(ds, output)
    return output


def _cmd_run(args: argparse.Namespace) -> int:
    print(run_scenario(args.scenario))
    return 0


def _add_run(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", metavar="SCENARIO",
                   help="scenario file (YAML) with keys mesh, parts, bcs, run and output "
                        "(format: examples/box_compression.yaml, examples/README.md)")


def _add_config(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", nargs="+", action="extend", default=[], metavar="FILE",
                   help="configuration file(s), merged in order like Snakemake's --configfile "
                        "(default config/config.yaml; an overlay needs it first: --config "
                        "config/config.yaml config/smoke.yaml)")


def _add_diagnose(p: argparse.ArgumentParser) -> None:
    p.add_argument("experiment_dir", metavar="EXPERIMENT_DIR",
                   help="folder with impact/*.csv and/or indentation/*.csv "
                        "(schema: data/experimental/README.md)")
    p.add_argument("--out", required=True, help="folder for gap_report.json, .md and figures")
    p.add_argument("--library", default=None,
                   help="folder of library runs (default: the shipped mid-size library, "
                        "data/gap_library/medium, with the configuration it was made with; "
                        "or one the workflow built: results/gap/library)")
    _add_config(p)


def _cmd_diagnose(args: argparse.Namespace) -> int:
    from cordsim.gap import pipeline
    rep = pipeline.diagnose_through(args.experiment_dir, args.out, args.library, args.config)
    print(f"cause: {rep.cause} ({rep.cause_reason}); report in {args.out}")
    return 0


def _add_check_data(p: argparse.ArgumentParser) -> None:
    p.add_argument("folder", metavar="DIR",
                   help="experiment folder with impact/*.csv and/or indentation/*.csv")


def _cmd_check_data(args: argparse.Namespace) -> int:
    from cordsim.data.experimental import check_folder
    if not Path(args.folder).is_dir():
        raise ValueError(f"DIR = {args.folder!r}: not a directory")
    results = check_folder(args.folder)
    if not results:
        raise ValueError(f"DIR = {args.folder!r}: no impact/*.csv or indentation/*.csv files "
                         "(data/experimental/README.md: the schema)")
    for path, problem in results:
        print(problem or f"{path}: ok")
    return 2 if any(problem for _, problem in results) else 0


def _add_check_config(p: argparse.ArgumentParser) -> None:
    p.add_argument("files", nargs="*", metavar="FILE",
                   help="overlay file(s) merged over config/config.yaml in order, as "
                        "`snakemake --configfile FILE ...` merges them (none: the default alone)")


def _cmd_check_config(args: argparse.Namespace) -> int:
    from cordsim.config.rules import check_consistency
    from cordsim.config.schema import config_schema
    from cordsim.config.validate import ConfigError, locate, validate_config
    from cordsim.gap import pipeline
    files = [pipeline.REPO / "config" / "config.yaml", *args.files]
    cfg = pipeline.load_config(files)
    try:
        validate_config(cfg, config_schema())
        check_consistency(cfg)
    except ConfigError as err:
        raise locate(err, files) from None
    print(f"{' + '.join(map(str, files))}: ok")
    return 0


def _add_export_k(p: argparse.ArgumentParser) -> None:
    p.add_argument("mesh", metavar="MESH", help="impact mesh (.npz, built by the workflow in "
                   "results/meshes/, e.g. impact_h0.8_t0.13_quarter.npz)")
    p.add_argument("--pellet", required=True, help="pellet name of impact.pellets (I, II, III)")
    p.add_argument("--out", required=True, help="deck file to write (.k)")
    _add_config(p)


def _cmd_export_k(args: argparse.Namespace) -> int:
    from cordsim.gap import pipeline
    from cordsim.plan.impact import plan
    from cordsim.mesh import load
    from cordsim.data.paper import load_table
    from cordsim.scenarios.deck import ImpactCase, write_deck
    cfg = pipeline.load_config(args.config)
    reading = cfg["materials"]["cord"]["viscoelastic"]["reading"]
    runs = plan(cfg["impact"], cfg["materials"], load_table("velocities"))
    run = runs.get(f"{args.pellet}_{reading}")
    if run is None:
        raise ValueError(f"--pellet {args.pellet!r}: allowed: "
                         f"{', '.join(p['name'] for p in cfg['impact']['pellets'])}")
    write_deck(load(args.mesh), run["materials"], ImpactCase.from_config(run["section"],
                                                                        args.pellet), args.out)
    print(args.out)
    return 0


def _add_virtual(p: argparse.ArgumentParser) -> None:
    p.add_argument("--effect", action="append", required=True, metavar="NAME",
                   help="hidden effect (none, a candidate or an outside one; twice for two)")
    p.add_argument("--params", nargs="*", default=[], metavar="K=V",
                   help="effect parameter values (effect.param=V with two effects); missing "
                        "ones are drawn from their ranges with the seed")
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--out", required=True, help="folder: experiment/ (trials) and truth/")
    p.add_argument("--mesh-dir", default=None, help="folder of mesh .npz files")
    _add_config(p)


def _cmd_virtual(args: argparse.Namespace) -> int:
    from cordsim.gap import pipeline, space
    from cordsim.gap.virtual_experiment import parse_params
    names = [e for e in args.effect if e != space.BASELINE]
    if len(names) > 2 or len(set(names)) != len(names):
        raise ValueError(f"--effect {args.effect}: give none, one effect, or two different ones")
    for n in names:
        space.effect_by_name(n)
    if args.seed < 0:
        raise ValueError(f"--seed {args.seed}: must be >= 0")
    effects = parse_params(args.params, names)
    cfg = pipeline.load_config(args.config)
    truth = pipeline.virtual_experiment(args.out, effects, args.seed, cfg, args.mesh_dir)
    print(f"virtual experiment ({truth['label']}): {len(truth['trials'])} specimens in "
          f"{args.out}/experiment; truth in {args.out}/truth")
    return 0


def _reported(handler: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """A handler whose user errors (a bad value, a YAML syntax error, a file that cannot be
    read) become one line and exit status 2, and whose failed simulation one line and exit
    status 1: no traceback."""
    def fail(args: argparse.Namespace, message: str, status: int = 2) -> int:
        print(f"cordsim {args.command}: error: {message}", file=sys.stderr)
        return status

    def run(args: argparse.Namespace) -> int:
        try:
            return handler(args)
        except SimulationError as err:
            return fail(args, f"the simulation failed: {err}", 1)
        except yaml.YAMLError as err:
            return fail(args, yaml_syntax_error(err))
        except OSError as err:
            return fail(args, f"{err.filename}: {err.strerror}" if err.filename else str(err))
        except ValueError as err:
            return fail(args, str(err))
    return run


@dataclass(frozen=True)
class Command:
    """A subcommand: its line in ``cordsim --help``, what it does and an example (its own
    ``--help``), the function adding its arguments and its handler."""

    summary: str
    description: str
    example: str
    arguments: Callable[[argparse.ArgumentParser], None]
    handler: Callable[[argparse.Namespace], int]


#: subcommand name -> its :class:`Command`
COMMANDS: dict[str, Command] = {
    "run": Command(
        "run a scenario file (a model of your own) and write its results dataset",
        "Build the model a scenario file describes (mesh, parts with their materials, boundary\n"
        "conditions, run controls; units in the key names: size_mm, end_time_ms), run it with\n"
        "the explicit dynamic solver and write the results dataset (netCDF: histories, fields,\n"
        "units and long names) to the file's `output`. An earlier result there is removed first\n"
        "and the new one appears only when the run has finished, so a failed run leaves none.\n"
        "In a terminal a bar shows the progress.",
        "cordsim run examples/box_compression.yaml   # -> results/examples/box_compression.nc",
        _add_run, _cmd_run),
    "diagnose": Command(
        "sim-to-real gap diagnosis of an experiment folder",
        "Compare the model with the curves of an experiment folder and say where the gap lies,\n"
        "which unmodelled effect explains it (or none, or unexplained) and how far it shrinks\n"
        "once the effect is added (docs/gap.md); writes gap_report.json, .md and figures to\n"
        "--out. It compares through a library of model runs: by default the mid-size library\n"
        "that ships in data/gap_library/medium (with the configuration it was made with; it is\n"
        "refused, saying how to rebuild it, when this checkout would not make it again), or\n"
        "one the workflow built (--library results/gap/library, with --config as built).",
        "cordsim diagnose examples/diagnose/experiment --out results/gap/example",
        _add_diagnose, _cmd_diagnose),
    "export-k": Command(
        "write an LS-DYNA keyword deck of an impact validation run",
        "Write the impact validation case of one pellet as a runnable LS-DYNA deck (mm, ms, kg,\n"
        "kN, GPa): the mesh, MAT_077_O materials with the cord's Prony cards, symmetry planes,\n"
        "the pre-stretch and its dynamic relaxation, the rigid support and pellet in contact,\n"
        "the pellet's speed, controls and output (cordsim.scenarios.deck), from the\n"
        "configuration's impact section and materials in the default QLV reading.",
        "cordsim export-k results/meshes/impact_h0.8_t0.13_quarter.npz --pellet I \\\n"
        "    --out results/lsdyna/impact_I.k",
        _add_export_k, _cmd_export_k),
    "check-data": Command(
        "check an experiment folder's curves against the schema and the cases' magnitudes",
        "Validate every impact/*.csv and indentation/*.csv of an experiment folder as `cordsim\n"
        "diagnose` reads it (schema: data/experimental/README.md; magnitudes: millimetres over\n"
        "milliseconds from first contact for an impact, newtons for an indentation) without a\n"
        "library: one line per file, `ok` or its problem; exit status 2 if any file is bad.",
        "cordsim check-data examples/diagnose/experiment",
        _add_check_data, _cmd_check_data),
    "check-config": Command(
        "check configuration files as the workflow would, before any job",
        "Merge the overlay files over config/config.yaml and check the result as the workflow\n"
        "does before its first job: the YAML syntax (file, line and column: Snakemake's own\n"
        "message names neither), every key against workflow/schemas/config.schema.yaml and\n"
        "the registered material laws' keys, and the cross-field rules\n"
        "(cordsim.config.rules). One line per problem; exit status 2.",
        "cordsim check-config config/paper.yaml",
        _add_check_config, _cmd_check_config),
    "virtual-experiment": Command(
        "virtual trials with a hidden effect (labelled virtual)",
        "Run the model with a hidden effect (or none) on the configured virtual meshes and\n"
        "write its curves as an experiment folder in the data/experimental schema, every row\n"
        "labelled source = virtual, to OUT/experiment, and the hidden truth to OUT/truth (which\n"
        "`cordsim diagnose` never reads): a test of the diagnosis with a known answer.",
        "cordsim virtual-experiment --effect cord_damage --params softening=0.4 --seed 3 \\\n"
        "    --out /tmp/v\n"
        "cordsim diagnose /tmp/v/experiment --out /tmp/v/report",
        _add_virtual, _cmd_virtual),
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="cordsim", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Spinal cord impact FE model: run a scenario, diagnose the sim-to-real gap\n"
                    "of experiment curves, make virtual experiments. The study itself runs\n"
                    "with snakemake (README.md).",
        epilog="example:\n  cordsim run examples/box_compression.yaml\n"
               "`cordsim COMMAND --help` says what each command does, with an example.")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, cmd in COMMANDS.items():
        p = sub.add_parser(name, help=cmd.summary, description=cmd.description,
                           epilog="example:\n" + textwrap.indent(cmd.example, "  "),
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        cmd.arguments(p)
        p.set_defaults(handler=_reported(cmd.handler))
    args = ap.parse_args(argv)
    return args.handler(args)


if __name__ == "__main__":
    sys.exit(main())
