"""The gap study from the configuration: what the workflow scripts and the command line call.

The command line reads the configuration (``config/config.yaml`` with any overlay) with
:func:`load_config` and turns its ``gap:`` section into settings with the same functions the
workflow's Snakefile uses, so the two cannot disagree on what a setting means.

* :func:`diagnose_dir`: trials of an experiment directory -> report files;
* :func:`diagnose_through`: the same through a library folder and its configuration (by
  default the shipped library's own), as ``cordsim diagnose`` and the workflow's example run it;
* :func:`load_library`: the library runs of a folder (the shipped one, :data:`SHIPPED_LIBRARY`,
  checked against the configuration; or one the workflow built, ``results/gap/library``);
* :func:`virtual_experiment`: a virtual data set with a hidden effect, on the virtual meshes;
* :func:`mesh_by_name`: a mesh of ``meshes.builds`` from ``results/meshes`` (or built, if the
  workflow has not built it yet).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import xarray as xr
import yaml

from cordsim.gap import report as gap_report
from cordsim.gap import shipped, space
from cordsim.gap.diagnose import diagnose, emulators_from_library
from cordsim.gap.diagnosis import Diagnosis, DiagnosisSettings
from cordsim.gap.jobs import impact_section
from cordsim.gap.library import cases, run_settings
from cordsim.gap.trials import read_experiment
from cordsim.gap.virtual_experiment import VirtualSettings, generate
from cordsim.io import listed, read_netcdf
from cordsim.mesh import Mesh, build, load
from cordsim.mesh.spec import catalogue, spec_from_config

REPO = Path(__file__).resolve().parents[3]
#: the library ``cordsim diagnose`` uses unless given another: the mid-size one, shipped
SHIPPED_LIBRARY = REPO / "data" / "gap_library" / "medium"


def merge(base: Mapping[str, Any], overlay: Mapping[str, Any]) -> dict[str, Any]:
    """Snakemake's ``--configfile`` rule: mappings merge key by key, anything else replaces."""
    out = copy.deepcopy(dict(base))
    for k, v in overlay.items():
        out[k] = merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) \
            else copy.deepcopy(v)
    return out


def load_config(paths: Sequence[str | Path]) -> dict[str, Any]:
    """The configuration: ``config/config.yaml`` (when ``paths`` is empty) or the files merged
    in order."""
    paths = list(paths) or [REPO / "config" / "config.yaml"]
    cfg: dict[str, Any] = {}
    for p in paths:
        with open(p) as fh:
            cfg = merge(cfg, yaml.safe_load(fh) or {})
    if "gap" not in cfg:
        raise ValueError(f"configuration {[str(p) for p in paths]} has no gap: section")
    return cfg


def nuisance(cfg: Mapping[str, Any]) -> dict[str, tuple[float, float]]:
    return space.nuisance_bounds(cfg["gap"]["nuisance"])


def library_settings(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """What one library or virtual run reads of ``gap.library`` (grids, mass-scaling targets)."""
    return run_settings(cfg["gap"]["library"])


def emulator_options(lib: Mapping[str, Any]) -> dict[str, Any]:
    """The part of ``gap.library`` that fitting the emulators reads (keyword arguments of
    :func:`cordsim.gap.diagnose.emulators_from_library`; no library run reads it)."""
    return {"smoothing": lib["smoothing"], "anisotropic": lib["anisotropic"]}


def mesh_by_name(cfg: Mapping[str, Any], name: str, mesh_dir: str | Path | None = None) -> Mesh:
    """Mesh ``name`` (one of ``meshes.builds``): the workflow's ``.npz`` if present, else built."""
    meshes = catalogue(cfg["meshes"])
    if name not in meshes:
        raise ValueError(f"mesh {name!r} is not in meshes.builds; allowed: {sorted(meshes)}")
    path = Path(mesh_dir or REPO / "results" / "meshes") / f"{name}.npz"
    if path.exists():
        return load(path)
    entry = dict(meshes[name])
    return build(spec_from_config(entry.pop("case"), entry))


def read_library(paths: Sequence[str | Path]) -> dict[str, xr.Dataset]:
    """Library runs by run name (the file stem) from their files."""
    return {Path(p).stem: read_netcdf(p) for p in paths}


def load_library(library_dir: str | Path, cfg: Mapping[str, Any]) -> dict[str, xr.Dataset]:
    """Every library run in ``library_dir`` by run name: a shipped library (one with a
    manifest, :mod:`cordsim.gap.shipped`) only when it is current for ``cfg``, a folder of runs
    the workflow built (``results/gap/library``) as it is."""
    if (Path(library_dir) / shipped.MANIFEST).is_file():
        return read_library(shipped.run_files(library_dir, cfg))
    files = listed(library_dir, "*.nc")
    if not files:
        shipped_dir = SHIPPED_LIBRARY.relative_to(REPO)
        raise ValueError(f"library directory {str(library_dir)!r} holds no runs (*.nc); leave "
                         f"--library out to use the shipped one ({shipped_dir}), or build one: "
                         "`snakemake -j2 --configfile config/gap_medium.yaml -- "
                         "gap_emulator_check` (hours; examples/README.md)")
    return read_library(files)


def shipped_configuration(library_dir: str | Path) -> list[Path]:
    """The configuration files a shipped library was made with (config/config.yaml first)."""
    return [REPO / f for f in shipped.read_manifest(library_dir)["configuration"]]


def diagnosis_settings(cfg: Mapping[str, Any]) -> DiagnosisSettings:
    return DiagnosisSettings.from_config(cfg["gap"]["diagnosis"], cfg["gap"]["candidates"])


def diagnose_dir(experiment_dir: str | Path, out_dir: str | Path,
                 library: Mapping[str, xr.Dataset], settings: DiagnosisSettings,
                 nuisance_bounds: Mapping[str, tuple[float, float]],
                 emulator: Mapping[str, Any]) -> Diagnosis:
    """Diagnose the trials of ``experiment_dir`` (only its impact/ and indentation/ CSVs are
    read) and write the report files to ``out_dir`` (``emulator``: the emulators' options,
    :func:`emulator_options`)."""
    trials = read_experiment(experiment_dir)
    ems, checks = emulators_from_library(library, nuisance_bounds, **emulator)
    rep = diagnose(trials, ems, settings, checks)
    gap_report.write(rep, out_dir)
    return rep


def diagnose_through(experiment_dir: str | Path, out_dir: str | Path,
                     library_dir: str | Path | None = None,
                     config: Sequence[str | Path] = ()) -> Diagnosis:
    """:func:`diagnose_dir` through the runs of ``library_dir`` (None: :data:`SHIPPED_LIBRARY`)
    with the configuration files ``config`` (empty: the shipped library's own, or
    config/config.yaml for a folder of runs the workflow built)."""
    if not Path(experiment_dir).is_dir():
        raise ValueError(f"EXPERIMENT_DIR = {str(experiment_dir)!r}: not a directory")
    library_dir = SHIPPED_LIBRARY if library_dir is None else library_dir
    if not config and (Path(library_dir) / shipped.MANIFEST).is_file():
        config = shipped_configuration(library_dir)
    cfg = load_config(config)
    return diagnose_dir(experiment_dir, out_dir, load_library(library_dir, cfg),
                        diagnosis_settings(cfg), nuisance(cfg),
                        emulator_options(cfg["gap"]["library"]))


def virtual_experiment(out: str | Path, effects: Mapping[str, Mapping[str, float] | None],
                       seed: int, cfg: Mapping[str, Any],
                       mesh_dir: str | Path | None = None) -> dict[str, Any]:
    """A virtual data set for ``effects`` (``{}``: none) on the configured virtual meshes."""
    gap = cfg["gap"]
    for name in effects:
        space.effect_by_name(name)
    virt = gap["virtual"]
    case_list = cases(gap["cases"])
    meshes = {"impact": mesh_by_name(cfg, virt["impact_mesh"], mesh_dir)}
    if any(c.channel == "indentation" for c in case_list):
        meshes["indentation"] = mesh_by_name(cfg, virt["indentation_mesh"], mesh_dir)
    mats = {"cord": cfg["materials"]["cord"], "pia": cfg["materials"]["pia"]}
    return generate(out, effects, seed, case_list, meshes, mats, impact_section(cfg),
                    cfg["indentation"], library_settings(cfg), nuisance(cfg),
                    VirtualSettings.from_config(virt))
