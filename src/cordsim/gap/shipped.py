"""The shipped gap library: a built library's runs copied into ``data/gap_library/<name>/`` with a
manifest that stamps what made each of them, so that ``cordsim diagnose`` works on a fresh clone
without building a library, and refuses a copy that this checkout would not make again.

A run's *stamp* is what its result is computed from: the SHA-256 of its workflow job's
parameters (:func:`cordsim.gap.jobs.job_params`: case, point, sections, materials) and of its
mesh's specification, and the source hashes of the simulation code
(:data:`cordsim.gap.jobs.SIMULATION_SOURCES`: solver, laws, scenarios, effects) and of the mesh
code. A shipped library is *current* for a configuration when its runs are exactly that
configuration's plan, every stamp equals the one the checkout gives the run, and every file is
intact (its SHA-256). The manifest also records the configuration files, the commit and the
machine that wrote it, and the command that rebuilds it (:data:`REBUILD`).

A change of code that cannot alter a run (a refactoring, an option that is off) still changes
the code hashes; :func:`reverify` then reruns one run of each effect, case and design with the
new code and, when every one is bitwise the shipped trajectory, restamps the library with the
new hashes and records the check (``verified``), instead of a rebuild.
"""

from __future__ import annotations

import datetime
import hashlib
import json
import os
import platform
import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from cordsim import source_hash
from cordsim.gap.jobs import SIMULATION_SOURCES, job_params
from cordsim.gap.library import plan
from cordsim.gap.space import BASELINE
from cordsim.mesh.spec import catalogue

MANIFEST = "manifest.json"
#: the rule that writes a configuration's library here (workflow/rules/gap.smk)
RULE = "gap_library_artifact"
#: the rule that checks a library against this checkout's code on a sample of its runs
REVERIFY_RULE = "gap_library_reverify"
#: how a stale library is rebuilt: the named target with the configuration that made it
REBUILD = "snakemake -j2 {configfiles}-- {rule}"


class StaleLibrary(ValueError):
    """A shipped library that this checkout and configuration would not make again."""


def _digest(value: Any) -> str:
    return hashlib.sha256(json.dumps(value, sort_keys=True).encode()).hexdigest()


def _file_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def code_hashes() -> dict[str, str]:
    """The source hashes a stamp includes: the simulation code's and the mesh code's."""
    return {"simulation": source_hash(*SIMULATION_SOURCES), "mesh": source_hash("mesh")}


def stamps(cfg: Mapping[str, Any]) -> dict[str, dict[str, str]]:
    """Run name -> ``{"job", "mesh"}`` digests for every run of ``cfg``'s library plan (its job
    parameters; its mesh's specification): a run's stamp with the code hashes."""
    gap = cfg["gap"]
    meshes = catalogue(cfg["meshes"])
    out = {}
    for run, entry in plan(gap, [BASELINE, *gap["candidates"]]).items():
        if entry["mesh"] not in meshes:
            raise ValueError(f"gap library run {run}: mesh {entry['mesh']!r} is not in "
                             f"meshes.builds; allowed: {sorted(meshes)}")
        out[run] = {"job": _digest(job_params(cfg, entry)),
                    "mesh": _digest(meshes[entry["mesh"]])}
    return out


def rebuild_command(configuration: Sequence[str], rule: str = RULE) -> str:
    """The command that rebuilds (or, ``rule`` :data:`REVERIFY_RULE`, reverifies) a library
    made with ``configuration`` (config/config.yaml first, then its overlays; the base needs no
    ``--configfile``)."""
    overlays = [f for f in configuration if Path(f).as_posix() != "config/config.yaml"]
    return REBUILD.format(configfiles="".join(f"--configfile {f} " for f in overlays), rule=rule)


def write(run_files: Sequence[str | Path], out_dir: str | Path, cfg: Mapping[str, Any],
          configuration: Sequence[str], commit: str | None) -> dict[str, Any]:
    """Copy the library runs ``run_files`` (``<run>.nc``, the whole plan of ``cfg``) into
    ``out_dir`` with their manifest, and return it. Refuses runs made by other simulation code
    (their ``source_hash`` attribute) and a set of runs that is not the plan."""
    from cordsim.io import read_netcdf
    expected = stamps(cfg)
    files = {Path(f).stem: Path(f) for f in run_files}
    if set(files) != set(expected):
        missing, extra = sorted(set(expected) - set(files)), sorted(set(files) - set(expected))
        raise ValueError(f"library runs {len(files)}: not the configuration's plan of "
                         f"{len(expected)} (missing {missing[:3]}, unplanned {extra[:3]})")
    code = code_hashes()
    wall = 0.0
    for run, path in files.items():
        attrs = read_netcdf(path).attrs
        if attrs.get("source_hash") != code["simulation"]:
            raise ValueError(f"{path}: made by simulation code {attrs.get('source_hash')!r}, "
                             f"this checkout's is {code['simulation']!r}; rerun it before "
                             "shipping")
        wall += float(attrs["wall_time_s"])
    out = Path(out_dir)
    if out.exists():
        shutil.rmtree(out)
    (out / "runs").mkdir(parents=True)
    for run, path in sorted(files.items()):
        shutil.copy2(path, out / "runs" / f"{run}.nc")
    manifest = {
        "configuration": [Path(f).as_posix() for f in configuration],
        "rebuild": rebuild_command(configuration),
        "code": code,
        "written": {"commit": commit,
                    "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
                    "machine": f"{platform.node()} ({platform.machine()}, "
                               f"{os.cpu_count()} CPUs)"},
        "simulation_wall_time_s": round(wall, 1),
        "runs": {run: {**expected[run], "sha256": _file_digest(out / "runs" / f"{run}.nc")}
                 for run in sorted(files)},
    }
    (out / MANIFEST).write_text(json.dumps(manifest, indent=1) + "\n")
    return manifest


def read_manifest(library_dir: str | Path) -> dict[str, Any]:
    path = Path(library_dir) / MANIFEST
    if not path.is_file():
        raise ValueError(f"{path}: no manifest; a shipped library is written by "
                         f"`snakemake ... -- {RULE}`")
    return json.loads(path.read_text())


def problems(library_dir: str | Path, cfg: Mapping[str, Any], code: bool = True) -> list[str]:
    """Why the shipped library in ``library_dir`` is not current for ``cfg`` (empty: it is);
    ``code=False`` leaves the code hashes out (what a reverification can mend)."""
    manifest = read_manifest(library_dir)
    out = []
    for part, value in code_hashes().items() if code else ():
        if manifest["code"][part] != value:
            out.append(f"the {part} code changed (library: {manifest['code'][part]}, this "
                       f"checkout: {value})")
    shipped, expected = manifest["runs"], stamps(cfg)
    missing, extra = sorted(set(expected) - set(shipped)), sorted(set(shipped) - set(expected))
    if missing or extra:
        out.append(f"the configuration plans {len(expected)} runs, the library holds "
                   f"{len(shipped)} (not shipped: {missing[:3]}; not planned: {extra[:3]})")
    for what in ("job", "mesh"):
        differ = sorted(r for r in set(shipped) & set(expected)
                        if shipped[r][what] != expected[r][what])
        if differ:
            label = "parameters" if what == "job" else "mesh specification"
            out.append(f"{len(differ)} runs' {label} differ from the configuration's "
                       f"(first: {differ[0]})")
    for run, entry in sorted(shipped.items()):
        path = Path(library_dir) / "runs" / f"{run}.nc"
        if not path.is_file() or _file_digest(path) != entry["sha256"]:
            out.append(f"{path}: missing or not the file the manifest lists")
    return out


def run_files(library_dir: str | Path, cfg: Mapping[str, Any]) -> list[Path]:
    """The run files of the shipped library in ``library_dir``, after checking that it is
    current for ``cfg`` (:class:`StaleLibrary` otherwise, saying why and how to rebuild)."""
    found = problems(library_dir, cfg)
    if found:
        configuration = read_manifest(library_dir)["configuration"]
        raise StaleLibrary(
            f"shipped library {library_dir} is stale: " + "; ".join(found) + ". Rebuild it "
            f"(hours on 2 cores): {rebuild_command(configuration)}; or, after a change of code "
            "that should not alter any run, check that on a sample of runs (minutes): "
            f"{rebuild_command(configuration, REVERIFY_RULE)}")
    return sorted((Path(library_dir) / "runs").glob("*.nc"))


def sample(runs: Sequence[str]) -> list[str]:
    """The runs a reverification reruns: the first training run of each effect and case
    (every effect's code on every case, the baseline and the refinement mesh's included)."""
    first: dict[tuple[str, str], str] = {}
    for run in sorted(runs):
        effect, case, design = run.split("__")
        if design.startswith("d_"):
            first.setdefault((effect, case), run)
    return sorted(first.values())


def reverify(library_dir: str | Path, rerun_files: Sequence[str | Path], cfg: Mapping[str, Any],
             commit: str | None) -> dict[str, Any]:
    """Compare the shipped runs with the same runs made by this checkout (``rerun_files``, the
    :func:`sample`): when every one is bitwise the same trajectory, restamp the manifest with
    this checkout's code hashes and record the check under ``verified``; otherwise refuse,
    naming the first run that differs (the library must then be rebuilt). The configuration must
    still plan the shipped runs with the shipped parameters."""
    from cordsim.io import read_netcdf
    library_dir = Path(library_dir)
    manifest = read_manifest(library_dir)
    found = problems(library_dir, cfg, code=False)
    if found:
        raise StaleLibrary(f"shipped library {library_dir}: " + "; ".join(found) + "; a "
                           "reverification cannot mend that: rebuild it, "
                           f"{manifest['rebuild']}")
    files = {Path(f).stem: Path(f) for f in rerun_files}
    if sorted(files) != sample(manifest["runs"]):
        raise ValueError(f"reverification: the reruns are not the sample "
                         f"{sample(manifest['runs'])}")
    for run, path in sorted(files.items()):
        new, old = read_netcdf(path), read_netcdf(library_dir / "runs" / f"{run}.nc")
        for var in ("x", "y"):
            a, b = new[var].values, old[var].values
            if a.shape != b.shape or not (a == b).all():
                diff = float(abs(a - b).max()) if a.shape == b.shape else float("nan")
                raise StaleLibrary(f"shipped library {library_dir}: run {run} differs from "
                                   f"this checkout's ({var}: largest difference {diff:.3g}); "
                                   f"rebuild it: {manifest['rebuild']}")
    code = code_hashes()
    manifest.setdefault("verified", []).append({
        "code": code, "commit": commit,
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "runs": sorted(files)})
    manifest["code"] = code
    (library_dir / MANIFEST).write_text(json.dumps(manifest, indent=1) + "\n")
    return manifest
