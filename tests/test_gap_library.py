"""The library, emulator and virtual experiment on real (tiny) simulations.

A coarse 6 mm quarter impact model (1.5 mm elements, Table 1 Ogden + QLV cord, Ogden pia, no
pre-stretch) through the first 2 ms of loading at 2.5-3.5 m/s (short and slow so the tiny model
stays valid and each run takes seconds), with one simulated nuisance left free (the impact
velocity; friction and cross-section fixed by degenerate bounds): the emulator fitted on three
runs must reproduce a fourth, fresh run; a virtual experiment made from the model must diagnose
as ``none`` without its truth file ever being opened."""

from __future__ import annotations

import builtins
import io
import json

import numpy as np
import pytest
from numba import set_num_threads

from cordsim.gap import emulator, space
from cordsim.gap.diagnose import diagnose
from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.library import Case, grid, load_runs, plan, run_case, scaled_mesh
from cordsim.gap.trials import read_experiment
from cordsim.gap.virtual_experiment import VirtualSettings, generate
from cordsim.mesh import MeshSpec
from cordsim.mesh import build as build_mesh

CORD = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0}
PIA = {"model": "ogden", "mu_Pa": 42000.0, "alpha": 12.58, "nu": 0.49, "density_kg_m3": 1130.0}
QLV = {"reading": "overstress", "prony": [{"G": 0.033, "beta_per_s": 2.0},
                                         {"G": 0.296, "beta_per_s": 13.0},
                                         {"G": 0.406, "beta_per_s": 406.0}]}
MATERIALS = {"cord": {**CORD, "viscoelastic": QLV}, "pia": PIA}
IMPACT = {"pellets": [{"name": "I", "face_area_mm2": 314.0}], "pellet_mass_g": 7.0,
          "velocity_m_s": 4.5, "fillet_mm": 0.5, "pellet_length_mm": 10.0, "prestretch": 0.0,
          "end_time_ms": 2.2, "output_interval_us": 20.0, "field_interval_us": 100.0,
          "relax_tolerance": 1e-3,
          # first touch of the coarse pia: the penalty's energy error is 5-50% of the then tiny
          # total (~1e-9 J) for a few cycles; this test checks the gap machinery, not the solver
          "energy_tolerance": 0.5}
LIBRARY = {"grid_step_ms": 0.05, "impact_window_ms": 2.0, "compression_step": 0.01,
           "final_compression": 0.5, "indentation_rates": []}
NUIS = {"friction": (0.1, 0.1), "velocity_m_s": (2.5, 3.5), "cord_scale": (1.0, 1.0)}
GAP = {"library": {"impact_mesh": "impact_h1.5_t0.13_quarter",
                   "indentation_mesh": "indentation_h0.8_t0.13_quarter",
                   "n_runs": 0, "n_baseline": 3, "n_validation": 1, "seed": 5},
       "nuisance": {k: list(v) for k, v in NUIS.items()},
       "cases": {"impact_pellets": ["I"], "indentation_rates_per_s": []}}


@pytest.fixture(scope="module")
def mesh():
    set_num_threads(1)
    return build_mesh(MeshSpec("impact", 7e-3, 5e-3, 0.13e-3, 6e-3, 1.5e-3, "quarter"))


@pytest.fixture(scope="module")
def runs(mesh):
    """The planned baseline library (3 training, 1 validation run) simulated."""
    out = {}
    for name, p in plan(GAP, ["none"]).items():
        out[name] = run_case(Case.from_key(p["case"]), mesh, MATERIALS, p["point"], IMPACT, {},
                             LIBRARY)
    return out


def test_plan_names_designs_and_ranges():
    runs = plan(GAP, ["none"])
    assert sorted(runs) == ["none__impact_I__d_000", "none__impact_I__d_001",
                            "none__impact_I__d_002", "none__impact_I__v_000"]
    v = [r["point"]["velocity_m_s"] for r in runs.values()]
    assert all(2.5 <= x <= 3.5 for x in v) and len(set(v)) == 4
    # Latin hypercube: the three training velocities fall in three different thirds
    thirds = sorted(int((x - 2.5) / (1.0 / 3.0)) for x in v[:3])
    assert thirds == [0, 1, 2]
    with pytest.raises(ValueError, match="gap.nuisance.friction"):
        plan({**GAP, "nuisance": {**GAP["nuisance"], "friction": [0.3, 0.1]}}, ["none"])


def test_plan_gives_a_candidate_its_own_library_size():
    lib = {**GAP["library"], "n_runs": 2, "n_runs_by_effect": {"pia_failure": 5}}
    runs = plan({**GAP, "library": lib}, ["none", "cord_damage", "pia_failure"])
    count = {e: sum(1 for r in runs if r.startswith(f"{e}__") and "__d_" in r)
             for e in ("none", "cord_damage", "pia_failure")}
    assert count == {"none": 3, "cord_damage": 2, "pia_failure": 5}
    with pytest.raises(ValueError, match=r"n_runs_by_effect: \['fluid_flow'\]"):
        plan({**GAP, "library": {**lib, "n_runs_by_effect": {"fluid_flow": 3}}},
             ["none", "pia_failure"])


def test_plan_repeats_the_baseline_on_the_refinement_mesh():
    """``refinement``: every baseline run again on the finer mesh at the same point (the
    discretisation mode is their difference); the other effects' runs are not repeated."""
    lib = {**GAP["library"], "n_runs": 2,
           "refinement": {"impact_mesh": "impact_h1.2_t0.13_quarter"}}
    runs = plan({**GAP, "library": lib}, ["none", "cord_damage"])
    refined = {r: p for r, p in runs.items() if p["effect"] == space.REFINED}
    assert sorted(refined) == ["refined__impact_I__d_000", "refined__impact_I__d_001",
                               "refined__impact_I__d_002", "refined__impact_I__v_000"]
    for name, p in refined.items():
        base = runs[name.replace("refined", "none", 1)]
        assert p["point"] == base["point"] and p["case"] == base["case"]
        assert (p["mesh"], base["mesh"]) == ("impact_h1.2_t0.13_quarter",
                                             "impact_h1.5_t0.13_quarter")
    assert {p["mesh"] for p in runs.values() if p["effect"] == "cord_damage"} == {
        "impact_h1.5_t0.13_quarter"}
    with pytest.raises(ValueError, match="the library's own mesh"):
        plan({**GAP, "library": {**lib, "refinement": {"impact_mesh": lib["impact_mesh"]}}},
             ["none"])
    with pytest.raises(ValueError, match=r"refinement: unknown keys \['impact'\]"):
        plan({**GAP, "library": {**lib, "refinement": {"impact": "x"}}}, ["none"])


def test_scaled_mesh_scales_the_section_only(mesh):
    m = scaled_mesh(mesh, 1.1)
    np.testing.assert_allclose(m.nodes[:, :2], 1.1 * mesh.nodes[:, :2])
    np.testing.assert_array_equal(m.nodes[:, 2], mesh.nodes[:, 2])
    with pytest.raises(ValueError, match="cord_scale = 2"):
        scaled_mesh(mesh, 2.0)


def test_emulator_reproduces_a_fresh_simulation(runs):
    """Three runs over 2.5-3.5 m/s; the fresh fourth run (3.01 m/s) within 0.5% of its peak
    (RMS): in the loading phase the displacement scales nearly linearly with velocity (the
    spline's linear tail), what is left is the curvature. Measured 0.034% (max 0.07%); the
    bound leaves room for solver changes that move every run alike."""
    groups = load_runs(runs)
    train, val = groups[("none", "impact_I", "d")], groups[("none", "impact_I", "v")]
    dims = space.dimensions("none", NUIS, "impact")
    assert [d.key for d in dims] == ["velocity_m_s"]
    em = emulator.fit(dims, train["x"], train["points"], train["Y"])
    check = emulator.validate(em, val["points"], val["Y"])
    assert check.rms_rel < 0.005, check
    np.testing.assert_allclose(train["x"], grid("impact", LIBRARY))
    # the emulator interpolates its own runs exactly (smoothing 0)
    np.testing.assert_allclose(em.predict(train["points"][0]), train["Y"][0], atol=1e-12)


def test_virtual_experiment_diagnoses_without_reading_its_truth(runs, mesh, tmp_path,
                                                               monkeypatch):
    """Baseline virtual data (one trial, noise 20 um, timing offset) on a 1.4 mm mesh (not the
    library's 1.5 mm): labelled virtual, the truth in its own folder, and the diagnosis -- which
    never opens the truth -- finds no significant gap (cause none)."""
    other = build_mesh(MeshSpec("impact", 7e-3, 5e-3, 0.13e-3, 6e-3, 1.4e-3, "quarter"))
    truth = generate(tmp_path, {}, 11, [Case("impact", "I")], {"impact": other}, MATERIALS,
                     IMPACT, {}, LIBRARY, NUIS, VirtualSettings(n_trials=1))
    assert truth["label"] == "none" and truth["source"] == "virtual"
    saved = json.loads((tmp_path / "truth" / "truth.json").read_text())
    assert saved["trials"][0]["velocity_m_s"] == truth["trials"][0]["velocity_m_s"]
    real_open = builtins.open

    def guarded(path, *a, **k):
        if "truth" in str(path):
            raise AssertionError(f"the diagnosis opened {path}")
        return real_open(path, *a, **k)

    monkeypatch.setattr(builtins, "open", guarded)
    monkeypatch.setattr(io, "open", guarded)
    trials = read_experiment(tmp_path / "experiment")
    assert [t.source for t in trials] == ["virtual"]
    groups = load_runs(runs)
    g = groups[("none", "impact_I", "d")]
    ems = {("none", "impact_I"): emulator.fit(space.dimensions("none", NUIS, "impact"),
                                              g["x"], g["points"], g["Y"])}
    rep = diagnose(trials, ems, DiagnosisSettings(calibration=("impact_I",), candidates=(),
                                                  pairs=False, n_starts=1))
    assert rep.cause == "none", rep.cause_reason
    assert rep.data_source == "virtual"


def test_indentation_case_gives_force_on_the_compression_grid():
    """The indentation channel: a 5 mm long coarse porcine quarter model at 50 /s (mass scaled
    to 5 us, so the run is a few thousand cycles) to 20% compression: the force on the 0.01 grid
    starts at the 0.2 N preload (the run's zero is the first cycle at or above it; the window
    allows the contact chatter of one output step) and rises."""
    mesh = build_mesh(MeshSpec("indentation", 4.5e-3, 3.15e-3, 0.13e-3, 5e-3, 1.2e-3, "quarter"))
    model = {"preload_N": 0.2, "face_area_mm2": 19.6, "fillet_mm": 0.2,
             "indenter_length_mm": 5.0, "indenter_friction": 0.1, "support_friction": 0.1,
             "formulation": "full", "penalty_scale": 0.1, "output_step": 0.0025}
    settings = {**LIBRARY, "final_compression": 0.2,
                "indentation_rates": [{"rate_per_s": 50.0, "target_dt_us": 5.0}]}
    ds = run_case(Case("indentation", "50"), mesh, MATERIALS,
                  {"friction": 0.1, "cord_scale": 1.0}, {}, {"model": model}, settings)
    np.testing.assert_allclose(ds.x.values, np.arange(0.0, 0.205, 0.01), atol=1e-12)
    f = ds.y.values
    assert 0.15 < f[0] < 0.4 and f[-1] > 2 * f[0]
    with pytest.raises(ValueError, match="no entry for rate 5"):
        run_case(Case("indentation", "5"), mesh, MATERIALS, {"friction": 0.1}, {},
                 {"model": model}, settings)


def test_load_library_skips_a_killed_write_and_names_a_truncated_run(tmp_path):
    """``.<run>.XXXX.nc`` (a write killed before its rename) is no run; a truncated run is an
    error naming its file, not h5py's anonymous OSError."""
    import xarray as xr

    from cordsim.gap.pipeline import load_library
    from cordsim.io import write_netcdf

    write_netcdf(xr.Dataset({"u": ("t", [0.0, 1.0], {"units": "m"})}), tmp_path / "a.nc")
    (tmp_path / ".b.nc.x7q2.nc").write_bytes(b"\x89HDF\r\n")
    assert list(load_library(tmp_path, {})) == ["a"]
    (tmp_path / "b.nc").write_bytes((tmp_path / "a.nc").read_bytes()[:100])
    with pytest.raises(OSError, match=rf"{tmp_path / 'b.nc'}: not a readable netCDF file"):
        load_library(tmp_path, {})


def test_the_oracle_sees_a_hidden_compliant_support_and_nothing_in_baseline_data(mesh,
                                                                               tmp_path):
    """The same tiny model (2 ms of loading) with the support on a 0.05 mm/N mount (1 ms): the
    oracle's signal-to-noise (the effect's change on the same specimen over the noise sd) is
    1.06 at 20 um noise, so above the benchmark's 3 at 5 um (it scales as 1 / noise: 4.2), and
    exactly 0 without a hidden effect; the trials are digitised to the 10 um quantum."""
    vs = VirtualSettings(n_trials=1, oracle=True, noise_displacement=5e-6,
                         noise_correlation=0.5e-3, quantum=1e-5, clip_specimens=False)
    hidden = {"compliant_support": {"compliance_mm_per_N": 0.05, "relaxation_ms": 1.0}}
    truth = generate(tmp_path / "support", hidden, 12, [Case("impact", "I")], {"impact": mesh},
                     MATERIALS, IMPACT, {}, LIBRARY, NUIS, vs)
    assert truth["oracle_snr"] == pytest.approx(4.0 * 1.0612501654616535, rel=1e-6)
    trial = read_experiment(tmp_path / "support" / "experiment")[0]
    assert np.allclose(trial.y / 1e-5, np.round(trial.y / 1e-5), atol=1e-6)
    none = generate(tmp_path / "none", {}, 12, [Case("impact", "I")], {"impact": mesh},
                    MATERIALS, IMPACT, {}, LIBRARY, NUIS, vs)
    assert none["oracle_snr"] == 0.0
