"""The impact studies: run plans, the Celik GCI table, the pia and velocity tables, the
reproduction rows and Figs 3, 10, 11 -- each checked against hand-computed values."""

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from cordsim.analysis import average_trials
from cordsim.analysis.phases import PHASES
from cordsim.mesh.spec import catalogue
from cordsim.data.paper import load_table, reported_value
from cordsim.reporting.plots import studies as plots
from cordsim.plan.impact import plan as impact_plan
from cordsim.studies.impact import (
    impact_run_resources,
    plan,
    pia_area_rows,
    pia_summary,
    reproduction_rows,
    richardson_rows,
    run_trial,
    study_table,
)

ROOT = Path(__file__).resolve().parents[1]
STUDIES = {
    "mesh_convergence": {"meshes": ["impact_h0.2_t0.13_quarter", "impact_h0.4_t0.13_quarter",
                                    "impact_h0.8_t0.13_quarter"],
                         "pellets": ["I", "II", "III"],
                         "safety_factor": 1.25, "asymptotic_tolerance": 0.1},
    "velocity": {"levels": ["min", "average", "max"]},
    "pia": {"meshes": ["impact_h0.8_t0_quarter", "impact_h0.8_t0.13_quarter",
                       "impact_h0.8_t0.2_quarter", "impact_h0.8_t0.27_quarter"],
            "linear_material": "pia_linear"},
}


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def _plan(config, studies=STUDIES):
    imp = config["impact"]
    validation = {r: {**s, "mesh": imp["mesh"]}
                  for r, s in impact_plan(imp, config["materials"],
                                          load_table("velocities")).items()}
    return validation, plan(studies, validation, "overstress", config["materials"],
                            catalogue(config["meshes"]), load_table("velocities"))


def test_plan_reuses_validation_runs_and_varies_one_thing_each(config):
    validation, sp = _plan(config)
    assert sp.members["mesh_convergence"]["I"] == [
        ("h0.2", "I_mesh_h0.2"), ("h0.4", "I_mesh_h0.4"), ("h0.8", "I_overstress")]
    assert sp.members["pia"]["II"] == [
        ("t0", "II_pia_t0"), ("t0.13", "II_overstress"), ("t0.2", "II_pia_t0.2"),
        ("t0.27", "II_pia_t0.27"), ("linear", "II_pia_linear")]
    # the validation runs go at the pellets' common average speed, the velocity study at each
    # pellet's own trials' minimum, average and maximum: three runs of its own
    assert [r for _, r in sp.members["velocity"]["III"]] == [
        "III_velocity_min", "III_velocity_average", "III_velocity_max"]
    # 3 pellets x (2 finer meshes + 3 velocities + 3 pia thicknesses + linear pia): no validation
    # run is planned twice
    assert len(sp.runs) == 27 and not set(sp.runs) & set(validation)
    base = validation["I_overstress"]
    # (a study run writes no field frames)
    assert sp.runs["I_velocity_min"]["section"] == {**base["section"], "velocity_m_s": 2.63,
                                                    "field_output_interval_us": 0.0}
    assert sp.runs["I_mesh_h0.2"]["mesh"] == "impact_h0.2_t0.13_quarter"
    assert sp.runs["I_mesh_h0.2"]["materials"] == base["materials"]
    # no pia part, no pia material: a pia value change cannot rerun the bare-cord model
    assert sorted(sp.runs["I_pia_t0"]["materials"]) == ["cord"]
    assert sp.runs["I_pia_linear"]["materials"]["pia"] == config["materials"]["pia_linear"]
    assert sp.runs["I_pia_linear"]["mesh"] == base["mesh"]
    assert sp.pia["I_pia_t0"] == {"model": "none", "thickness_mm": 0.0}
    assert sp.pia["I_pia_linear"] == {"model": "linear_elastic", "thickness_mm": 0.13}


def test_convergence_overrides_apply_to_the_whole_triplet_only(config):
    # an earlier end and subcycling change what a run computes: the 0.8 mm member is then a run
    # of its own (not the validation run), and the three meshes carry the same overrides
    overrides = {"end_at": "max_deformation", "subcycle": 3}
    studies = {**STUDIES, "mesh_convergence": {**STUDIES["mesh_convergence"],
                                               "impact": overrides}}
    validation, sp = _plan(config, studies)
    assert sp.members["mesh_convergence"]["II"] == [
        ("h0.2", "II_mesh_h0.2"), ("h0.4", "II_mesh_h0.4"), ("h0.8", "II_mesh_h0.8")]
    base = validation["II_overstress"]["section"]
    for _, run in sp.members["mesh_convergence"]["II"]:
        assert sp.runs[run]["section"] == {**base, **overrides, "field_output_interval_us": 0.0}
    assert sp.runs["II_velocity_max"]["section"]["end_at"] == base["end_at"] == "end_time"


def test_convergence_repeats_only_the_pellets_it_names(config):
    # one pellet's triplet (the default): the other pellets get no convergence runs, and their
    # velocity and pia members are the same as with all three
    studies = {**STUDIES, "mesh_convergence": {**STUDIES["mesh_convergence"], "pellets": ["I"]}}
    _, one = _plan(config, studies)
    _, every = _plan(config)
    assert list(one.members["mesh_convergence"]) == ["I"]
    assert one.members["mesh_convergence"]["I"] == every.members["mesh_convergence"]["I"]
    assert set(every.runs) - set(one.runs) == {f"{p}_mesh_h{h}" for p in ("II", "III")
                                               for h in ("0.2", "0.4")}
    for study in ("velocity", "pia"):
        assert one.members[study] == every.members[study]


def test_velocity_and_pia_overrides_end_their_runs_at_separation(config):
    """With ``end_at: separation`` on the velocity and pia studies every run of theirs ends there,
    the 0.13 mm Ogden pia member included: no longer the validation run (which goes on to
    end_time for Figs 7-9), it is a run of its own, at the validation run's speed and not the
    velocity study's average (each pellet's own trials'); the convergence runs keep theirs."""
    ends = {"impact": {"end_at": "separation"}}
    studies = {**STUDIES, "velocity": {**STUDIES["velocity"], **ends},
               "pia": {**STUDIES["pia"], **ends}}
    validation, sp = _plan(config, studies)
    assert ("t0.13", "II_pia_t0.13") in sp.members["pia"]["II"]
    assert ("average", "II_velocity_average") in sp.members["velocity"]["II"]
    assert sp.runs["II_pia_t0.13"]["section"]["velocity_m_s"] == pytest.approx(
        validation["II_overstress"]["section"]["velocity_m_s"])
    assert not {"II_pia_t0.13", "II_velocity_average"} & set(validation)
    for study in ("velocity", "pia"):
        for run in sp.run_names(study):
            assert sp.runs[run]["section"]["end_at"] == "separation", run
    assert all(sp.runs[run]["section"]["end_at"] == "end_time"
               for run in sp.run_names("mesh_convergence") if run in sp.runs)
    assert len(sp.runs) == 30  # the three 0.8 mm convergence members are new runs


def test_plan_is_independent_of_config_key_order(config):
    # a config overlay reorders the keys it touches; Snakemake compares params in key order, so
    # a study run must come out the same (same names, same params, keys in the same order)
    _, sp = _plan(config)
    shuffled = {**config, "impact": dict(reversed(list(config["impact"].items()))),
                "materials": {k: dict(reversed(list(v.items())))
                              for k, v in reversed(list(config["materials"].items()))}}
    _, sp2 = _plan(shuffled)
    assert sp2.members == sp.members
    for name, spec in sp.runs.items():
        assert repr(sp2.runs[name]) == repr(spec)


@pytest.mark.parametrize("change, message", [
    ({"mesh_convergence": {"meshes": ["impact_h9_t0.13_quarter", "impact_h0.4_t0.13_quarter",
                                      "impact_h0.8_t0.13_quarter"]}},
     "mesh_convergence.meshes = 'impact_h9_t0.13_quarter' is invalid; allowed: meshes built"),
    ({"mesh_convergence": {"meshes": ["impact_h0.8_t0.13_quarter", "impact_h0.4_t0.13_quarter",
                                      "impact_h0.2_t0.13_quarter"]}},
     "three meshes, fine to coarse"),
    ({"mesh_convergence": {"pellets": ["IV"]}},
     r"mesh_convergence.pellets = 'IV' is invalid; allowed: pellets of impact.pellets: \['I'"),
    ({"velocity": {"levels": ["fast"]}}, r"velocity.levels = 'fast' is invalid; allowed: \['min'"),
    ({"pia": {"meshes": [], "linear_material": "pia"}}, "pia.linear_material = 'pia'"),
])
def test_plan_rejects_bad_values_naming_key_value_and_range(config, change, message):
    studies = {k: {**v, **change.get(k, {})} for k, v in STUDIES.items()}
    with pytest.raises(ValueError, match=message):
        _plan(config, studies)


# --- synthetic runs: hand-computable attributes and trajectories ----------------------------

def _run(pellet="I", mesh="impact_h0.8_t0.13_quarter", n_elements=10, volume=1e-6,
         velocity=4.5, peak=5e-3, duration=4e-3, **attrs):
    """A run dataset with the attributes the studies read and a half-sine trajectory of
    amplitude ``peak`` lasting ``duration`` (force while the pellet is in the cord)."""
    t = np.arange(0.0, 1.25 * duration, 1.0 / 4500.0)
    d = peak * np.sin(np.pi * t / duration)
    ds = xr.Dataset({
        "element_volume": ("element", np.full(n_elements, volume / n_elements)),
        "time_sampled": ("time_sampled", t),
        "pellet_displacement_sampled": ("time_sampled", d),
        "pellet_force_sampled": ("time_sampled", np.where(d > 0, 1e3 * d, 0.0)),
        "time_from_contact": ("time", t),
        "pellet_displacement": ("time", d),
        "pia_strain_fraction": ("strain_threshold", np.linspace(1.0, 0.0, 11)),
    }, coords={"strain_threshold": np.linspace(0.0, 1.0, 11)})
    ds.attrs.update({"pellet": pellet, "mesh_name": mesh, "n_elements": n_elements,
                     "pellet_velocity": velocity, "max_deformation_m": peak,
                     "max_transverse_compression": 0.6, "max_area_reduction_cord": 0.3,
                     "peak_contact_force_N": 50.0, "dynamic_cycles": 1000,
                     "wall_time_s": 10.0, "total_wall_time_s": 12.0,
                     "ns_per_element_cycle": 1e3, "threads": 1, **attrs})
    return ds


def test_richardson_recovers_an_exact_power_law():
    # h = (V / N)^(1/3) = 0.2, 0.4, 0.8 mm exactly (V = 0.512 mm^3 x 1000); phi = 10 + 3 h^2 (h in
    # mm): p = 2, phi_ext = 10. Celik's fixed point stops at 1e-12 relative, so 1e-9 is slack.
    volume = 0.512e-6
    runs, pairs = {}, []
    for k, (h, n) in enumerate(((0.2, 64000), (0.4, 8000), (0.8, 1000))):
        phi = 10.0 + 3.0 * h**2
        name = f"r{k}"
        runs[name] = _run(n_elements=n, volume=volume, max_deformation_m=phi,
                          max_transverse_compression=phi, mesh=f"impact_h{h}_t0.13_quarter")
        pairs.append((f"h{h}", name))
    df = richardson_rows(runs, {"I": pairs}, 1.25, 0.1, 0.015)
    r = df[df["quantity"] == "max_deformation_m"].iloc[0]
    assert r["h1_mm"] == pytest.approx(0.2, rel=1e-12)
    assert r["p"] == pytest.approx(2.0, rel=1e-9)
    assert r["phi_ext"] == pytest.approx(10.0, rel=1e-9)
    phi1, phi2, phi3 = 10.12, 10.48, 11.92
    assert r["gci_fine21"] == pytest.approx(1.25 * (0.36 / phi1) / 3.0, rel=1e-9)
    # exact power law: eps32 = r^p eps21, so GCI_32 / (r^p GCI_21) = phi1 / phi2
    assert r["asymptotic_ratio"] == pytest.approx(phi1 / phi2, rel=1e-9)
    assert r["asymptotic"] and not r["oscillatory"]
    assert r["max_mesh_difference"] == pytest.approx((phi3 - phi1) / phi1, rel=1e-12)
    assert r["note"] == "" and r["n_elements1"] == 64000 and r["wall_time_s3"] == 12.0


def test_richardson_reports_a_diverging_observed_order_instead_of_zero_gci():
    # the smoke run's compressions on 1.0 / 1.2 / 1.5 mm: oscillatory, p -> inf in Celik's loop
    h_mm = (0.861122, 0.972935, 1.270772)
    runs = {f"r{k}": _run(n_elements=1000, volume=1e-9 * h**3 * 1000, max_deformation_m=phi,
                          max_transverse_compression=phi)
            for k, (h, phi) in enumerate(zip(h_mm, (0.626645, 0.642373, 0.632569)))}
    df = richardson_rows(runs, {"I": [("a", "r0"), ("b", "r1"), ("c", "r2")]}, 1.25, 0.1, 0.015)
    r = df.iloc[0]
    assert math.isnan(r["p"]) and math.isnan(r["gci_fine21"]) and not r["asymptotic"]
    assert "observed order diverged" in r["note"]


def test_richardson_reports_an_untreatable_triplet_instead_of_failing():
    runs = {f"r{k}": _run(n_elements=n, max_deformation_m=5e-3)
            for k, n in enumerate((8000, 1000, 125))}
    df = richardson_rows(runs, {"I": [("a", "r0"), ("b", "r1"), ("c", "r2")]}, 1.25, 0.1, 0.015)
    r = df[df["quantity"] == "max_deformation_m"].iloc[0]
    assert math.isnan(r["p"]) and not r["asymptotic"]
    assert r["note"].startswith("no GCI: phi = ") and "identical" in r["note"]
    assert r["max_mesh_difference"] == 0.0


PIA = pd.DataFrame({
    "pellet": ["I"] * 5 + ["II"] * 5,
    "variant": ["t0", "t0.13", "t0.2", "t0.27", "linear"] * 2,
    "mesh": ["m0", "m13", "m20", "m27", "m13"] * 2,
    "pia": ["none", "ogden", "ogden", "ogden", "linear_elastic"] * 2,
    "pia_thickness_mm": [0.0, 0.13, 0.2, 0.27, 0.13] * 2,
    "max_transverse_compression": [0.70, 0.64, 0.642, 0.645, 0.60,
                                   0.80, 0.72, 0.72, 0.73, 0.70],
    "max_deformation_m": [5.2e-3, 5.0e-3, 5.0e-3, 5.0e-3, 4.0e-3,
                          6.0e-3, 5.5e-3, 5.5e-3, 5.5e-3, 4.4e-3],
})


def test_pia_summary_hand_values():
    s = pia_summary(PIA)
    spread_i = (0.70 - 0.64) / np.mean([0.70, 0.64, 0.642, 0.645])
    spread_ii = (0.80 - 0.72) / np.mean([0.80, 0.72, 0.72, 0.73])
    assert s["spread_max"] == pytest.approx(max(spread_i, spread_ii), rel=1e-12)
    assert s["spread_nonzero_max"] == pytest.approx(0.01 / np.mean([0.72, 0.72, 0.73]), rel=1e-12)
    reductions = [(0.70 - c) / 0.70 for c in (0.64, 0.642, 0.645)] + [
        (0.80 - c) / 0.80 for c in (0.72, 0.72, 0.73)]
    assert s["reduction_mean"] == pytest.approx(np.mean(reductions), rel=1e-12)
    assert s["linear_vs_ogden_deformation_mean"] == pytest.approx(-0.2, rel=1e-12)


def test_pia_rows_without_a_bare_cord_model_say_so():
    no_bare = PIA[PIA["variant"] != "t0"]
    assert math.isnan(pia_summary(no_bare)["reduction_mean"])
    rich = pd.DataFrame({"pellet": ["I"], "quantity": ["max_deformation_m"],
                         "max_mesh_difference": [0.01], "p": [2.0], "gci_fine21": [0.001],
                         "asymptotic": [True], **{f"mesh{k}": ["m"] for k in (1, 2, 3)}})
    rows = {r["quantity"]: r for r in reproduction_rows(rich, no_bare, [], QUALITY)}
    reduction = rows["max_compression_reduction_by_pia"]
    assert math.isnan(reduction["project"]) and "no pia-free (0 mm) model" in reduction["note"]


# mesh quality rows of the pia meshes (mm^3): pia 5 of 100 at 0.13 mm, 10 of 100 at 0.27 mm
QUALITY = pd.DataFrame({"mesh": ["m13", "m27"], "volume_cord_mm3": [95.0, 90.0],
                        "volume_pia_mm3": [5.0, 10.0], "volume_cord_exact_mm3": [95.0, 90.0],
                        "volume_pia_exact_mm3": [4.9, 10.1]})


def test_pia_area_rows_are_the_pia_share_of_each_thickness_mesh():
    rows = {r["case"]: r for r in pia_area_rows(PIA, QUALITY)}
    thin, thick = rows["impact_0.13_mm"], rows["impact_0.27_mm"]
    assert (thin["paper"], thin["project"]) == (4.54, pytest.approx(5.0))
    assert (thick["paper"], thick["project"]) == (9.53, pytest.approx(10.0))
    assert "m27: pia volume / specimen volume (exact section: 10.1%)" in thick["note"]
    without = {r["case"]: r for r in pia_area_rows(PIA[PIA["mesh"] != "m27"], QUALITY)}
    assert math.isnan(without["impact_0.27_mm"]["project"])
    assert without["impact_0.27_mm"]["note"] == "no 0.27 mm pia mesh in studies.pia.meshes"


def test_reproduction_rows_fill_the_study_numbers_and_say_why_others_are_absent():
    rich = pd.DataFrame({"pellet": ["I", "II"], "quantity": ["max_deformation_m"] * 2,
                         "max_mesh_difference": [0.01, 0.02], "p": [2.0, 1.5],
                         "gci_fine21": [0.001, 0.002], "asymptotic": [True, False],
                         **{f"mesh{k}": [f"m{k}"] * 2 for k in (1, 2, 3)}})
    rows = {r["quantity"]: r for r in reproduction_rows(rich, PIA, [], QUALITY)}
    mesh = rows["impact_mesh_difference_max"]
    assert mesh["project"] == pytest.approx(2.0) and mesh["paper"] == 1.5
    assert mesh["rel_diff"] == pytest.approx((2.0 - 1.5) / 1.5)
    assert "pellet II: p = 1.5, GCI 0.2%, NOT asymptotic" in mesh["note"]
    assert rows["max_compression_reduction_by_pia"]["project"] == pytest.approx(
        100 * pia_summary(PIA)["reduction_mean"])
    elastic = rows["max_deformation_elastic_pia_below_experiment"]
    assert math.isnan(elastic["project"]) and "data/experimental/impact" in elastic["note"]
    assert "20% below the Ogden pia" in elastic["note"]
    assert math.isnan(rows["max_deformation_jannesar_params_below_experiment"]["project"])
    # with digitised trials of pellet I (maxima 5 and 4.8 mm: mean 4.9 mm) the row is computed
    curves = [pd.DataFrame({"pellet": "I", "trial": k, "time": [0.0, 1e-3, 2e-3],
                            "displacement": [0.0, m, 0.0]}) for k, m in ((1, 5e-3), (2, 4.8e-3))]
    rows = {r["quantity"]: r for r in reproduction_rows(rich, PIA, curves, QUALITY)}
    elastic = rows["max_deformation_elastic_pia_below_experiment"]
    assert elastic["project"] == pytest.approx(100 * (4.9e-3 - 4.0e-3) / 4.9e-3)
    assert elastic["paper"] == pytest.approx(100 * reported_value(
        "max_deformation_elastic_pia_below_experiment", "mean"))


def test_run_trial_ends_where_the_pellet_leaves_the_cord():
    ds = _run(duration=4e-3)
    t, d = run_trial(ds)
    # 4,500 Hz: the half sine returns to 0 at 4 ms; the first sample without force is at
    # 18 / 4500 = 4.0 ms (d = 0 there up to rounding, which sin(pi) gives as ~6e-19 > 0) or the
    # next one
    assert t[-1] == pytest.approx(4e-3, abs=1.01 / 4500)
    assert np.all(d[:-1] >= 0) and len(t) == len(d)


def _study_runs():
    runs = {"a": _run(velocity=2.6, peak=4e-3), "b": _run(velocity=3.2, peak=5e-3),
            "c": _run(velocity=5.0, peak=6e-3)}
    members = {"I": [("min", "a"), ("average", "b"), ("max", "c")]}
    pia = {r: {"model": "ogden", "thickness_mm": 0.13} for r in runs}
    return runs, members, pia


def test_study_table_one_row_per_variant():
    runs, members, pia = _study_runs()
    df = study_table(runs, members, pia)
    assert list(df["variant"]) == ["min", "average", "max"]
    assert list(df["velocity_m_s"]) == [2.6, 3.2, 5.0]
    assert list(df["max_deformation_m"]) == [4e-3, 5e-3, 6e-3]
    assert set(df["pia"]) == {"ogden"} and df["wall_time_s"].sum() == 30.0


def _texts(fig):
    return " ".join([fig.get_suptitle()] + [t.get_text() for t in fig.texts]
                    + [ax.get_title() for ax in fig.axes])


def _labels(ax):
    return [t.get_text() for t in ax.get_legend().texts]


def test_fig3_labels_model_trials_virtual_and_averages_them():
    runs, members, pia = _study_runs()
    fig = plots.fig3(runs, members, pia, [], "overstress")
    text = _texts(fig)
    assert "VIRTUAL" in text and "generated, not measured" in text
    assert fig.get_suptitle().startswith("Fig. 3: pellet I")
    ax, = fig.axes
    # the average of three half sines of 4, 5, 6 mm is drawn: its peak is near 5 mm
    line = [ln for ln in ax.lines if ln.get_label() == "average of the fitted trials (mm)"][0]
    assert max(line.get_ydata()) == pytest.approx(5.0, rel=0.05)
    # the average spans the shaded phases, from first contact to the end of the unloading (the
    # half sines last 4 ms)
    spans = [p for p in ax.patches if p.get_label().split(") ")[-1].split(" ")[0] in PHASES]
    phases_end = max(p.get_x() + p.get_width() for p in spans)
    assert len(spans) == 3 and phases_end == pytest.approx(4.0, rel=0.1)
    assert line.get_xdata()[0] == 0.0
    assert line.get_xdata()[-1] == pytest.approx(phases_end, abs=1e3 / 4500)
    assert ax.get_xlim()[1] >= phases_end
    # every legend entry carries its unit
    assert "virtual: min velocity, 2.60 m/s" in _labels(ax)
    assert all(label.endswith((" ms", "(mm)", " m/s")) for label in _labels(ax))
    plt.close(fig)


def test_fig3_average_holds_a_trial_that_returns_early_at_its_contact_displacement():
    runs, members, _ = _study_runs()
    avg = average_trials([run_trial(runs[run]) for _, run in members["I"]])
    t, mean, std = plots.phase_average(avg)
    assert t[0] == 0.0
    assert t[-1] == pytest.approx(sum(avg.durations_mean.values()), abs=avg.t[1] - avg.t[0])
    fitted = np.vstack([np.where(t <= s.t_end, s.evaluate(t), s.loading(s.t_start))
                        for s in avg.splits])
    early = int(np.argmin([s.t_end for s in avg.splits]))
    assert np.all(fitted[early, t > avg.splits[early].t_end] == fitted[early, -1])
    np.testing.assert_allclose(mean, fitted.mean(axis=0))
    np.testing.assert_allclose(std, fitted.std(axis=0, ddof=1))


def test_fig3_uses_digitised_trials_when_present_and_does_not_say_virtual():
    runs, members, pia = _study_runs()
    t = np.arange(0.0, 4e-3, 1 / 4500)
    curves = [pd.DataFrame({"pellet": "I", "trial": k, "time": t,
                            "displacement": a * np.sin(np.pi * t / 4e-3)})
              for k, a in ((1, 4e-3), (2, 6e-3))]
    fig = plots.fig3(runs, members, pia, curves, "overstress")
    assert "VIRTUAL" not in _texts(fig) and "2 digitised trial(s)" in _texts(fig)
    plt.close(fig)


def test_fig10_and_fig11_draw_every_variant():
    runs, members, pia = _study_runs()
    fig = plots.fig11(runs, members, pia, [], "overstress")
    legend = fig.axes[0].get_legend().texts
    assert len(fig.axes[0].lines) == 3 and legend[0].get_text() == "min: 2.60 m/s"
    assert fig.get_suptitle().startswith("Fig. 11:")
    plt.close(fig)
    pia = {"a": {"model": "none", "thickness_mm": 0.0},
           "b": {"model": "ogden", "thickness_mm": 0.13},
           "c": {"model": "linear_elastic", "thickness_mm": 0.13}}
    fig = plots.fig10(runs, {"I": [("t0", "a"), ("t0.13", "b"), ("linear", "c")]}, pia, [],
                      "overstress")
    ogden_line = fig.axes[0].lines[0]
    assert list(ogden_line.get_xdata()) == [0.0, 0.13]
    assert len(fig.axes[1].patches) == 3 and len(fig.axes[2].lines) == 3 + 3  # + 3 strain marks
    assert fig.get_suptitle().startswith("Fig. 10:")
    variants = ["no pia", "Ogden pia 0.13 mm", "linear elastic pia 0.13 mm"]
    assert _labels(fig.axes[1]) == variants and _labels(fig.axes[2]) == variants
    plt.close(fig)


def test_study_figures_are_stamped_unless_they_show_the_papers_model():
    runs, members, pia = _study_runs()  # 10 elements: not the paper's model
    fig = plots.fig11(runs, members, pia, [], "overstress")
    assert "NOT THE PAPER'S MODEL: impact_h0.8_t0.13_quarter (10 elements)" in _texts(fig)
    plt.close(fig)
    for ds in runs.values():  # the paper's size: 0.8 mm quarter model, 46,200 / 4 elements
        ds.attrs.update(n_elements=11_550, model_fraction=0.25)
    fig = plots.fig11(runs, members, pia, [], "overstress")
    assert "NOT THE PAPER'S MODEL" not in _texts(fig)
    plt.close(fig)


def test_impact_run_resources_scale_with_the_mesh():
    # reference 0.8 mm: 12,000 elements, 30 min (x2 margin); h^-3 elements, h^-4 time
    def cost(h):
        return impact_run_resources({"element_size_mm": h})

    assert cost(0.8) == {"threads": 1, "priority": 0, "mem_mb": 1120, "runtime": 60}
    assert cost(0.4)["priority"] == 0  # 96,000 elements
    # 768,000 elements: long; its runs one thread each, first; its shared relaxation two
    assert cost(0.2) == {"threads": 1, "priority": 1, "mem_mb": 1000 + 12_000 * 64 // 100,
                         "runtime": 60 * 256}
    relax = impact_run_resources({"element_size_mm": 0.2}, relaxation=True)
    assert relax == {**cost(0.2), "threads": 2}
    assert impact_run_resources({"element_size_mm": 0.4}, relaxation=True)["threads"] == 1
    assert cost(1.5)["runtime"] == 10  # floor: a job is never given less than 10 min
    with pytest.raises(ValueError, match="element_size_mm = 0 is invalid"):
        cost(0)
