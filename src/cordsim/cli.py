"""Command line: ``cordsim run SCENARIO.yaml`` runs a model described in a file and writes its
results dataset (netCDF, atomically); ``cordsim diagnose EXPERIMENT_DIR --out OUT_DIR`` runs the
sim-to-real gap diagnosis on digitised (or virtual) curves; ``cordsim virtual-experiment --effect
NAME [--params K=V ...] --seed N --out DIR`` makes a virtual data set with a hidden effect
(docs/gap.md). Subcommands are registered in :data:`COMMANDS`; a bad value stops with one line
naming the option, the value and what is allowed (exit status 2).

Scenario file (unit suffixes as everywhere in the configuration)::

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
import sys
from collections.abc import Callable, Mapping
from typing import Any

import yaml

from cordsim.units import si_mapping

_TOP_KEYS = {"mesh", "parts", "bcs", "run", "output"}
_BC_VALUE = {"velocity": "value_m_s", "displacement": "value_mm"}


def _require(section: Mapping, allowed: set[str], where: str) -> None:
    unknown = set(section) - allowed
    if unknown:
        raise ValueError(f"{where}: unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}")


def _mesh(spec: Mapping[str, Any]):
    _require(spec, {"box", "path"}, "mesh")
    if "path" in spec:
        from cordsim.mesh import load
        return load(spec["path"])
    from cordsim.solver.boxmesh import box_mesh
    box = spec["box"]
    _require(box, {"size_mm", "divisions"}, "mesh.box")
    return box_mesh(tuple(si_mapping(box)["size"]), tuple(box["divisions"]))


def _bcs(mesh, specs: list[Mapping[str, Any]]):
    from cordsim.solver.model import NodalBC
    out = []
    for i, bc in enumerate(specs):
        kind = bc.get("kind", "fixed")
        allowed = {"node_set", "components", "kind"} | ({_BC_VALUE[kind]} if kind in _BC_VALUE
                                                         else set())
        _require(bc, allowed, f"bcs[{i}]")
        if bc["node_set"] not in mesh.node_sets:
            raise ValueError(f"bcs[{i}].node_set = {bc['node_set']!r}; allowed: "
                             f"{sorted(mesh.node_sets)}")
        fn = None
        if kind in _BC_VALUE:
            value = si_mapping({_BC_VALUE[kind]: bc[_BC_VALUE[kind]]})["value"]
            fn = (lambda t, v=value: v)
        out.append(NodalBC(mesh.node_sets[bc["node_set"]], tuple(bc["components"]), kind, fn))
    return out


def run_scenario(path: str) -> str:
    """Build, run and write the scenario in ``path``; returns the output path."""
    from cordsim.io import write_netcdf
    from cordsim.materials import build
    from cordsim.solver.dynamics import run_dynamic
    from cordsim.solver.engine import Engine
    from cordsim.solver.model import PartSpec, RunSettings

    with open(path) as fh:
        cfg = yaml.safe_load(fh)
    _require(cfg, _TOP_KEYS, path)
    mesh = _mesh(cfg["mesh"])
    parts = {}
    for name, p in cfg["parts"].items():
        _require(p, {"formulation", "material", "hourglass_coefficient"}, f"parts.{name}")
        parts[name] = PartSpec(build(p["material"], f"parts.{name}.material"),
                               p.get("formulation", "full"), p.get("hourglass_coefficient", 0.1))
    run = si_mapping(cfg["run"])
    engine_keys = {"dt_safety", "bulk_q1", "bulk_q2", "target_dt", "gravity"}
    settings_keys = {"end_time", "output_interval", "field_times", "energy_tolerance",
                     "max_cycles"}
    _require(run, engine_keys | settings_keys, "run (unit suffixes dropped)")
    eng = Engine(mesh, parts, bcs=_bcs(mesh, cfg.get("bcs", [])),
                 **{k: v for k, v in run.items() if k in engine_keys})
    ds = run_dynamic(eng, RunSettings(**{k: v for k, v in run.items() if k in settings_keys}))
    ds.attrs["scenario"] = yaml.safe_dump(cfg)
    write_netcdf(ds, cfg["output"])
    return cfg["output"]


def _cmd_run(args: argparse.Namespace) -> int:
    print(run_scenario(args.scenario))
    return 0


def _add_config(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", action="append", default=[], metavar="FILE",
                   help="configuration file(s), merged in order (default config/config.yaml)")


def _add_diagnose(p: argparse.ArgumentParser) -> None:
    p.add_argument("experiment_dir", help="folder with impact/*.csv and/or indentation/*.csv")
    p.add_argument("--out", required=True, help="folder for gap_report.json, .md and figures")
    p.add_argument("--library", default=None,
                   help="folder of library runs (default results/gap/library)")
    _add_config(p)


def _reported(handler: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """A handler whose ValueError (bad option or input) becomes one line and exit status 2."""
    def run(args: argparse.Namespace) -> int:
        try:
            return handler(args)
        except ValueError as err:
            print(f"cordsim {args.command}: error: {err}", file=sys.stderr)
            return 2
    return run


def _cmd_diagnose(args: argparse.Namespace) -> int:
    from pathlib import Path

    from cordsim.gap import pipeline
    if not Path(args.experiment_dir).is_dir():
        raise ValueError(f"EXPERIMENT_DIR = {args.experiment_dir!r}: not a directory")
    cfg = pipeline.load_config(args.config)
    library = pipeline.load_library(args.library or pipeline.REPO / "results/gap/library")
    rep = pipeline.diagnose_dir(args.experiment_dir, args.out, library,
                                pipeline.diagnosis_settings(cfg), pipeline.nuisance(cfg),
                                pipeline.emulator_options(cfg["gap"]["library"]))
    print(f"cause: {rep['cause']} ({rep['cause_reason']}); report in {args.out}")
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


#: subcommand name -> (help, argument adder, handler)
COMMANDS: dict[str, tuple[str, Callable, Callable]] = {
    "run": ("run a scenario file", lambda p: p.add_argument("scenario"), _cmd_run),
    "diagnose": ("sim-to-real gap diagnosis of an experiment folder", _add_diagnose,
                 _reported(_cmd_diagnose)),
    "virtual-experiment": ("virtual trials with a hidden effect (labelled virtual)",
                           _add_virtual, _reported(_cmd_virtual)),
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cordsim")
    sub = ap.add_subparsers(dest="command", required=True)
    for name, (help_, add, handler) in COMMANDS.items():
        p = sub.add_parser(name, help=help_)
        add(p)
        p.set_defaults(handler=handler)
    args = ap.parse_args(argv)
    return args.handler(args)


if __name__ == "__main__":
    sys.exit(main())
