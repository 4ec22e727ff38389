"""The shipped gap library's stamp (cordsim.gap.shipped): what changes a run's stamp and what
does not, the manifest round trip, every reason a copy is refused, and the copy that ships."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from cordsim.gap import shipped
from cordsim.gap.jobs import impact_section
from cordsim.gap.pipeline import SHIPPED_LIBRARY, load_config, load_library, shipped_configuration
from cordsim.io import write_netcdf

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ["config/config.yaml", "config/smoke.yaml"]


@pytest.fixture(scope="module")
def cfg():
    return load_config([ROOT / f for f in SMOKE])


def fake_runs(folder: Path, cfg, source_hash: str | None = None) -> list[Path]:
    """One small file per planned run, with the attributes a library run carries."""
    folder.mkdir(parents=True, exist_ok=True)
    code = source_hash or shipped.code_hashes()["simulation"]
    paths = []
    for k, run in enumerate(sorted(shipped.stamps(cfg))):
        ds = xr.Dataset({"y": ("x", np.linspace(0.0, 1e-3 * (k + 1), 5), {"units": "m"})},
                        coords={"x": ("x", np.linspace(0.0, 1e-3, 5), {"units": "s"})},
                        attrs={"source_hash": code, "wall_time_s": 10.0})
        write_netcdf(ds, folder / f"{run}.nc")
        paths.append(folder / f"{run}.nc")
    return paths


def test_a_material_value_restamps_every_run_and_an_emulator_option_none(cfg):
    base = shipped.stamps(cfg)
    soft = copy.deepcopy(cfg)
    soft["materials"]["cord"]["mu_Pa"] *= 1.01
    assert all(shipped.stamps(soft)[r]["job"] != base[r]["job"] for r in base)
    smooth = copy.deepcopy(cfg)
    smooth["gap"]["library"]["smoothing"] = 0.5   # read by the emulator fit, by no run
    assert shipped.stamps(smooth) == base


@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_the_working_precision_restamps_no_run(cfg, precision):
    """The gap stage runs in float64 whatever ``impact.precision`` says (its effect variants
    have no float32 form): the key is not part of a run's parameters."""
    other = copy.deepcopy(cfg)
    other["impact"]["precision"] = precision
    bare = copy.deepcopy(cfg)
    bare["impact"].pop("precision", None)
    assert shipped.stamps(other) == shipped.stamps(bare)
    assert "precision" not in impact_section(other)


def test_a_mesh_specification_restamps_only_its_runs(cfg):
    base = shipped.stamps(cfg)
    refined = cfg["gap"]["library"]["refinement"]["impact_mesh"]
    other = copy.deepcopy(cfg)
    for entry in other["meshes"]["builds"]:
        if f"impact_h{entry['element_size_mm']:g}_t{entry['pia_thickness_mm']:g}" \
                f"_{entry['symmetry']}" == refined and entry["case"] == "impact":
            entry["length_mm"] = 21.0
    changed = {r for r in base if shipped.stamps(other)[r] != base[r]}
    assert changed and all(r.startswith("refined__") for r in changed)


def test_round_trip_and_every_refusal(cfg, tmp_path):
    runs = fake_runs(tmp_path / "built", cfg)
    out = tmp_path / "shipped"
    manifest = shipped.write(runs, out, cfg, SMOKE, "abc1234")
    assert manifest["rebuild"] == ("snakemake -j2 --configfile config/smoke.yaml -- "
                                   "gap_library_artifact")
    assert manifest["code"] == shipped.code_hashes()
    assert manifest["simulation_wall_time_s"] == 10.0 * len(runs)
    assert shipped.problems(out, cfg) == []
    assert sorted(load_library(out, cfg)) == sorted(p.stem for p in runs)

    other = copy.deepcopy(cfg)
    other["materials"]["pia"]["density_kg_m3"] = 1100.0
    with pytest.raises(shipped.StaleLibrary, match=r"runs' parameters differ .* Rebuild it .*"
                       r"--configfile config/smoke.yaml -- gap_library_artifact; or, .* "
                       r"-- gap_library_reverify"):
        load_library(out, other)
    fewer = copy.deepcopy(cfg)
    fewer["gap"]["library"]["n_runs"] -= 1
    assert any("the configuration plans" in p for p in shipped.problems(out, fewer))
    first = sorted((out / "runs").glob("*.nc"))[0]
    first.write_bytes(first.read_bytes() + b"\0")
    assert shipped.problems(out, cfg) == [f"{first}: missing or not the file the manifest lists"]
    manifest["code"]["simulation"] = "0" * 16
    (out / shipped.MANIFEST).write_text(json.dumps(manifest))
    assert any("the simulation code changed" in p for p in shipped.problems(out, cfg))


def test_write_refuses_runs_of_other_code_or_not_the_plan(cfg, tmp_path):
    runs = fake_runs(tmp_path / "old", cfg, source_hash="f" * 16)
    with pytest.raises(ValueError, match="made by simulation code 'ffffffffffffffff'"):
        shipped.write(runs, tmp_path / "s", cfg, SMOKE, None)
    with pytest.raises(ValueError, match="not the configuration's plan"):
        shipped.write(runs[1:], tmp_path / "s", cfg, SMOKE, None)
    assert not (tmp_path / "s").exists()


def test_reverify_restamps_only_on_identical_trajectories(cfg, tmp_path):
    """A library stamped by other code is current again once the sample, rerun by this code,
    is bitwise the shipped trajectories; one value off by 1e-15 m refuses it."""
    runs = fake_runs(tmp_path / "built", cfg)
    out = tmp_path / "shipped"
    manifest = shipped.write(runs, out, cfg, SMOKE, "abc1234")
    manifest["code"]["simulation"] = "0" * 16
    (out / shipped.MANIFEST).write_text(json.dumps(manifest))
    assert shipped.problems(out, cfg)
    picked = shipped.sample(manifest["runs"])
    # the first training run of each effect and case: smoke's baseline, cord damage and the
    # refinement mesh's baseline on two pellets
    assert len(picked) == 6 and all(r.endswith("__d_000") for r in picked)
    reruns = [tmp_path / "built" / f"{r}.nc" for r in picked]
    with pytest.raises(ValueError, match="not the sample"):
        shipped.reverify(out, reruns[1:], cfg, "def5678")
    ds = xr.open_dataset(reruns[0], engine="h5netcdf").load()
    ds["y"].values[2] += 1e-15
    write_netcdf(ds, tmp_path / "off" / reruns[0].name)
    with pytest.raises(shipped.StaleLibrary, match=rf"run {picked[0]} differs .*\(y: largest "
                       r"difference 1e-15"):
        shipped.reverify(out, [tmp_path / "off" / reruns[0].name, *reruns[1:]], cfg, "def5678")
    assert shipped.problems(out, cfg)
    manifest = shipped.reverify(out, reruns, cfg, "def5678")
    assert shipped.problems(out, cfg) == []
    assert manifest["verified"][-1]["runs"] == picked
    assert manifest["verified"][-1]["commit"] == "def5678"
    assert manifest["written"]["commit"] == "abc1234"


def test_the_shipped_library_is_current_for_this_checkout():
    """The copy in the repository is what `cordsim diagnose` uses by default: a change to the
    simulation code, the mesh code or a library-run value without rebuilding it
    (`snakemake -j2 --configfile config/gap_medium.yaml -- gap_library_artifact`) fails here."""
    config = shipped_configuration(SHIPPED_LIBRARY)
    assert [p.relative_to(ROOT).as_posix() for p in config] == ["config/config.yaml",
                                                                "config/gap_medium.yaml"]
    assert shipped.problems(SHIPPED_LIBRARY, load_config(config)) == []
