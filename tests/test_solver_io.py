"""CLI scenario run, dataset contract (units/long_name), VTU writer, quiet progress."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from cordsim.cli import main
from cordsim.io import read_netcdf
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.progress import Progress
from cordsim.solver.vtu import write_result_vtu, write_vtu

SCENARIO = """
mesh: {box: {size_mm: [2, 2, 6], divisions: [2, 2, 6]}}
parts: {box: {formulation: full, material: {model: linear_elastic, E_Pa: 1.0e+6, nu: 0.3,
                                            density_kg_m3: 1000}}}
bcs:
  - {node_set: zmin, components: [0, 1, 2], kind: fixed}
  - {node_set: zmax, components: [2], kind: velocity, value_m_s: -0.1}
run: {end_time_ms: 0.5, output_interval_ms: 0.1, field_times_ms: [0.5]}
output: OUT
"""


def test_cli_run_writes_dataset_with_units(tmp_path, elastic):
    out = tmp_path / "res.nc"
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO.replace("OUT", str(out)))
    assert main(["run", str(scenario)]) == 0
    ds = read_netcdf(out)
    for name, var in ds.data_vars.items():
        assert var.attrs.get("units") and var.attrs.get("long_name"), name
    # the top moved 0.1 m/s x 0.5 ms = 50 um (velocity BC exact to round-off)
    top = np.isclose(box_mesh((2e-3, 2e-3, 6e-3), (2, 2, 6)).nodes[:, 2], 6e-3)
    u = ds.displacement.values[-1][top, 2]
    assert u == pytest.approx(-0.1 * float(ds.field_time[-1]), rel=1e-9)
    assert ds.time.size >= 5
    vtu = tmp_path / "res.vtu"
    mesh = box_mesh((2e-3, 2e-3, 6e-3), (2, 2, 6))
    write_result_vtu(vtu, ds, mesh.nodes, mesh.hexes)
    names = {a.get("Name") for a in ET.parse(vtu).getroot().iter("DataArray")}
    assert {"displacement", "max_principal_strain", "max_effective_strain_rate"} <= names


def test_energy_blow_up_stops_the_run(tmp_path, capsys):
    """A one-element-thick free column is unstable at the L = V / A_max, 0.9 step (its
    dilatational corner mode is faster than c / L): the energy check must stop it loudly (one
    line, exit status 1) and leave no output file."""
    out = tmp_path / "res.nc"
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO.replace("OUT", str(out)).replace("[2, 2, 6]}}", "[1, 1, 3]}}"))
    assert main(["run", str(scenario)]) == 1
    assert "energy balance error" in capsys.readouterr().err
    assert not out.exists()


def test_vtu_round_trip(tmp_path):
    mesh = box_mesh((1.0, 2.0, 3.0), (2, 1, 1))
    path = tmp_path / "m.vtu"
    write_vtu(path, mesh.nodes, mesh.hexes, point_data={"u": mesh.nodes * 2},
              cell_data={"strain": np.array([0.1, 0.2])})
    root = ET.parse(path).getroot()
    piece = root.find("UnstructuredGrid/Piece")
    assert piece.get("NumberOfPoints") == str(len(mesh.nodes))
    arrays = {a.get("Name"): np.array(a.text.split(), float) for a in root.iter("DataArray")}
    assert np.array_equal(arrays["coordinates"].reshape(-1, 3), mesh.nodes)
    assert np.array_equal(arrays["connectivity"].reshape(-1, 8), mesh.hexes)
    assert np.array_equal(arrays["strain"], [0.1, 0.2])
    with pytest.raises(ValueError, match="cell_data\\['strain'\\] has 1 rows; needs 2"):
        write_vtu(path, mesh.nodes, mesh.hexes, cell_data={"strain": np.array([0.1])})


def test_progress_quiet_when_not_a_terminal():
    buf = io.StringIO()
    p = Progress(1.0, stream=buf)
    p.update(10, 0.5, force=True)
    assert buf.getvalue() == ""
    p = Progress(1.0, enabled=True, stream=buf)
    p.update(10, 0.5, force=True)
    assert "cycle 10" in buf.getvalue() and "50.0%" in buf.getvalue()
