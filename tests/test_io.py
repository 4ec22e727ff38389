"""Atomic writers: readable results, nothing left behind by a failed write; netCDF attributes
that round-trip as the code reads them, in CF form."""

import json
import os

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from cordsim.io import atomic_path, listed, read_netcdf, write_csv, write_netcdf


def test_atomic_writes_leave_no_temporary_and_honour_the_umask(tmp_path):
    """A written result is readable as any ordinary file (mkstemp alone would leave it 0600) and
    a failed write leaves neither the target nor a temporary behind."""
    target = tmp_path / "a.csv"
    write_csv(pd.DataFrame({"a": [1]}), target)
    mask = os.umask(0)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask
    with pytest.raises(RuntimeError):
        with atomic_path(tmp_path / "b.csv") as tmp:
            tmp.write_text("partial")
            raise RuntimeError("simulation failed")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]


def small_dataset() -> xr.Dataset:
    """Two variables, a label coordinate, and attributes of every kind a run writes."""
    return xr.Dataset(
        {"force": (("time", "part"), np.ones((3, 2)), {"units": "N", "long_name": "force"}),
         "count": (("time",), np.arange(3))},
        coords={"time": ("time", [0.0, 1e-3, 2e-3], {"units": "s"}),
                "part": ("part", ["cord", "pia"])},
        attrs={"added_mass_kg": 0.0, "cycles": np.int64(202), "pellet": "I",
               "pellet_separated": False, "relax_restored": np.bool_(True),
               "mesh": {"case": "impact", "element_size": 1.5e-3}, "target_dt_s": None,
               "max_deformation_m": np.float64(1.25e-3)})


def test_netcdf_round_trip_keeps_numbers_and_booleans_and_follows_cf(tmp_path, caplog):
    ds = small_dataset()
    write_netcdf(ds, tmp_path / "a.nc", source="smoke")
    assert "long_name" not in ds["count"].attrs  # the caller's dataset is left as it was
    assert "count" in caplog.text and "without units" in caplog.text  # named, not invented
    back = read_netcdf(tmp_path / "a.nc")
    a = back.attrs
    assert a["Conventions"] == "CF-1.10" and a["source"] == "smoke"
    assert a["added_mass_kg"] == 0.0 and isinstance(a["added_mass_kg"], (float, np.floating))
    assert a["cycles"] == 202 and isinstance(a["cycles"], (int, np.integer))
    assert float(a["max_deformation_m"]) == 1.25e-3
    assert a["pellet_separated"] is False and a["relax_restored"] is True
    assert a["pellet"] == "I" and str(a["pellet"]) == "I"
    assert json.loads(a["mesh"]) == {"case": "impact", "element_size": 1.5e-3}
    assert json.loads(a["target_dt_s"]) is None
    assert np.array_equal(back["force"].values, ds["force"].values)
    assert list(back["part"].values) == ["cord", "pia"]
    for name, var in back.variables.items():
        assert var.attrs.get("long_name"), name
    assert back["force"].attrs["units"] == "N" and back["count"].attrs["long_name"] == "count"
    # the file as stored: booleans are int8 0 / 1, named in boolean_attributes
    with xr.open_dataset(tmp_path / "a.nc", engine="h5netcdf") as raw:
        assert raw.attrs["pellet_separated"] == 0 and raw.attrs["relax_restored"] == 1
        assert raw.attrs["boolean_attributes"] == "pellet_separated relax_restored"


def test_netcdf_source_must_be_one_of_the_known(tmp_path):
    with pytest.raises(ValueError, match="source = 'measured'; allowed: simulated, virtual"):
        write_netcdf(small_dataset(), tmp_path / "a.nc", source="measured")
    assert not (tmp_path / "a.nc").exists()


def test_listing_skips_what_a_killed_atomic_write_leaves(tmp_path):
    """A kill between an atomic write and its rename leaves ``.<name>.XXXX.nc``: not a result."""
    write_netcdf(small_dataset(), tmp_path / "run.nc")
    (tmp_path / ".other.nc.k3x9_a1.nc").write_bytes(b"partial")  # atomic_path's mkstemp form
    assert listed(tmp_path, "*.nc") == [tmp_path / "run.nc"]


def test_truncated_netcdf_is_an_error_naming_the_file(tmp_path):
    path = tmp_path / "run.nc"
    write_netcdf(small_dataset(), path)
    path.write_bytes(path.read_bytes()[:200])
    with pytest.raises(OSError, match=rf"{path}: not a readable netCDF file .*rerun the job"):
        read_netcdf(path)
