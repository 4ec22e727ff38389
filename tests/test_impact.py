"""Impact case: metrics against hand-computed cases, the pre-stretched state against the
analytic uniaxial force, and the pellet-cord momentum exchange, on a short coarse quarter model.

The cord is the Table 1 Ogden law without the Prony terms: in the ``overstress`` reading that is
exactly the relaxed cord the pre-stretch stage produces (long-term factor 1)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from numba import set_num_threads

from cordsim.materials import build
from cordsim.materials.uniaxial import uniaxial_response
from cordsim.mesh import MeshSpec
from cordsim.mesh import build as build_mesh
from cordsim.plan import impact as impact_plan
from cordsim.validation import impact as impact_validation
from cordsim.scenarios import impact, impact_metrics, impact_model, metrics
from cordsim.scenarios.common import build_parts
from cordsim.scenarios.impact_settings import (ImpactSettings, Pellet, pellet_from_config,
                                               pellet_velocities, relax_key, settings_from_config)
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.dynamics import interval_mean_force, run_dynamic
from cordsim.solver.engine import Engine
from cordsim.solver.model import RunSettings
from cordsim.solver.relax import restore

CORD = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0}
PIA = {"model": "ogden", "mu_Pa": 42000.0, "alpha": 12.58, "nu": 0.49, "density_kg_m3": 1130.0}


@pytest.fixture(scope="module")
def materials():
    return {"cord": CORD, "pia": PIA}


@pytest.fixture(scope="module")
def mesh():
    """Coarse bovine section (7 x 5 mm semi-axes, 0.13 mm pia), 8 mm long, quarter model."""
    set_num_threads(1)  # tiny mesh: threads only add overhead on the shared machine
    return build_mesh(MeshSpec("impact", 7e-3, 5e-3, 0.13e-3, 8e-3, 1.5e-3, "quarter"))


# --- metrics on hand-computable cases ------------------------------------------------------

def test_section_area_of_a_sheared_box_section():
    """A 2 x 3 mm box section cut at z = 0: 6 mm^2; after x' = A x with the in-plane block
    [[1.2, 0.3], [0, 0.5]] the area is det = 0.6 times that (exact for affine maps)."""
    box = box_mesh((2e-3, 3e-3, 4e-3), (2, 3, 2))
    quads, elems = metrics.plane_faces(box.hexes, box.node_sets["zmin"])
    assert len(quads) == 6 and np.all(box.nodes[quads, 2] == 0.0)
    assert metrics.section_area(box.nodes, quads) == pytest.approx(6e-6, rel=1e-12)
    A = np.array([[1.2, 0.3, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 1.0]])
    x = box.nodes @ A.T
    assert metrics.section_area(x, quads) == pytest.approx(0.6 * 6e-6, rel=1e-12)
    left = (box.nodes[quads].mean(axis=1)[:, 0] < 1e-3).astype(float)  # the x < 1 mm half
    assert metrics.section_area(x, quads, left) == pytest.approx(0.3 * 6e-6, rel=1e-12)


def test_thickness_and_compression():
    x = np.array([[0.0, -1.0, 0.0], [0.0, 4.0, 0.0], [1.0, 2.0, 0.0]]) * 1e-3
    h = metrics.transverse_thickness(x, np.array([0, 1, 2]))
    assert h == pytest.approx(5e-3)
    assert metrics.transverse_thickness(x, np.array([1, 2])) == pytest.approx(2e-3)
    np.testing.assert_allclose(metrics.transverse_compression([5e-3, 2e-3], 5e-3), [0.0, 0.6])
    # the same 3 mm lost over the 6 mm depth the section had before it was pre-stretched
    np.testing.assert_allclose(metrics.transverse_compression([5e-3, 2e-3], 5e-3, 6e-3),
                               [0.0, 0.5])
    with pytest.raises(ValueError, match="depth = 0"):
        metrics.transverse_compression(1.0, 0.0)


def test_volume_fractions_hand_case():
    """Four cord elements (volumes 1, 2, 3, 4) with rates 10, 80, 100, 50: 5 / 10 above 77.22;
    pia elements at z = 1, 5, 30 mm with a zone of 20 mm pellet + 10 mm cord (|z| <= 20 mm): the
    one at 30 mm is out, so strains 0.1 (V 1) and 0.3 (V 3) give 3/4 at or above 0.2."""
    part = np.array([0, 0, 0, 0, 1, 1, 1])
    vol = np.array([1.0, 2.0, 3.0, 4.0, 1.0, 3.0, 5.0])
    rate = np.array([10.0, 80.0, 100.0, 50.0, 0.0, 0.0, 0.0])
    strain = np.array([0.0, 0.0, 0.0, 0.0, 0.1, 0.3, 0.9])
    z = np.array([0.0, 0.0, 0.0, 0.0, 1e-3, 5e-3, 30e-3])
    vf = metrics.volume_fractions(rate, strain, vol, part, ("cord", "pia"), z, 77.22, 20e-3,
                                  10e-3, np.array([0.0, 60.0]), np.array([0.2, 0.5]))
    assert vf.cord_fraction_above_rate == pytest.approx(0.5)
    np.testing.assert_allclose(vf.cord_rate.fraction, [1.0, 0.5])
    np.testing.assert_allclose(vf.pia_strain.fraction, [0.75, 0.0])


# --- settings -------------------------------------------------------------------------------

def test_separation_index_after_the_peak():
    """The first force-free row after the peak displacement; a force-free row before the peak
    (the pellet not yet arrived) does not count; None while the pellet still presses."""
    d = np.array([0.0, 1.0, 3.0, 4.0, 3.5, 2.0, 1.0])
    f = np.array([0.0, 2.0, 1.0, 0.5, 0.2, 0.0, 0.0])
    assert impact_metrics.separation_index(d, f) == 5
    assert impact_metrics.separation_index(d, np.r_[f[:5], 0.1, 0.1]) is None
    ds = xr.Dataset({"pellet_displacement_sampled": ("t", d), "pellet_force_sampled": ("t", f)})
    assert impact_metrics.sampled_contact_end(ds) == 5
    ds["pellet_force_sampled"] = ("t", np.full(7, 0.1))
    assert impact_metrics.sampled_contact_end(ds) == 6  # no separation: the record's end


def test_bad_settings_name_key_value_and_range():
    with pytest.raises(ValueError, match=r"prestretch = 0\.7 .*\[0, 0\.5\)"):
        ImpactSettings(prestretch=0.7)
    with pytest.raises(ValueError, match=r"face_area_mm2 = 0\.0"):
        Pellet("I", 0.0)
    with pytest.raises(ValueError, match="keys = \\['bogus'\\]"):
        settings_from_config({"mesh": "m", "bogus": 1.0})
    with pytest.raises(ValueError, match="pellets\\[\\].name = 'IV'"):
        pellet_from_config({"pellets": [{"name": "I", "face_area_mm2": 314.0}]}, "IV")
    with pytest.raises(ValueError, match="precision = 'float16' is out of range; allowed: "
                                         "float64, float32"):
        settings_from_config({"mesh": "m", "precision": "float16"})


def test_config_section_converts_units():
    s = settings_from_config({"mesh": "m", "end_time_ms": 3.0, "gap_mm": 0.1,
                              "output_interval_us": 5.0, "sample_rate_Hz": 4500.0})
    assert (s.end_time, s.gap, s.output_interval) == pytest.approx((3e-3, 1e-4, 5e-6))
    p = pellet_from_config({"pellets": [{"name": "III", "face_area_mm2": 78.5}],
                            "pellet_mass_g": 7.0, "velocity_m_s": 4.5, "fillet_mm": 0.5,
                            "pellet_length_mm": 10.0}, "III")
    assert p.radius == pytest.approx(5.0e-3, rel=1e-3)  # 78.5 mm^2 is the 5 mm radius face


# --- the workflow's runs and tables --------------------------------------------------------

def test_plan_names_every_pellet_and_reading():
    section = {"mesh": "m", "readings": ["overstress", "normalized"], "end_time_ms": 5.0,
               "pellets": [{"name": "I", "face_area_mm2": 314.0},
                           {"name": "III", "face_area_mm2": 78.5}]}
    mats = {"cord": {**CORD, "viscoelastic": {"reading": "overstress", "prony": []}},
            "pia": PIA, "pia_linear": {}}
    runs = impact_plan.plan({**section, "velocity_m_s": 4.5}, mats, VELOCITIES)
    assert sorted(runs) == ["III_normalized", "III_overstress", "I_normalized", "I_overstress"]
    run = runs["III_normalized"]
    assert run["section"]["pellets"] == [{"name": "III", "face_area_mm2": 78.5}]
    assert run["materials"]["cord"]["viscoelastic"]["reading"] == "normalized"
    assert set(run["materials"]) == {"cord", "pia"}  # pia_linear changes do not rerun impacts
    assert mats["cord"]["viscoelastic"]["reading"] == "overstress"  # the config is not mutated


def test_loading_mean_rate_is_the_strain_at_maximum_deformation_over_the_loading_time():
    """A homogeneous isochoric compression at constant logarithmic rate r from first contact
    (t = 0.2 ms) to the pellet's maximum deformation (t = 1.4 ms) and back: the loading-mean
    rate is r exactly (the effective measure of ln U over the loading time), in every element,
    even though the field frames straddle the peak and the motion reverses after it."""
    from cordsim.solver import hex8
    from cordsim.solver.boxmesh import box_mesh
    mesh = box_mesh((2e-3, 3e-3, 4e-3), (2, 2, 2))
    B = hex8.reference_geometry(mesh.nodes, mesh.hexes, hex8.DN_GAUSS, hex8.N_GAUSS,
                                hex8.HOURGLASS_BASE)[1]
    r, t_contact, t_peak = 150.0, 0.2e-3, 1.4e-3
    field_times = np.arange(0.0, 2.05e-3, 0.1e-3)
    times = np.arange(0.0, 2.0e-3, 0.01e-3)

    def strain(t):  # log strain in y since contact, rising to the peak and falling after it
        return -r * np.clip(np.minimum(t, 2 * t_peak - t) - t_contact, 0.0, None)

    def displacement(t):
        e = strain(t)
        F = np.diag([np.exp(-e / 2), np.exp(e), np.exp(-e / 2)])
        return mesh.nodes @ F.T - mesh.nodes
    ds = xr.Dataset({
        "displacement": (("field_time", "node", "component"),
                         np.stack([displacement(t) for t in field_times])),
        "pellet_displacement": ("time", -strain(times)),
        "time_from_contact": ("time", times - t_contact)},
        coords={"time": times, "field_time": field_times})
    eng = SimpleNamespace(X=mesh.nodes, hexes=mesh.hexes, B=B)
    rate = impact_metrics.loading_mean_strain_rate(eng, ds)
    np.testing.assert_allclose(rate.values, r, rtol=1e-9)
    assert rate.attrs["loading_time_s"] == pytest.approx(t_peak - t_contact)


VELOCITIES = pd.DataFrame({"pellet": ["I", "II", "III"], "min_m_s": [2.6, 2.2, 2.8],
                           "average_m_s": [3.2, 2.9, 3.5], "max_m_s": [5.0, 4.6, 5.1]})


def test_plan_gives_the_pellets_the_common_average_their_trials_average_or_the_reported_speed():
    section = {"mesh": "m", "readings": ["overstress"], "velocity_m_s": 4.5,
               "pellets": [{"name": "I", "face_area_mm2": 314.0},
                           {"name": "III", "face_area_mm2": 78.5}]}
    mats = {"cord": {**CORD, "viscoelastic": {"reading": "overstress", "prony": []}},
            "pia": PIA}

    def speeds(source):
        runs = impact_plan.plan({**section, "velocity_source": source}, mats, VELOCITIES)
        assert all("velocity_source" not in r["section"] for r in runs.values())
        return {r["pellet"]: r["section"]["velocity_m_s"] for r in runs.values()}
    assert speeds("trial_average") == {"I": 3.2, "III": 3.5}
    # the mean over the table's three pellets, not only the two configured: (3.2 + 2.9 + 3.5) / 3
    assert speeds("common_average") == pytest.approx({"I": 3.2, "III": 3.2}, rel=1e-12)
    assert speeds("reported") == {"I": 4.5, "III": 4.5}
    with pytest.raises(ValueError, match="velocity_source = 'nominal'"):
        speeds("nominal")
    with pytest.raises(ValueError, match=r"no row for pellets \['III'\]"):
        pellet_velocities({**section, "velocity_source": "trial_average"},
                          VELOCITIES[VELOCITIES.pellet != "III"])


def test_runs_share_a_relaxation_when_they_differ_only_after_it():
    # the pellet, its velocity and the run's end act after the relaxation: one group per reading
    section = {"mesh": "m", "readings": ["overstress", "normalized"], "prestretch": 0.08,
               "max_dt_us": 2.0, "velocity_m_s": 4.5, "end_time_ms": 5.0,
               "pellets": [{"name": "I", "face_area_mm2": 314.0},
                           {"name": "III", "face_area_mm2": 78.5}]}
    mats = {"cord": {**CORD, "viscoelastic": {"reading": "overstress", "prony": []}},
            "pia": PIA}
    runs = {name: {**spec, "mesh": "impact_h0.8_t0.13_quarter"}
            for name, spec in impact_plan.plan(section, mats, VELOCITIES).items()}
    base = runs["I_overstress"]
    faster = {**base, "section": {**base["section"], "velocity_m_s": 5.0,
                                  "end_at": "max_deformation"}}
    stiffer = {**base, "section": {**base["section"], "max_dt_us": 1.0}}
    group = impact_plan.relax_group
    assert group(base) == group(runs["III_overstress"]) == group(faster)
    assert group(base) != group(runs["I_normalized"])
    assert group(stiffer) != group(base)  # max_dt bounds the relaxation's step
    groups = impact_plan.relax_groups({**runs, "faster": faster})
    assert len(groups) == 2 and all(g.startswith("impact_h0.8_t0.13_quarter_") for g in groups)
    assert groups[group(faster)]["section"] == {"prestretch": 0.08, "max_dt_us": 2.0}


def _fake_run(pellet, reading, compression, area, fraction):
    """A run dataset with only the attributes the tables read."""
    return xr.Dataset(attrs={"pellet": pellet, "reading": reading, "mesh_name": "m",
                             "max_transverse_compression": compression,
                             "max_area_reduction_cord": area,
                             "cord_fraction_above_rate_threshold": fraction,
                             "model_fraction": 0.25})


def test_reading_comparison_and_reproduction_rows():
    """Pellet I, paper 63% / 37%: overstress 0.60 / 0.37 gives |rel| 0.0476 and 0, mean 0.0238;
    normalized 0.63 / 0.333 gives 0 and 0.1, mean 0.05."""
    runs = {"I_o": _fake_run("I", "overstress", 0.60, 0.37, 0.2),
            "I_n": _fake_run("I", "normalized", 0.63, 0.333, 0.2)}
    paper = {("transverse_compression", "pellet_I"): 0.63,
             ("cross_section_area_reduction", "pellet_I"): 0.37}
    rows = impact_validation.reading_comparison(runs, paper)
    mean = {r["reading"]: r["project"] for r in rows if r["quantity"] == "mean_abs_rel_diff"}
    assert mean == pytest.approx({"overstress": 0.03 / 0.63 / 2, "normalized": 0.05})
    quality = pd.Series({"mesh": "m", "n_cord": 100, "n_pia": 20})
    rep = impact_validation.reproduction_rows({"I_o": runs["I_o"]}, [], quality)
    by = {(r["quantity"], r["case"]): r for r in rep}
    assert by[("transverse_compression", "pellet_I")]["paper"] == 63.0  # data/paper/reported.csv
    assert by[("transverse_compression", "pellet_I")]["project"] == pytest.approx(60.0)
    assert by[("cord_volume_fraction_above_77.22_per_s", "pellet_I")]["paper"] == 27.4
    assert np.isnan(by[("max_deformation_rel_diff", "pellet_I")]["project"])
    assert ("cord_volume_fraction_above_77.22_per_s", "mean") not in by  # needs all 3 pellets


# --- the case on a coarse model -------------------------------------------------------------

def test_prestretched_state_carries_the_analytic_axial_force(mesh, materials):
    """8% relaxed pre-stretch: the end reaction equals sum over parts of the uniaxial nominal
    stress P(1.08) (the laws' own semi-analytic response) times the part's reference section
    area. Tolerance 1%: the bonded cord (nu 0.499) and pia (nu 0.49) contract differently, which
    the uniaxial sum ignores (a few 0.1%), plus the relaxation residual (1e-3 of |f_int|)."""
    settings = ImpactSettings(relax_tolerance=1e-3)
    eng, result = impact_model.prestretched_engine(mesh, materials, settings)
    quads, elems = metrics.plane_faces(mesh.hexes, mesh.node_sets["symmetry_z"])
    expected = 0.0
    for k, name in enumerate(mesh.part_names):
        area = metrics.section_area(mesh.nodes, quads, (mesh.part[elems] == k).astype(float))
        P = float(uniaxial_response(build(materials[name]), 1.0, 0.08, 50).nominal_stress[-1])
        expected += P * area
    assert impact_model.axial_force(eng, mesh) == pytest.approx(expected, rel=0.01)
    # the specimen really is stretched 8% and rests in place (the axis node pinned in y)
    end = mesh.node_sets["end"]
    np.testing.assert_allclose(eng.x[end, 2], 1.08 * mesh.nodes[end, 2], rtol=1e-12)
    assert result.residual < 1e-3 and not eng.v.any()


def test_pellet_impulse_equals_contact_impulse(mesh, materials):
    """Pre-stretched specimen, pellet I for 1.5 ms (loading), a history row every cycle:
    the pellet's momentum change M dv equals the sum over cycles of the contact force plus its
    weight times the leapfrog kick dt_n = (dt_{n-1/2} + dt_{n+1/2}) / 2 (half a step on the first
    cycle). Tolerance 1e-9 relative: round-off over ~1,500 additions."""
    settings = ImpactSettings(relax_tolerance=1e-3)
    eng, _ = impact_model.prestretched_engine(mesh, materials, settings)
    pellet = Pellet("I", 314e-6)
    body, _ = impact_model.add_pellet_and_support(eng, mesh, pellet, settings)
    assert body.mass == pytest.approx(7e-3 / 4)  # quarter model: a quarter of the pellet
    ds = run_dynamic(eng, RunSettings(end_time=1.5e-3, output_interval=1e-12, progress=False))
    dt = ds.dt.values
    kick = 0.5 * (np.concatenate(([0.0], dt[:-1])) + dt)
    force = ds.contact_force.values[:, 0, 1] - body.mass * settings.gravity
    dp = body.mass * (ds.body_velocity.values[-1, 0, 1] + pellet.velocity)
    assert len(dt) == ds.attrs["cycles"]  # one row per cycle
    assert dp == pytest.approx(float(kick @ force), rel=1e-9)
    assert dp > 0.2 * body.mass * pellet.velocity  # a real exchange: > 20% of the momentum
    # the recorded impulse is that same sum (round-off), and with a row every cycle the mean
    # force between rows is each cycle's force
    impulse = ds.contact_impulse.values[:, 0, 1]
    assert impulse[-1] == pytest.approx(float(kick @ ds.contact_force.values[:, 0, 1]),
                                        rel=1e-12)
    np.testing.assert_allclose(interval_mean_force(ds)[:, 0, 1], ds.contact_force.values[:, 0, 1],
                               rtol=1e-9, atol=1e-12 * np.abs(force).max())
    # contact: the face reaches the undeformed top (settings.gap below the start) between the
    # last force-free row and the first with a force; the sampled record starts there at zero
    # displacement (free flight: linear between rows up to g dt^2 / 2 ~ 5e-12 m)
    traj = impact_metrics.trajectory(ds, 4500.0, ds.body_position.values[0, 0, 1] - settings.gap)
    t_c, i0 = traj["time_from_contact"].values, impact_metrics._first_contact(ds)
    assert t_c[i0 - 1] < 0.0 <= t_c[i0]
    assert traj["pellet_displacement_sampled"].values[0] == pytest.approx(0.0, abs=1e-11)
    np.testing.assert_allclose(np.diff(traj["time_sampled"].values), 1 / 4500.0, rtol=1e-9)
    # energy: what the pellet loses is in the cord and the contacts, up to the pellet's kinetic
    # energy at the half step v_{n+1/2}, which leads the balance's time by dt / 2: at most
    # max |F v| max dt / 2 (0.052% of its kinetic energy here; measured 0.036%). A penalty
    # stiffness that followed each cycle's step pumped energy in: 0.7% here, 15% for pellet III at 0.8 mm.
    err = impact_metrics.system_energy_error(ds, body.mass, settings.gravity).values
    lag = 0.5 * np.abs(ds.contact_force.values[:, 0, 1] * ds.body_velocity.values[:, 0, 1]).max() \
        * ds.dt.values.max()
    assert np.abs(err).max() <= lag


@pytest.mark.slow
def test_quarter_model_matches_full_model(materials):
    """Pellet III (the most local load) for 2 ms on the study's 0.8 mm section (16 mm long),
    quarter vs full model: the pellet trajectories agree to 0.2% of the maximum deformation.
    Measured 0.025% (2.0 um of 7.9 mm; 1.3% on a 1.5 mm section), growing from 1.5e-8 m at
    t = 0: the two relaxed states differ within the relaxation tolerance (1e-3) and the full
    O-grid is not bit-for-bit the mirror of the quarter; the cause is not isolated further, so
    this bounds the symmetry error (tolerance 8x the measured value), not proves equality."""
    traj = {}
    for sym in ("quarter", "full"):
        m = build_mesh(MeshSpec("impact", 7e-3, 5e-3, 0.13e-3, 16e-3, 0.8e-3, sym))
        settings = ImpactSettings(relax_tolerance=1e-3)
        eng, _ = impact_model.prestretched_engine(m, materials, settings)
        impact_model.add_pellet_and_support(eng, m, Pellet("III", 78.5e-6), settings)
        ds = run_dynamic(eng, RunSettings(end_time=2e-3, output_interval=1e-5, progress=False))
        traj[sym] = ds.body_position.values[:, 0, 1]
    n = min(len(traj["quarter"]), len(traj["full"]))
    depth = traj["quarter"][0] - traj["quarter"][:n].min()
    assert depth > 3e-3  # deep into the cord
    assert np.abs(traj["quarter"][:n] - traj["full"][:n]).max() < 0.002 * depth


@pytest.fixture(scope="module")
def through_separation(mesh, materials):
    """Pellet III through rebound and separation (10 ms), and its settings."""
    settings = ImpactSettings(relax_tolerance=1e-3, end_time=10e-3)
    return settings, impact.run_impact(mesh, materials, Pellet("III", 78.5e-6), settings)


def test_fig12_rate_window_ends_at_separation(through_separation):
    """Pellet III through rebound and separation: the Fig. 12 rate is maximised over the
    contact only, so its window ends at the first field frame at or after the first force-free
    history row past the peak (one field interval at most after it), and it is nowhere above
    the whole record's sampled rate (same samples, fewer of them)."""
    settings, ds = through_separation
    assert ds.attrs["pellet_separated"]
    peak = int(np.argmax(ds.pellet_displacement.values))
    t_sep = ds.time.values[peak + np.flatnonzero(ds.pellet_force.values[peak:] <= 0.0)[0]]
    end = ds.attrs["rate_window_end_s"]
    assert t_sep <= end <= t_sep + settings.field_interval + 2e-6 and end < 0.9 * 10e-3
    contact, whole = ds.max_contact_strain_rate.values, ds.max_sampled_strain_rate.values
    assert np.all(contact <= whole * (1 + 1e-12)) and np.any(contact < whole)


def test_fig13_strain_window_ends_at_separation(through_separation):
    """The Fig. 13 principal strain is the solver's running maximum taken at the separation row
    (the first force-free history row past the peak, where the rate window starts its last
    frame): nowhere above the whole record's maximum, and below it where the cord strains
    further after the pellet has left (22 of this model's 120 elements by 10 ms)."""
    _, ds = through_separation
    peak = int(np.argmax(ds.pellet_displacement.values))
    t_sep = ds.time.values[peak + np.flatnonzero(ds.pellet_force.values[peak:] <= 0.0)[0]]
    contact, whole = ds.max_contact_principal_strain, ds.max_principal_strain.values
    assert contact.attrs["window_end_s"] == t_sep
    assert np.all(contact.values <= whole) and np.any(contact.values < whole)


class _RunningMaximum:
    """A stand-in engine: only the solver's running maximum of the principal strain."""

    def __init__(self):
        self.t = 0.0
        self.out = SimpleNamespace(strain_max=np.zeros(2))


def _chattering_contact_rows():
    """History rows every 10 us to 4 ms: in contact moving in to 1 ms, turned back (moving out)
    in contact to 2 ms, then the contact chatters (lost 2.00-2.05 ms, back 2.05-2.10 ms) and
    ends for good at 2.10 ms."""
    for k in range(400):
        t = 1e-5 * k
        contact = t < 2.0e-3 - 1e-9 or 2.05e-3 - 1e-9 < t < 2.1e-3 - 1e-9
        yield {"time": t, "contact_force": [[0.0, 1.0 if contact else 0.0, 0.0]],
               "body_velocity": [[0.0, -1.0 if t < 1e-3 else 1.0, 0.0]]}


def test_contact_strain_window_closes_at_the_first_loss_after_the_turn():
    """On :func:`_chattering_contact_rows`, with a running maximum that grows by 1 per row: the
    window takes it up to the 2.00 ms row, the first force-free one past the turn
    (:func:`impact_metrics.separation_index`'s row), and ignores everything after."""
    eng = _RunningMaximum()
    window = impact_metrics.ContactPrincipalStrain(eng)
    for row in _chattering_contact_rows():
        eng.out.strain_max += np.array([1.0, 2.0])
        window.record(row)
    var = window.variable()
    assert var.attrs["window_end_s"] == pytest.approx(2.0e-3, abs=1e-12)
    np.testing.assert_array_equal(var.values, [201.0, 402.0])  # rows 0-200
    np.testing.assert_array_equal(eng.out.strain_max, [400.0, 800.0])


def _prefix_run(mesh, materials, full, end_at):
    """The through-separation run again, ended by ``end_at``; it must be the full run's prefix
    (same cycles, bit for bit). Returns it and its number of history rows."""
    settings = ImpactSettings(relax_tolerance=1e-3, end_time=10e-3, end_at=end_at)
    short = impact.run_impact(mesh, materials, Pellet("III", 78.5e-6), settings)
    n = short.sizes["time"]
    np.testing.assert_array_equal(short.pellet_displacement.values,
                                  full.pellet_displacement.values[:n])
    return short, n


def test_run_ended_past_max_deformation_keeps_its_peaks(through_separation, mesh, materials):
    """``end_at: max_deformation`` ends the same run one field interval after the pellet turns
    back: it is the full run's prefix (same cycles, bit for bit), so its maximum deformation and
    maximum compression are the full run's exactly, at a fraction of the cycles."""
    settings, full = through_separation
    short, n = _prefix_run(mesh, materials, full, "max_deformation")
    for key in ("max_deformation_m", "max_transverse_compression"):
        assert short.attrs[key] == full.attrs[key]
    # the end: the first row one field interval past the first contact row moving away
    vy = full.body_velocity.values[:, 0, 1]
    turned = np.flatnonzero((full.contact_force.values[:, 0, 1] != 0) & (vy > 0))[0]
    t = full.time.values
    assert t[n - 1] >= t[turned] + settings.field_interval > t[n - 2]
    assert short.attrs["dynamic_cycles"] < 0.5 * full.attrs["dynamic_cycles"]
    assert short.attrs["setting_end_at"] == "max_deformation"
    assert not short.attrs["pellet_separated"]
    with pytest.raises(ValueError, match="end_at = 'peak' is out of range; allowed: end_time, "
                                         "max_deformation, separation"):
        ImpactSettings(end_at="peak")


def test_run_ended_past_separation_keeps_every_contact_output(through_separation, mesh,
                                                              materials):
    """``end_at: separation`` ends the same run just after the pellet leaves the cord: the full
    run's prefix, bit for bit, so every output the contact defines -- the peaks, the phase
    durations, the contact-window strain rate and its volume fraction -- is the full run's
    exactly, and the 4,500 Hz trajectory reaches past the separation. Maxima over the whole
    record (energy errors, the whole-run strain rates and principal strains) are the contact's
    only: not compared."""
    settings, full = through_separation
    short, n = _prefix_run(mesh, materials, full, "separation")
    for name in ("max_contact_strain_rate", "max_contact_principal_strain", "pia_strain_fraction"):
        np.testing.assert_array_equal(short[name].values, full[name].values, err_msg=name)
    np.testing.assert_array_equal(short.displacement_at_max_compression.values,
                                  full.displacement_at_max_compression.values)
    whole_record = {"max_energy_balance_error_J", "max_system_energy_error_rel",
                    "cord_fraction_above_rate_threshold_whole_run",
                    "cord_fraction_above_rate_threshold_instantaneous"}
    outputs = [k for k in full.attrs if k.startswith(("max_", "peak_", "cord_", "pia_"))
               or k.endswith("_duration_s") or k == "rate_window_end_s"]
    outputs = sorted(set(outputs) - whole_record)
    assert {"unloading_duration_s", "max_deformation_m", "max_area_reduction_cord",
            "cord_fraction_above_rate_threshold", "rate_window_end_s",
            "pia_fraction_strain_ge_0.28"} <= set(outputs)
    for key in outputs:
        assert short.attrs[key] == full.attrs[key], key
    # the end: a margin past the last contact row (this contact ends without chatter)
    force, t = full.contact_force.values[:, 0, 1], full.time.values
    turned = np.flatnonzero((force != 0) & (full.body_velocity.values[:, 0, 1] > 0))[0]
    last = turned + np.flatnonzero(force[turned:] == 0)[0] - 1
    margin = impact.separation_margin(settings)
    assert margin == 2 / 4500
    assert t[n - 1] >= t[last] + margin > t[n - 2]
    assert short.attrs["pellet_separated"]
    assert impact_metrics.sampled_contact_end(short) < short.sizes["time_sampled"] - 1
    assert short.attrs["dynamic_cycles"] < full.attrs["dynamic_cycles"]


def test_separation_sensor_waits_out_a_chattering_contact():
    """On :func:`_chattering_contact_rows`, with a 0.2 ms margin, the sensor fires at the first
    force-free row at or past 2.29 ms (the last contact row, 2.09 ms, + 0.2 ms), not 0.2 ms
    after the first loss."""
    stop = impact.past_separation(0.2e-3)
    fired = next(row["time"] for row in _chattering_contact_rows() if stop(row))
    assert fired == pytest.approx(2.29e-3, abs=1e-12)


def test_restored_relaxation_is_the_relaxed_run_bit_for_bit(mesh):
    """Runs that differ only after the relaxation share one (:func:`impact_model.relaxed_state`):
    a QLV cord (three Prony terms) restored from the relaxed positions gives the run that
    relaxes itself bit for bit (every history row and attribute of the physics), since the
    relaxed laws' state is a function of the deformation alone. A state of other materials or
    settings is refused by its key, and effect state (damage: a maximum over the relaxation's
    path) is refused."""
    cord = {**CORD, "viscoelastic": {"reading": "overstress", "prony": [
        {"G": 0.033, "beta_per_s": 2.0}, {"G": 0.296, "beta_per_s": 13.0},
        {"G": 0.406, "beta_per_s": 406.0}]}}
    mats = {"cord": cord, "pia": PIA}
    settings = ImpactSettings(relax_tolerance=1e-3, end_time=0.6e-3)
    state = impact_model.relaxed_state(mesh, mats, settings)
    assert state.attrs["relax_cycles"] > 0 and state.attrs["relax_residual"] < 1e-3
    pellet = Pellet("III", 78.5e-6)
    own = impact.run_impact(mesh, mats, pellet, settings)
    # the same run, started from the shared state
    shared = impact.run_impact(mesh, mats, pellet, settings, relaxed_from=state)
    assert shared.attrs["relax_restored"] and not own.attrs["relax_restored"]
    for name in ("body_position", "internal_energy", "contact_force", "energy_balance_error",
                 "max_principal_strain", "transverse_compression"):
        np.testing.assert_array_equal(shared[name].values, own[name].values, err_msg=name)
    for key in ("relax_cycles", "relax_residual", "prestretch_axial_force_N",
                "max_deformation_m", "dynamic_cycles"):
        assert shared.attrs[key] == own.attrs[key], key
    # what acts after the relaxation is not part of its key; subcycling among it (the
    # relaxation's damped cycles never subcycle): the same positions bit for bit
    later = ImpactSettings(relax_tolerance=1e-3, friction=0.3, subcycle=3,
                           end_at="max_deformation")
    assert relax_key("impact_h1.5", mats, settings) == relax_key(
        "impact_h1.5", mats, later)
    np.testing.assert_array_equal(impact_model.relaxed_state(mesh, mats, later).x.values,
                                  state.x.values)
    with pytest.raises(ValueError, match=r"relaxed state \(relax_key\) = '[0-9a-f]{12}' is out "
                                         "of range; allowed: [0-9a-f]{12}, a state relaxed"):
        impact_model.prestretched_engine(mesh, {"cord": CORD, "pia": PIA}, settings, state)
    damaged = {"cord": {**CORD, "damage": {"softening": 0.5, "energy_scale_Pa": 100.0,
                                           "beta": 0.1}}, "pia": PIA}
    eng = Engine(mesh, build_parts(mesh, damaged, "full"))
    with pytest.raises(ValueError, match="part 'cord' carries W_max"):
        restore(eng, state.x.values)


def test_run_impact_reports_the_sampled_rate_and_its_cost(mesh, materials):
    """A 1 ms pellet III run through :func:`impact.run_impact`: the Fig. 12 fraction comes from
    the sampled (maximum mean) rate at the configured 0.1 ms interval, which cannot exceed the
    per-cycle instantaneous rate's (each interval's mean is bounded by the peak of the centre
    rate up to the O(dt) difference of the two strain measures; so the sampled fraction is at most
    the instantaneous one); the transverse compression is the pellet's travel over the axis
    thickness; and the run's cost is in the attributes: cycles of the dynamic stage only (the
    relaxation's are counted apart), wall time and ns per element-cycle consistent."""
    settings = ImpactSettings(relax_tolerance=1e-3, end_time=1e-3,
                              strain_rate_interval=100e-6)
    ds = impact.run_impact(mesh, materials, Pellet("III", 78.5e-6), settings)
    rate = ds.max_sampled_strain_rate
    assert rate.attrs["sampling_interval_s"] == 100e-6 and rate.attrs["samples"] == 10
    # no separation in 1 ms: the contact window is the whole run, and the rate from the field
    # frames is the solver's sampled rate (same sample instants: the first cycle at or after each
    # multiple of the interval)
    np.testing.assert_allclose(ds.max_contact_strain_rate.values, rate.values, rtol=1e-12)
    assert ds.attrs["rate_window_end_s"] == pytest.approx(1e-3, abs=2e-6)
    cord = ds.element_part.values == 0
    assert ds.attrs["rate_measure"] == "loading_mean"  # the default; sampled_max kept beside it
    sampled = ds.attrs["cord_fraction_above_rate_threshold_sampled_max"]
    instantaneous = ds.attrs["cord_fraction_above_rate_threshold_instantaneous"]
    assert 0.0 < sampled <= instantaneous
    assert rate.values[cord].max() > 77.22  # the pellet does load part of the cord fast
    assert sampled == pytest.approx(float(ds.element_volume.values[cord & (rate.values >= 77.22)]
                                          .sum() / ds.element_volume.values[cord].sum()))
    # the mid-span thickness on the pellet axis lost the pellet's travel since contact plus the
    # penalty penetration of the axis node under the face (f / k, measured 14 um here; the
    # posterior node rests on the support within 1 um) and the 10 us history's interpolation
    # (< 1 um): 20 um against ~4 mm of travel
    h = float(ds.midspan_thickness.values[0])
    relaxed = ds.transverse_compression_relaxed
    h0 = relaxed.attrs["reference_thickness_m"]
    assert h0 - h == pytest.approx(h0 * float(relaxed.values[0]), rel=1e-12)
    travel = np.interp(ds.field_time.values[0], ds.time.values, ds.pellet_displacement.values)
    assert travel > 3e-3 and h0 - h == pytest.approx(travel, abs=20e-6)
    # the reported (nominal) compression: the same thickness lost over the section's depth as
    # meshed, which the 8% pre-stretch had narrowed by about 1 / sqrt(1.08)
    nominal = ds.transverse_compression.attrs["reference_thickness_m"]
    assert nominal * float(ds.transverse_compression.values[0]) == pytest.approx(h0 - h)
    assert h0 / nominal == pytest.approx(1.08**-0.5, rel=0.01)
    a = ds.attrs
    assert a["dynamic_cycles"] == a["cycles"] > 0 and a["relax_cycles"] > 0
    assert a["ns_per_element_cycle"] == pytest.approx(
        1e9 * a["wall_time_s"] / (a["dynamic_cycles"] * a["n_elements"]))
