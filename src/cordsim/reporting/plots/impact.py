"""Figs 7-9, 12, 13: the pellet impacts (Persson et al. 2009) in the paper's terms.

* Fig. 7: pellet displacement vs time from first contact, per pellet, with the loading / rebound /
  unloading phases the paper's method finds (:func:`cordsim.scenarios.impact_metrics.phases`);
* Fig. 8: maximum deformation of the SCP complex for the three pellets, the model's bar beside
  the experimental mean with the trials' range, and the paper's reported model-experiment
  difference;
* Fig. 9: the durations of the loading, rebound and unloading phases per pellet, model beside
  experiment, with the paper's mean unloading shortfall (60%, 5.2 ms);
* Fig. 12: cord volume fraction by maximum mean strain rate (the effective rate of the element
  strain increment over a sampling interval, maximised over time; 77.22 /s: the calibration limit);
* Fig. 13: pia volume fraction by maximum principal strain over the contact in the impact zone,
  with the failure strains the paper cites (20%; 28-48%).

Experimental trials are drawn only from digitised files in ``data/experimental/impact/``; when
there are none the figure says where they would appear. Runs are the default QLV reading, one per
pellet; runs that are not the paper's model are stamped
(:func:`cordsim.reporting.plots.common.title`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from cordsim.analysis import average_trials  # noqa: E402
from cordsim.analysis.phases import PHASES  # noqa: E402
from cordsim.data.experimental import experimental_trials  # noqa: E402
from cordsim.data.paper import reported_value  # noqa: E402
from cordsim.reporting.plots.common import (PHASE_COLORS, data_note, footer, stamp,  # noqa: E402
                                            title, unique_legend)
from cordsim.scenarios.impact_metrics import phases, sampled_contact_end  # noqa: E402
from cordsim.scenarios.impact_settings import PAPER_PELLETS  # noqa: E402

PELLET_COLORS = ("tab:blue", "tab:orange", "tab:green")
EXPERIMENT_WHERE = ("experimental bars (mean of the digitised trials, whiskers: their {spread})\n"
                    "appear when digitised curves are present in data/experimental/impact/\n"
                    "(none are public)")


def _pellets(runs: Mapping[str, xr.Dataset]) -> list[xr.Dataset]:
    return sorted(runs.values(), key=lambda ds: ds.attrs["pellet"])


def _trials(curves: Sequence[pd.DataFrame], pellet: str) -> list[pd.DataFrame]:
    return [df for df in curves if str(df["pellet"].iloc[0]) == pellet]


def _model_note(curves: Sequence[pd.DataFrame], reading: str) -> str:
    return f"model: QLV {reading}; {data_note(len(curves))}"


def fig7(runs: Mapping[str, xr.Dataset], curves: Sequence[pd.DataFrame],
         reading: str) -> plt.Figure:
    """Trajectories with their phases; ``curves``: ``read_curve(path, "impact")`` frames."""
    dss = _pellets(runs)
    fig, axes = plt.subplots(1, len(dss), figsize=(4.2 * len(dss), 3.8), squeeze=False,
                             sharey=True)
    for ax, ds in zip(axes[0], dss):
        t, d = 1e3 * ds.time_from_contact.values, 1e3 * ds.pellet_displacement.values
        ax.plot(t, d, "k-", lw=1.2, label="model (mm)")
        ax.plot(1e3 * ds.time_sampled, 1e3 * ds.pellet_displacement_sampled, "k.", ms=3,
                label="model at 4,500 Hz (mm)")
        split = phases(ds)
        for (name, color), lo, hi in zip(PHASE_COLORS.items(), *_phase_bounds(split)):
            ax.axvspan(1e3 * lo, 1e3 * hi, color=color, alpha=0.12,
                       label=f"{name} {1e3 * (hi - lo):.2f} ms")
        for df in _trials(curves, ds.attrs["pellet"]):
            ax.plot(1e3 * df["time"], 1e3 * df["displacement"], "-", color="0.5", lw=0.8,
                    label=f"trial {df['trial'].iloc[0]} (mm)")
        ax.set_title(f"Pellet {ds.attrs['pellet']} ({1e6 * ds.attrs['pellet_face_area']:g} mm$^2$)")
        ax.set_xlabel("time from contact (ms)")
        ax.axhline(0.0, color="0.7", lw=0.5)
        ax.legend(fontsize=6, loc="lower center")
    axes[0, 0].set_ylabel("pellet displacement (mm)")
    fig.tight_layout()
    title(fig, "Fig. 7: pellet trajectories, phases by the paper's method", dss)
    footer(fig, _model_note(curves, reading))
    return fig


def _phase_bounds(split) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(starts, ends) of the loading, rebound and unloading of a phase split, s."""
    bounds = (split.t_start, split.t_load_end, split.t_rebound_end, split.t_end)
    return bounds[:-1], bounds[1:]


def _slots(runs: Mapping[str, xr.Dataset]) -> tuple[list[str], dict[str, xr.Dataset]]:
    """The paper's pellets, then any other pellet run, and the run of each (where there is one)."""
    by_pellet = {str(ds.attrs["pellet"]): ds for ds in runs.values()}
    names = list(PAPER_PELLETS) + sorted(set(by_pellet) - set(PAPER_PELLETS))
    return names, by_pellet


def fig8(runs: Mapping[str, xr.Dataset], curves: Sequence[pd.DataFrame],
         paper_rel_diff: Mapping[str, float], reading: str) -> plt.Figure:
    """Maximum deformation per pellet: the model's bar beside the mean of the digitised trials
    (whiskers: their range), for the paper's three pellets; ``paper_rel_diff``: pellet -> the
    paper's reported model-experiment difference (fraction; the paper gives no absolute
    values)."""
    names, by_pellet = _slots(runs)
    measured = experimental_trials(curves)
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    x = np.arange(len(names))
    width = 0.38
    top = max([1e3 * ds.attrs["max_deformation_m"] for ds in by_pellet.values()]
              + [1e3 * d.max() for trials in measured.values() for _, d in trials])
    for xi, name in zip(x, names):
        if name not in by_pellet:
            ax.text(xi - 0.5 * width, 0.02 * top, f"no run of pellet {name}\nin this "
                    "configuration", rotation=90, ha="center", va="bottom", fontsize=7)
            continue
        value = 1e3 * by_pellet[name].attrs["max_deformation_m"]
        ax.bar(xi - 0.5 * width, value, width, color="0.35", label="model (mm)")
        paper = (f"\npaper: model {100 * paper_rel_diff[name]:.2f}% from exp."
                 if name in paper_rel_diff else "")
        ax.annotate(f"{value:.2f} mm{paper}", (xi - 0.5 * width, value), ha="center",
                    va="bottom", fontsize=7)
        peaks = [1e3 * d.max() for _, d in measured.get(name, [])]
        if peaks:
            mean = float(np.mean(peaks))
            ax.bar(xi + 0.5 * width, mean, width, color="tab:red", alpha=0.5,
                   yerr=[[mean - min(peaks)], [max(peaks) - mean]], capsize=4,
                   label="experiment: mean, range of the trials (mm)")
            ax.annotate(f"{mean:.2f} mm\n{len(peaks)} trials", (xi + 0.5 * width, max(peaks)),
                        ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, [f"Pellet {n}\n({1e6 * PAPER_PELLETS[n]:g} mm$^2$)" if n in PAPER_PELLETS
                      else f"Pellet {n}" for n in names])
    ax.set_xlim(-0.6, len(names) - 0.4)
    ax.set_ylabel("maximum deformation of the SCP complex (mm)")
    ax.set_ylim(0, 1.35 * top)
    if not measured:
        ax.text(0.5, 0.97, EXPERIMENT_WHERE.format(spread="range"), transform=ax.transAxes,
                ha="center", va="top", fontsize=7, bbox=dict(facecolor="white", edgecolor="0.6"))
    unique_legend(ax, fontsize=7, loc="upper right" if measured else "center right")
    fig.tight_layout()
    title(fig, "Fig. 8: maximum deformation of the SCP complex, model vs experiment",
          by_pellet.values())
    footer(fig, _model_note(curves, reading))
    return fig


def unloading_implied_by_paper() -> dict[str, float]:
    """The mean unloading durations (s) the paper's "60% (5.2 ms) shorter" implies: the
    experiment's T = 5.2 ms / 0.60 and the model's T - 5.2 ms (approximate: the paper averages
    per-pellet numbers)."""
    shortfall = reported_value("unloading_duration_shortfall", "mean", "%")
    difference = reported_value("unloading_duration_shortfall", "mean", "ms")
    experiment = difference / shortfall
    return {"experiment": experiment, "model": experiment - difference}


def fig9(runs: Mapping[str, xr.Dataset], curves: Sequence[pd.DataFrame],
         reading: str) -> plt.Figure:
    """Duration of each phase (loading, rebound, unloading) per pellet, the model's bar beside
    the mean of the digitised trials (whiskers: their standard deviation), each phase to its
    end by the paper's split (the unloading to where its fitted line returns to the contact
    displacement), with the mean unloading durations the paper's shortfall implies."""
    names, by_pellet = _slots(runs)
    pellets = [n for n in names if n in by_pellet]
    measured = experimental_trials(curves)
    fig, ax = plt.subplots(figsize=(7.2, 4.6))
    n_bars = 2 * len(pellets)
    width = 0.84 / n_bars
    extrapolated = []
    for k, (name, color) in enumerate(zip(pellets, PELLET_COLORS)):
        ds = by_pellet[name]
        split = phases(ds)
        if split.t_end > ds.time_sampled.values[sampled_contact_end(ds)]:
            extrapolated.append(name)
        offset = (2 * k - (n_bars - 1) / 2) * width
        model = [1e3 * split.durations[p] for p in PHASES]
        bars = ax.bar(np.arange(3) + offset, model, width, color=color,
                      label=f"Pellet {name}, model (ms)")
        # on white, so that the paper's unloading lines drawn across the bars do not strike
        # them out
        ax.bar_label(bars, [f"{v:.2f}" for v in model], fontsize=6,
                     bbox=dict(facecolor="white", edgecolor="none", pad=0.3))
        if name in measured:
            avg = average_trials(measured[name])
            mean = [1e3 * avg.durations_mean[p] for p in PHASES]
            bars = ax.bar(np.arange(3) + offset + width, mean, width, color=color, alpha=0.45,
                          hatch="//", yerr=[1e3 * avg.durations_std[p] for p in PHASES],
                          capsize=3, label=f"Pellet {name}, experiment: mean of "
                          f"{len(measured[name])} trials (ms)")
            ax.bar_label(bars, [f"{v:.2f}" for v in mean], fontsize=6)
    implied = unloading_implied_by_paper()
    for (who, value), style in zip(implied.items(), ("--", ":")):
        ax.hlines(1e3 * value, 2 - 0.45, 2 + 0.45, colors="k", linestyles=style,
                  label=f"paper, mean unloading: {who} ~{1e3 * value:.1f} ms")
    ax.set_xticks(np.arange(3), [f"{i}) {p}" for i, p in enumerate(PHASES, start=1)])
    ax.set_xlim(-0.5, 2.5)
    ax.set_ylabel("phase duration (ms)")
    ax.set_ylim(0, 1.3 * ax.get_ylim()[1])
    if not measured:
        ax.text(0.02, 0.97, EXPERIMENT_WHERE.format(spread="standard deviation"),
                transform=ax.transAxes, ha="left", va="top", fontsize=7,
                bbox=dict(facecolor="white", edgecolor="0.6"))
    ax.legend(fontsize=6, loc="center left")
    fig.tight_layout()
    title(fig, "Fig. 9: durations of the loading, rebound and unloading phases, model vs "
          "experiment", [by_pellet[n] for n in pellets])
    notes = [_model_note(curves, reading), "unloading: to where its fitted line returns to the "
             "contact displacement; paper: the model's unloading 60% (5.2 ms) shorter than the "
             "experiment's on average"]
    if extrapolated:
        notes.append(f"pellet {', '.join(extrapolated)}: contact ends (the pellet leaves the "
                     "cord, or the run stops) before the trajectory is back at the contact "
                     "displacement; the unloading end is where its fitted line reaches it")
    footer(fig, "; ".join(notes))
    return fig


def fig12(runs: Mapping[str, xr.Dataset], paper_fraction: Mapping[str, float],
          threshold: float, reading: str) -> plt.Figure:
    """Cord volume fraction at or above each strain rate, by the run's ``rate_measure`` (solid:
    the measure the reproduction reads) and the other measure beside it (dashed);
    ``paper_fraction``: pellet -> the paper's fraction above ``threshold`` (77.22 /s)."""
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    first = _pellets(runs)[0]
    measure = first.attrs["rate_measure"]
    other = next(v for v in first.data_vars if v.startswith("cord_rate_fraction_"))
    interval_us = 1e6 * first.attrs["strain_rate_interval_s"]
    labels = {"loading_mean": "loading-phase mean rate",
              "sampled_max": f"largest rate over {interval_us:.4g} us"}
    for ds, color in zip(_pellets(runs), PELLET_COLORS):
        name = ds.attrs["pellet"]
        model = 100 * ds.attrs["cord_fraction_above_rate_threshold"]
        alt = ds[other].attrs["rate_measure"]
        alt_value = 100 * ds.attrs[f"cord_fraction_above_rate_threshold_{alt}"]
        ax.plot(ds.rate_threshold, 100 * ds.cord_rate_fraction, "-", color=color,
                label=f"Pellet {name}, {labels[measure]}: {model:.1f}%")
        ax.plot(ds.rate_threshold, 100 * ds[other], "--", color=color, lw=0.8,
                label=f"Pellet {name}, {labels[alt]}: {alt_value:.1f}%")
        ax.plot([threshold], [100 * paper_fraction[name]], "s", color=color, mfc="none",
                label=f"Pellet {name}: paper {100 * paper_fraction[name]:.1f}%")
    ax.axvline(threshold, color="0.5", ls="--", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("strain rate of each cord element over the contact (1/s)")
    ax.set_ylabel("cord volume fraction at or above (%)")
    ax.legend(fontsize=7)
    ax.set_title(f"Fig. 12: cord strain rates (calibrated up to {threshold:g} /s); QLV {reading}",
                 fontsize=9)
    fig.tight_layout()
    stamp(fig, runs.values())
    return fig


def fig13(runs: Mapping[str, xr.Dataset], reading: str) -> plt.Figure:
    """Pia volume fraction in the impact zone at or above each maximum principal strain over
    the contact (to the pellet's separation: the strains of the impact, whatever the run's
    length)."""
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    ax.axvspan(28, 48, color="tab:red", alpha=0.1, label="pia failure 28-48% (Kimpara)")
    ax.axvline(20, color="tab:red", ls="--", lw=0.8, label="damage from 20% (Jin et al. 2006)")
    for ds, color in zip(_pellets(runs), PELLET_COLORS):
        if "pia_strain_fraction" in ds:
            ax.plot(100 * ds.strain_threshold, 100 * ds.pia_strain_fraction, "-", color=color,
                    label=f"Pellet {ds.attrs['pellet']}")
    ax.set_xlabel("maximum principal strain over the contact (%)")
    ax.set_ylabel("pia volume fraction at or above (%)")
    ax.legend(fontsize=7)
    ax.set_title(f"Fig. 13: pia strain near the impact (pellet + 1 cord diameter each side); "
                 f"QLV {reading}", fontsize=9)
    fig.tight_layout()
    stamp(fig, runs.values())
    return fig
