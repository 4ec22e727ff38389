"""The impact case against digitised trials: maximum deformation, CORA and unloading
rows on synthetic trials whose answers are known by construction, and the rows' reasons when
there are none.

Every trajectory is the paper's phase model itself: a loading line, a cubic rebound (Hermite,
joining both lines with their slopes) and an unloading line, sampled at 4,500 Hz with the phase
boundaries half-way between samples. The paper's phase split then recovers the boundaries and
fits exactly, so the average experimental curve, the phase durations and the ratings are
known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from cordsim.analysis import cora
from cordsim.data.experimental import NEEDS_IMPACT_TRIALS
from cordsim.data.paper import load_table
from cordsim.validation.impact import compare, reproduction_rows

DT = 1.0 / 4500.0
T1, T2 = 10.5 * DT, 25.5 * DT  # end of loading, end of rebound (half-way between samples)
V = 4.5  # loading speed, m/s
D2 = 4.0e-3  # displacement at the end of the rebound, m


def trajectory(u: float, scale: float = 1.0, extra_s: float = 0.0):
    """(t, d) from first contact to the first sample at or below zero (plus ``extra_s`` of
    the unloading line beyond): loading at V, rebound, unloading at speed ``u``; d x scale."""
    t_end = T2 + D2 / u
    t = DT * np.arange(int(np.ceil((t_end + extra_s) / DT)) + 1)
    d1, s1, s2 = V * T1, V, -u
    h = T2 - T1
    x = (t - T1) / h  # cubic Hermite on [T1, T2]
    rebound = ((2 * x**3 - 3 * x**2 + 1) * d1 + (x**3 - 2 * x**2 + x) * h * s1
               + (-2 * x**3 + 3 * x**2) * D2 + (x**3 - x**2) * h * s2)
    d = np.where(t < T1, V * t, np.where(t < T2, rebound, D2 - u * (t - T2)))
    return t, scale * d


def fake_run(pellet: str, u: float) -> xr.Dataset:
    """A run dataset with the attributes and 4,500 Hz records the comparison reads; after the
    pellet leaves (d <= 0) it flies on, without contact force, for 3 ms."""
    t, d = trajectory(u, extra_s=3e-3)
    return xr.Dataset(
        {"pellet_displacement_sampled": ("time_sampled", d),
         "pellet_force_sampled": ("time_sampled", np.where(d > 0, 100.0 * d, 0.0))},
        coords={"time_sampled": t},
        attrs={"pellet": pellet, "reading": "overstress", "mesh_name": "m",
               "max_deformation_m": float(d.max()), "max_transverse_compression": 0.6,
               "max_area_reduction_cord": 0.4, "cord_fraction_above_rate_threshold": 0.2,
               "model_fraction": 0.25})


def frames(pellet: str, *trials) -> list[pd.DataFrame]:
    """``read_curve(.., "impact")``-style frames (SI) of the given (t, d) trials."""
    return [pd.DataFrame({"pellet": pellet, "trial": k, "time": t, "displacement": d})
            for k, (t, d) in enumerate(trials, start=1)]


QUALITY = pd.Series({"mesh": "impact_h0.8_t0.13_quarter", "n_cord": 9000, "n_pia": 2000})


def test_trials_scaled_in_displacement_rate_as_closed_form():
    """Trials 1.05 and 1.15 x the model: the experiment's mean maximum is 1.10 x the model's,
    so |d_model - d_exp| / d_exp = 0.1 / 1.1. The average experimental curve is 1.1 x the model
    trajectory, so CORA's shape rating is 1 and its size rating (ratio of the sums of squares)
    1 / 1.1^2: paper rating 0.5 / 1.21 + 0.5. The unloading lines return to zero at the same
    time: no shortfall."""
    ds = fake_run("I", u=2.0)
    trials = [trajectory(2.0, 1.05), trajectory(2.0, 1.15)]
    c = compare(ds, trials)
    assert c.max_deformation_rel_diff == pytest.approx(0.1 / 1.1, rel=1e-12)
    assert c.cora == pytest.approx(0.5 / 1.21 + 0.5, rel=1e-9)
    assert c.unloading_model == pytest.approx(D2 / 2.0, rel=1e-9)
    assert c.unloading_shortfall == pytest.approx(0.0, abs=1e-9)


def test_a_slower_unloading_is_a_shortfall_of_the_model():
    """Trials unloading at half the model's speed from the same rebound end: T_exp = 2 D2 / u,
    T_model = D2 / u; the model is 50% (D2 / u = 2 ms) short. The CORA interval is the trials'
    whole contact, twice the model's unloading: the model's free flight below zero counts."""
    ds = fake_run("I", u=2.0)
    slow = trajectory(1.0)
    c = compare(ds, [slow, slow])
    assert c.unloading_experiment == pytest.approx(D2 / 1.0, rel=1e-9)
    assert c.unloading_shortfall == pytest.approx(0.5, rel=1e-9)
    assert c.cora_interval_s == pytest.approx(slow[0][-1], rel=1e-12)
    # two identical trials average to that trial exactly: the rating is CORA of the model's
    # record (contact, then free flight) against it, sample by sample
    n = slow[0].size
    assert np.allclose(ds.time_sampled.values[:n], slow[0], rtol=0, atol=1e-15)
    direct = cora(slow[0], slow[1], ds.pellet_displacement_sampled.values[:n]).paper_rating
    assert c.cora == pytest.approx(direct, rel=1e-9)
    rows = {(r["quantity"], r["case"], r["unit"]): r
            for r in reproduction_rows({"I_o": ds}, frames("I", slow, slow), QUALITY)}
    assert rows[("unloading_duration_shortfall", "mean", "%")]["project"] == pytest.approx(50.0)
    assert rows[("unloading_duration_shortfall", "mean", "ms")]["project"] == pytest.approx(
        1e3 * D2 / 2.0)
    assert rows[("unloading_duration_shortfall", "mean", "ms")]["paper"] == 5.2
    expected = 100 * abs(ds.attrs["max_deformation_m"] - slow[1].max()) / slow[1].max()
    deformation = rows[("max_deformation_rel_diff", "pellet_I", "%")]
    assert deformation["project"] == pytest.approx(expected, rel=1e-12)
    assert deformation["paper"] == 6.63


def test_summary_rows_run_over_the_pellets_with_trials():
    """Pellets I (trials 1.10 x the model) and II (trials = the model) have trials, III none:
    the per-pellet rows of I and II are computed, III's says it has none; the summaries (mean,
    largest, CORA range) are over I and II and say so."""
    runs = {p: fake_run(p, u=2.0) for p in ("I", "II", "III")}
    curves = frames("I", trajectory(2.0, 1.1)) + frames("II", trajectory(2.0))
    rows = {(r["quantity"], r["case"], r["unit"]): r
            for r in reproduction_rows(runs, curves, QUALITY)}
    diff_i = rows[("max_deformation_rel_diff", "pellet_I", "%")]
    assert diff_i["project"] == pytest.approx(100 * 0.1 / 1.1, rel=1e-9)
    assert "below the mean of 1 trial(s)" in diff_i["note"]
    assert rows[("max_deformation_rel_diff", "pellet_II", "%")]["project"] == pytest.approx(
        0.0, abs=1e-9)
    three = rows[("max_deformation_rel_diff", "pellet_III", "%")]
    assert math.isnan(three["project"]) and three["note"] == "no digitised trials of pellet III"
    mean = rows[("max_deformation_rel_diff", "mean", "%")]
    assert mean["project"] == pytest.approx(50 * 0.1 / 1.1, rel=1e-9)
    assert "over pellets I, II (no trials of III)" in mean["note"]
    bound = rows[("max_deformation_rel_diff_bound", "all_pellets", "%")]
    assert bound["project"] == pytest.approx(100 * 0.1 / 1.1, rel=1e-9)
    assert rows[("cora_rating_min", "all_pellets", "1")]["project"] == pytest.approx(
        0.5 / 1.21 + 0.5, rel=1e-9)
    assert rows[("cora_rating_max", "all_pellets", "1")]["project"] == pytest.approx(1.0,
                                                                                     rel=1e-9)
    assert rows[("cora_rating_mean", "all_pellets", "1")]["paper"] == 0.815
    # with all three pellets, the mean cord rate fraction is written too
    assert rows[("cord_volume_fraction_above_77.22_per_s", "mean", "%")]["project"] == (
        pytest.approx(20.0))


def test_without_trials_every_experiment_row_is_there_and_says_what_it_needs():
    """No digitised trials: each experiment-relative number the paper reports for the impact
    case is a row with no project value and the reason; the element counts are the quarter
    mesh's times 4 (the paper's model is full)."""
    rows = reproduction_rows({"I_o": fake_run("I", u=2.0)}, [], QUALITY)
    by = {(r["quantity"], r["case"], r["unit"]): r for r in rows}
    reported = load_table("reported")
    experiment = reported[reported["quantity"].str.startswith(
        ("max_deformation_rel_diff", "cora_rating", "unloading_duration"))]
    wanted = {(q, c, u) for q, c, u in zip(experiment["quantity"], experiment["case"],
                                           experiment["unit"])
              if not c.startswith("pellet_") or c == "pellet_I"}
    assert wanted <= set(by)
    for key in wanted:
        assert math.isnan(by[key]["project"]) and by[key]["note"] == NEEDS_IMPACT_TRIALS, key
    cord = by[("element_count_cord", "impact_0.8_mm", "count")]
    assert (cord["paper"], cord["project"]) == (37100, 36000)
    assert "9000 elements in the modelled 0.25" in cord["note"]
    assert by[("element_count_pia", "impact_0.8_mm", "count")]["project"] == 8000
    assert ("cord_volume_fraction_above_77.22_per_s", "mean", "%") not in by  # needs all 3


def test_a_run_ending_before_the_trials_start_is_named():
    ds = fake_run("II", u=2.0).isel(time_sampled=slice(0, 2))
    with pytest.raises(ValueError, match="pellet II: the run's record ends at"):
        compare(ds, [trajectory(2.0)])
