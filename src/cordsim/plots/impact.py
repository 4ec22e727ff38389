"""Figs 7-9, 12, 13: the pellet impacts (Persson et al. 2009) in the paper's terms.

* Fig. 7: pellet displacement vs time from first contact, per pellet, with the loading / rebound /
  unloading phases the paper's method finds (:func:`cordsim.scenarios.impact.phases`);
* Fig. 8: maximum deformation per pellet, with the paper's reported model-experiment difference;
* Fig. 9: the unloading phase, aligned at its start, with its duration;
* Fig. 12: cord volume fraction by maximum mean strain rate (the effective rate of the element
  strain increment over a sampling interval, maximised over time; 77.22 /s: the calibration limit);
* Fig. 13: pia volume fraction by maximum principal strain over the contact in the impact zone,
  with the failure strains the paper cites (20%; 28-48%).

Experimental trials are drawn only from digitised files in ``data/experimental/impact/``; when
there are none the figure says so. Runs are the default QLV reading, one per pellet.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from cordsim.scenarios.impact import phases, sampled_contact_end  # noqa: E402

NO_DATA_NOTE = "no experimental curves are bundled (data/experimental/impact/ is empty)"
PHASE_COLORS = {"loading": "tab:blue", "rebound": "tab:orange", "unloading": "tab:green"}


def _pellets(runs: Mapping[str, xr.Dataset]) -> list[xr.Dataset]:
    return sorted(runs.values(), key=lambda ds: ds.attrs["pellet"])


def _trials(curves: Sequence[pd.DataFrame], pellet: str) -> list[pd.DataFrame]:
    return [df for df in curves if str(df["pellet"].iloc[0]) == pellet]


def _note(fig: plt.Figure, curves: Sequence[pd.DataFrame], reading: str) -> None:
    text = NO_DATA_NOTE if not curves else f"{len(curves)} digitised trial(s)"
    fig.text(0.5, -0.02, f"model: QLV {reading}; {text}", ha="center", fontsize=8)


def fig7(runs: Mapping[str, xr.Dataset], curves: Sequence[pd.DataFrame],
         reading: str) -> plt.Figure:
    """Trajectories with their phases; ``curves``: ``read_curve(path, "impact")`` frames."""
    dss = _pellets(runs)
    fig, axes = plt.subplots(1, len(dss), figsize=(4.2 * len(dss), 3.8), squeeze=False,
                             sharey=True)
    for ax, ds in zip(axes[0], dss):
        t, d = 1e3 * ds.time_from_contact.values, 1e3 * ds.pellet_displacement.values
        ax.plot(t, d, "k-", lw=1.2, label="model")
        ax.plot(1e3 * ds.time_sampled, 1e3 * ds.pellet_displacement_sampled, "k.", ms=3,
                label="model at 4,500 Hz")
        split = phases(ds)
        bounds = (split.t_start, split.t_load_end, split.t_rebound_end, split.t_end)
        for (name, color), lo, hi in zip(PHASE_COLORS.items(), bounds[:-1], bounds[1:]):
            ax.axvspan(1e3 * lo, 1e3 * hi, color=color, alpha=0.12, label=name)
        for df in _trials(curves, ds.attrs["pellet"]):
            ax.plot(1e3 * df["time"], 1e3 * df["displacement"], "-", color="0.5", lw=0.8,
                    label=f"trial {df['trial'].iloc[0]}")
        ax.set_title(f"Pellet {ds.attrs['pellet']} ({1e6 * ds.attrs['pellet_face_area']:g} mm$^2$)")
        ax.set_xlabel("time from contact (ms)")
        ax.axhline(0.0, color="0.7", lw=0.5)
    axes[0, 0].set_ylabel("pellet displacement (mm)")
    axes[0, 0].legend(fontsize=7, loc="lower center")
    _note(fig, curves, reading)
    fig.suptitle("Fig. 7: pellet trajectories, phases by the paper's method")
    fig.tight_layout()
    return fig


def fig8(runs: Mapping[str, xr.Dataset], curves: Sequence[pd.DataFrame],
         paper_rel_diff: Mapping[str, float], reading: str) -> plt.Figure:
    """Maximum deformation per pellet; ``paper_rel_diff``: pellet -> the paper's reported
    model-experiment difference (fraction). The paper gives no absolute values, so without
    digitised trials only the model and the reported difference are shown."""
    dss = _pellets(runs)
    names = [ds.attrs["pellet"] for ds in dss]
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    x = np.arange(len(dss))
    model = [1e3 * ds.attrs["max_deformation_m"] for ds in dss]
    ax.bar(x, model, 0.5, color="0.3", label="model")
    for xi, name, value in zip(x, names, model):
        ax.annotate(f"{value:.2f} mm\npaper: model {100 * paper_rel_diff[name]:.2f}% from exp.",
                    (xi, value), ha="center", va="bottom", fontsize=7)
        peaks = [1e3 * df["displacement"].max() for df in _trials(curves, name)]
        if peaks:
            ax.errorbar(xi + 0.3, np.mean(peaks), yerr=[[np.mean(peaks) - min(peaks)],
                        [max(peaks) - np.mean(peaks)]], fmt="o", color="tab:red",
                        label="experiment mean, range" if xi == 0 else None)
    ax.set_xticks(x, [f"Pellet {n}" for n in names])
    ax.set_ylabel("maximum deformation (mm)")
    ax.set_ylim(0, 1.3 * max(model))
    ax.legend(fontsize=8)
    _note(fig, curves, reading)
    ax.set_title("Fig. 8: maximum deformation of the SCP complex")
    fig.tight_layout()
    return fig


def fig9(runs: Mapping[str, xr.Dataset], curves: Sequence[pd.DataFrame],
         reading: str) -> plt.Figure:
    """Unloading phase of each pellet, time from the end of the rebound, with its duration."""
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    for ds, color in zip(_pellets(runs), ("tab:blue", "tab:orange", "tab:green")):
        split = phases(ds)
        k = sampled_contact_end(ds) + 1
        t = ds.time_sampled.values[:k]
        d = ds.pellet_displacement_sampled.values[:k]
        late = t >= split.t_rebound_end
        duration = split.durations["unloading"]
        ax.plot(1e3 * (t[late] - split.t_rebound_end), 1e3 * d[late], "o-", ms=3, color=color,
                label=f"Pellet {ds.attrs['pellet']}: model unloading {1e3 * duration:.2f} ms")
        for df in _trials(curves, ds.attrs["pellet"]):
            ax.plot(1e3 * (df["time"] - split.t_rebound_end), 1e3 * df["displacement"], "-",
                    color=color, lw=0.6, alpha=0.6)
    ax.set_xlabel("time from end of rebound (ms)")
    ax.set_ylabel("pellet displacement (mm)")
    ax.set_xlim(left=0.0)
    ax.legend(fontsize=7)
    _note(fig, curves, reading)
    ax.set_title("Fig. 9: unloading (paper: model 60% / 5.2 ms shorter than experiment)")
    fig.tight_layout()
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
    for ds, color in zip(_pellets(runs), ("tab:blue", "tab:orange", "tab:green")):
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
    return fig


def fig13(runs: Mapping[str, xr.Dataset], reading: str) -> plt.Figure:
    """Pia volume fraction in the impact zone at or above each maximum principal strain over
    the contact (to the pellet's separation: the strains of the impact, whatever the run's
    length)."""
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    ax.axvspan(28, 48, color="tab:red", alpha=0.1, label="pia failure 28-48% (Kimpara)")
    ax.axvline(20, color="tab:red", ls="--", lw=0.8, label="damage from 20% (Jin et al. 2006)")
    for ds, color in zip(_pellets(runs), ("tab:blue", "tab:orange", "tab:green")):
        if "pia_strain_fraction" in ds:
            ax.plot(100 * ds.strain_threshold, 100 * ds.pia_strain_fraction, "-", color=color,
                    label=f"Pellet {ds.attrs['pellet']}")
    ax.set_xlabel("maximum principal strain over the contact (%)")
    ax.set_ylabel("pia volume fraction at or above (%)")
    ax.legend(fontsize=7)
    ax.set_title(f"Fig. 13: pia strain near the impact (pellet + 1 cord diameter each side); "
                 f"QLV {reading}", fontsize=9)
    fig.tight_layout()
    return fig
