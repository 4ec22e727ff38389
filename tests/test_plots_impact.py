"""Figs 8 and 9 (cordsim.reporting.plots.impact) and the model stamp
(cordsim.reporting.plots.common) on synthetic runs: half-sine pellet trajectories whose phases
and maxima are known."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from cordsim.analysis import average_trials
from cordsim.analysis.phases import PHASES
from cordsim.data.paper import reported_value
from cordsim.reporting.plots import impact as plots
from cordsim.reporting.plots.common import model_stamp, paper_element_count
from cordsim.scenarios.impact_metrics import phases
from cordsim.scenarios.impact_settings import PAPER_PELLETS

REL_DIFF = {"I": 0.0663, "II": 0.04, "III": 0.1017}
PAPER_SIZED = {"n_elements": 11_550, "model_fraction": 0.25}  # 46,200 / 4: the paper's model


def _run(pellet: str, peak: float, duration: float = 4e-3, record: float = 1.25,
         **attrs) -> xr.Dataset:
    """A run of ``pellet``: a half sine of ``peak`` (m) lasting ``duration`` (s), recorded for
    ``record`` x ``duration`` at 4,500 Hz (force while the pellet is in the cord)."""
    t = np.arange(0.0, record * duration, 1.0 / 4500.0)
    d = peak * np.sin(np.pi * t / duration)
    ds = xr.Dataset({"time_sampled": ("time_sampled", t),
                     "pellet_displacement_sampled": ("time_sampled", d),
                     "pellet_force_sampled": ("time_sampled", np.where(d > 0, 1e3 * d, 0.0)),
                     "time_from_contact": ("time", t), "pellet_displacement": ("time", d)})
    ds.attrs.update({"pellet": pellet, "pellet_face_area": PAPER_PELLETS[pellet],
                     "max_deformation_m": peak, "mesh_name": "impact_h0.8_t0.13_quarter",
                     **PAPER_SIZED, **attrs})
    return ds


def _runs(**attrs) -> dict[str, xr.Dataset]:
    return {f"{p}_overstress": _run(p, peak, duration, **attrs)
            for p, peak, duration in (("I", 5e-3, 4e-3), ("II", 5.5e-3, 4.4e-3),
                                      ("III", 6e-3, 4.8e-3))}


def _trial_curves(pellet: str, peaks: tuple[float, ...], duration: float) -> list[pd.DataFrame]:
    t = np.arange(0.0, duration + 1e-9, 1.0 / 4500.0)
    return [pd.DataFrame({"pellet": pellet, "trial": k, "time": t,
                          "displacement": peak * np.sin(np.pi * t / duration)})
            for k, peak in enumerate(peaks, start=1)]


def _texts(fig) -> str:
    return " ".join([fig.get_suptitle()] + [t.get_text() for t in fig.texts]
                    + [t.get_text() for ax in fig.axes for t in ax.texts])


def _legend(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().texts]


def test_fig8_draws_the_models_bar_for_each_of_the_three_pellets_and_says_where_data_go():
    fig = plots.fig8(_runs(), [], REL_DIFF, "overstress")
    ax, = fig.axes
    assert fig.get_suptitle().startswith("Fig. 8: maximum deformation of the SCP complex")
    assert [1e-3 * p.get_height() for p in ax.patches] == pytest.approx([5e-3, 5.5e-3, 6e-3])
    assert [t.get_text().split("\n")[0] for t in ax.get_xticklabels()] == [
        "Pellet I", "Pellet II", "Pellet III"]
    assert "(mm)" in ax.get_ylabel() and _legend(ax) == ["model (mm)"]
    assert "appear when digitised curves are present" in _texts(fig)
    assert "paper: model 10.17% from exp." in _texts(fig)
    assert "NOT THE PAPER'S MODEL" not in _texts(fig)
    plt.close(fig)


def test_fig8_draws_the_experimental_mean_and_range_beside_the_model():
    curves = _trial_curves("I", (4.6e-3, 5.0e-3, 5.4e-3), 4e-3)
    fig = plots.fig8(_runs(), curves, REL_DIFF, "overstress")
    ax, = fig.axes
    heights = [1e-3 * p.get_height() for p in ax.patches]
    assert len(heights) == 4 and heights[1] == pytest.approx(5.0e-3, rel=1e-3)
    assert "experiment: mean, range of the trials (mm)" in _legend(ax)
    assert "appear when digitised curves are present" not in _texts(fig)
    plt.close(fig)


def test_fig8_keeps_a_slot_for_a_paper_pellet_without_a_run():
    fig = plots.fig8({"I_overstress": _run("I", 5e-3)}, [], REL_DIFF, "overstress")
    assert len(fig.axes[0].patches) == 1
    assert "no run of pellet II" in _texts(fig) and "no run of pellet III" in _texts(fig)
    plt.close(fig)


def test_fig9_compares_the_durations_of_the_three_phases():
    runs = _runs()
    fig = plots.fig9(runs, [], "overstress")
    ax, = fig.axes
    assert fig.get_suptitle().startswith("Fig. 9: durations of the loading, rebound and")
    assert [t.get_text() for t in ax.get_xticklabels()] == [
        "1) loading", "2) rebound", "3) unloading"]
    assert ax.get_ylabel() == "phase duration (ms)"
    # one bar per phase and pellet, each the duration of the run's phase split, unloading
    # included to its end (not cut where the record or the contact stops)
    expected = [1e3 * phases(ds).durations[p] for ds in runs.values() for p in PHASES]
    assert [p.get_height() for p in ax.patches] == pytest.approx(expected)
    # the three phases of each pellet add up to its half sine's 4.0 / 4.4 / 4.8 ms
    totals = np.add.reduceat(expected, [0, 3, 6])
    assert totals == pytest.approx([4.0, 4.4, 4.8], rel=0.05)
    implied = plots.unloading_implied_by_paper()
    assert ax.get_ylim()[1] > 1e3 * implied["experiment"]
    assert all(label.endswith(" ms") or label.endswith("(ms)") for label in _legend(ax))
    assert "appear when digitised curves are present" in _texts(fig)
    plt.close(fig)


def test_fig9_draws_the_mean_phase_durations_of_the_trials_beside_the_model():
    curves = _trial_curves("II", (5.0e-3, 5.6e-3), 6e-3)
    fig = plots.fig9(_runs(), curves, "overstress")
    ax, = fig.axes
    avg = average_trials([(df["time"].to_numpy(), df["displacement"].to_numpy())
                          for df in curves])
    heights = [p.get_height() for p in ax.patches]
    assert len(heights) == 12
    assert heights[6:9] == pytest.approx([1e3 * avg.durations_mean[p] for p in PHASES])
    assert "Pellet II, experiment: mean of 2 trials (ms)" in _legend(ax)
    plt.close(fig)


def test_fig9_says_when_a_runs_unloading_end_is_extrapolated():
    runs = {"I_overstress": _run("I", 5e-3, record=0.9)}  # still in contact at the end
    fig = plots.fig9(runs, [], "overstress")
    assert "pellet I: contact ends (the pellet leaves the cord, or the run stops) before" in \
        _texts(fig)
    plt.close(fig)


def test_the_papers_unloading_shortfall_implies_experiment_and_model_durations():
    implied = plots.unloading_implied_by_paper()
    # 5.2 ms is 60% of the experiment's unloading: 8.67 ms, the model's 3.47 ms
    assert implied["experiment"] == pytest.approx(5.2e-3 / 0.6)
    assert implied["experiment"] - implied["model"] == pytest.approx(
        reported_value("unloading_duration_shortfall", "mean", "ms"))


def test_model_stamp_names_a_model_that_is_not_the_papers():
    assert paper_element_count() == 37_100 + 9_100
    assert model_stamp(_runs().values()) == ""
    smoke = _run("I", 5e-3, n_elements=280, model_fraction=0.25,
                 mesh_name="impact_h1.5_t0.13_quarter", setting_end_time=5e-3)
    assert model_stamp([smoke]) == ("NOT THE PAPER'S MODEL: impact_h1.5_t0.13_quarter "
                                    "(1,120 elements), run to 5 ms (paper: 46,200 elements of "
                                    "0.8 mm)")
    fig = plots.fig9({"I_overstress": smoke}, [], "overstress")
    assert model_stamp([smoke]) in _texts(fig)
    plt.close(fig)
