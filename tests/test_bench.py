"""The benchmark command runs and reports every row of docs/performance.md's table (no timing is asserted:
speed is measured by the command, not by tests)."""

import json

import pytest

from cordsim import bench


def test_benchmark_reports_every_row(tmp_path):
    out = tmp_path / "solver.json"
    assert bench.main(["--elements", "64", "--threads", "1", "--cycles", "1", "--repeats", "1",
                       "--out", str(out)]) == 0
    records = json.loads(out.read_text())
    assert {r["formulation"] for r in records} == {"full", "reduced"}
    assert {(r["formulation"], r["precision"]) for r in records} == {
        (f, p) for f in ("full", "reduced") for p in ("float64", "float32")}
    for r in records:
        for key in ("kernel_ns_per_element_cycle", "kernel_cpu_ns_per_element_cycle",
                    "kinematics_cpu_ns_per_element_cycle", "cycle_cpu_ns_per_element_cycle",
                    "cycle_over_kernel", "history_precision",
                    "bytes_per_element", "peak_rss_mb", "machine", "commit",
                    "compulsory_bytes_per_element_cycle", "triad_bandwidth_GB_s"):
            assert key in r
        assert r["memory_floor_ns_per_element_cycle"] == pytest.approx(
            r["compulsory_bytes_per_element_cycle"] / r["triad_bandwidth_GB_s"], rel=1e-12)
        assert r["kinematics_cpu_ns_per_element_cycle"] > 0.0


def test_float32_histories_take_half_their_bytes_off_the_element():
    """``--history-precision float32``: the per-element memory drops by half the QLV history
    (1 + 3 terms, 6 components, 4 bytes saved each, over the state's whole blocks of points)."""
    from cordsim.solver.elements import state_points

    engines = {p: bench._engine(64, "full", history_precision=p) for p in ("float64", "float32")}
    size = {p: bench.model_bytes_per_element(e) for p, e in engines.items()}
    ne = engines["float64"].hexes.shape[0]
    saved = 4 * 6 * 4 * state_points("full", ne) / ne
    assert size["float64"] - size["float32"] == pytest.approx(saved, rel=1e-12)
    # the element pass reads and writes the history once per cycle: twice the saving in traffic
    traffic = {p: bench.compulsory_bytes(e) for p, e in engines.items()}
    assert traffic["float64"] - traffic["float32"] == pytest.approx(2 * saved, rel=1e-12)


def test_null_law_gives_zero_stress():
    import numpy as np

    from cordsim.materials.null import NULL

    sigma, c, w = NULL.kernel(NULL.params, (), 0, np.eye(3), 1e-6)
    assert sigma == (0.0,) * 6 and c == 50.0 and w == 0.0


def test_import_makes_idle_openmp_workers_sleep_unless_told_otherwise():
    """A spinning OpenMP worker would hold a core the element threads need (cordsim/__init__):
    a fresh process gets PASSIVE; a value the user set is kept."""
    import os
    import subprocess
    import sys

    probe = "import cordsim, os; print(os.environ['OMP_WAIT_POLICY'])"
    env = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
    for given, expected in ((None, "PASSIVE"), ("ACTIVE", "ACTIVE")):
        run_env = env if given is None else {**env, "OMP_WAIT_POLICY": given}
        out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                             env=run_env, timeout=120, check=True).stdout.strip()
        assert out == expected
