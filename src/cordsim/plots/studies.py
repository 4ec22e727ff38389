"""Figs 3, 10 and 11: the trajectory average, the pia study and the velocity study.

* Fig. 3: pellet trajectories split into loading / rebound / unloading (lines, cubic, lines) and
  their pointwise average, by the paper's method (:func:`cordsim.analysis.average_trials`). The
  trials are the digitised files of ``data/experimental/impact/`` when present; otherwise the
  model's runs at the paper's min / average / max pellet velocities, drawn as VIRTUAL trials
  (generated, not measured);
* Fig. 10: maximum transverse compression against pia thickness (the linear elastic pia marked),
  maximum deformation per pia variant, and the pia strain distribution in the impact zone;
* Fig. 11: pellet trajectories at the min / average / max velocities of the paper's table.

Every function takes ``runs`` (run name -> dataset), ``members`` (pellet -> [(variant, run)]),
``pia`` (run -> its pia model and thickness, :attr:`cordsim.studies.StudyPlan.pia`), the
digitised ``curves`` (``read_curve(.., "impact")`` frames) and the QLV ``reading`` of the runs.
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
from cordsim.experimental import experimental_trials  # noqa: E402
from cordsim.studies import run_trial  # noqa: E402

Members = Mapping[str, Sequence[Sequence[str]]]
PHASE_COLORS = {"loading": "tab:blue", "rebound": "tab:orange", "unloading": "tab:green"}
VIRTUAL_NOTE = ("VIRTUAL trials: model runs at the paper's min / average / max pellet velocities "
                "(generated, not measured); no digitised trials in data/experimental/impact/")
NO_DATA_NOTE = "no experimental curves are bundled (data/experimental/impact/ is empty)"


def _panels(n: int, height: float = 3.8) -> tuple[plt.Figure, np.ndarray]:
    fig, axes = plt.subplots(1, n, figsize=(4.4 * n, height), squeeze=False)
    return fig, axes[0]


def _footer(fig: plt.Figure, text: str) -> None:
    """A note under the axes (call after ``tight_layout``; saving with a tight box keeps it)."""
    fig.text(0.5, 0.0, text, ha="center", va="top", fontsize=8, wrap=True)


def fig3(runs: Mapping[str, xr.Dataset], members: Members, pia: Mapping[str, Mapping],
         curves: Sequence[pd.DataFrame], reading: str) -> plt.Figure:
    """One panel per pellet: the trials, their phases and the average (see the module doc)."""
    measured = experimental_trials(curves)
    fig, axes = _panels(len(members))
    for ax, (pellet, pairs) in zip(axes, sorted(members.items())):
        virtual = pellet not in measured
        trials = ([run_trial(runs[run]) for _, run in pairs] if virtual else measured[pellet])
        labels = ([f"virtual: {variant} velocity" for variant, _ in pairs] if virtual
                  else [f"trial {k}" for k in range(1, len(trials) + 1)])
        for (t, d), label in zip(trials, labels):
            ax.plot(1e3 * t, 1e3 * d, lw=0.8, alpha=0.6, label=label)
        try:
            avg = average_trials(trials)
        except ValueError as err:
            ax.text(0.5, 0.5, f"no phase split:\n{err}", transform=ax.transAxes, ha="center",
                    va="center", fontsize=6, wrap=True)
        else:
            ends = np.cumsum([0.0, *avg.durations_mean.values()])
            for (name, color), lo, hi in zip(PHASE_COLORS.items(), ends[:-1], ends[1:]):
                ax.axvspan(1e3 * lo, 1e3 * hi, color=color, alpha=0.12,
                           label=f"{name} {1e3 * (hi - lo):.2f} ms")
            ax.plot(1e3 * avg.t, 1e3 * avg.mean, "k-", lw=2.0, label="average (fitted phases)")
            ax.fill_between(1e3 * avg.t, 1e3 * (avg.mean - avg.std), 1e3 * (avg.mean + avg.std),
                            color="k", alpha=0.1, lw=0)
        ax.set_title(f"Pellet {pellet}" + (" (VIRTUAL trials)" if virtual else ""))
        ax.set_xlabel("time from first contact (ms)")
        ax.set_ylabel("pellet displacement (mm)")
        ax.legend(fontsize=6)
    fig.tight_layout()
    _footer(fig, (VIRTUAL_NOTE if not measured else f"{len(curves)} digitised trial(s)")
            + f"; model: QLV {reading}; phases: loading and unloading linear, rebound cubic")
    return fig


def _pia_rows(runs: Mapping[str, xr.Dataset], members: Members, pia: Mapping[str, Mapping]
              ) -> pd.DataFrame:
    rows = []
    for pellet, pairs in sorted(members.items()):
        for variant, run in pairs:
            ds = runs[run]
            rows.append({"pellet": pellet, "variant": variant, "run": run,
                         "thickness_mm": pia[run]["thickness_mm"],
                         "compression": float(ds.attrs["max_transverse_compression"]),
                         "deformation": float(ds.attrs["max_deformation_m"])})
    return pd.DataFrame(rows)


def fig10(runs: Mapping[str, xr.Dataset], members: Members, pia: Mapping[str, Mapping],
          curves: Sequence[pd.DataFrame], reading: str) -> plt.Figure:
    """(a) max compression vs pia thickness, (b) max deformation per variant with the
    experimental mean where digitised trials exist, (c) pia strain distribution (first pellet)."""
    df = _pia_rows(runs, members, pia)
    fig, (ax_a, ax_b, ax_c) = _panels(3)
    for pellet, sub in df.groupby("pellet", sort=True):
        ogden = sub[sub["variant"] != "linear"]
        line, = ax_a.plot(ogden["thickness_mm"], 100 * ogden["compression"], "o-",
                          label=f"Pellet {pellet}, Ogden pia")
        lin = sub[sub["variant"] == "linear"]
        ax_a.plot(lin["thickness_mm"], 100 * lin["compression"], "s", mfc="none",
                  color=line.get_color(), label=f"Pellet {pellet}, linear elastic pia")
    ax_a.set_xlabel("pia thickness (mm)")
    ax_a.set_ylabel("max transverse compression (%)")
    ax_a.legend(fontsize=6)
    variants = list(dict.fromkeys(df["variant"]))
    pellets = sorted(df["pellet"].unique())
    width = 0.8 / len(variants)
    for k, variant in enumerate(variants):
        sub = df[df["variant"] == variant].set_index("pellet").reindex(pellets)
        ax_b.bar(np.arange(len(pellets)) + (k - (len(variants) - 1) / 2) * width,
                 1e3 * sub["deformation"], width, label=variant)
    measured = experimental_trials(curves)
    for i, pellet in enumerate(pellets):
        if pellet in measured:
            mean = np.mean([d.max() for _, d in measured[pellet]])
            ax_b.hlines(1e3 * mean, i - 0.45, i + 0.45, colors="k", label="experimental mean"
                        if i == 0 else None)
    ax_b.set_xticks(np.arange(len(pellets)), [f"Pellet {p}" for p in pellets])
    ax_b.set_ylabel("max pellet displacement (mm)")
    ax_b.legend(fontsize=6, title="pia variant", title_fontsize=6)
    first = pellets[0]
    for variant, run in members[first]:
        ds = runs[run]
        if "pia_strain_fraction" in ds:
            ax_c.plot(100 * ds.strain_threshold, 100 * ds.pia_strain_fraction, label=variant)
    for s in (20, 28, 48):
        ax_c.axvline(s, color="0.5", ls=":", lw=0.8)
    ax_c.set_xlabel("max principal strain over the contact, threshold (%)")
    ax_c.set_title(f"Pellet {first}: pia in the impact zone")
    ax_c.set_ylabel("pia volume with strain >= threshold (%)")
    ax_c.legend(fontsize=6)
    fig.tight_layout()
    _footer(fig, (NO_DATA_NOTE if not curves else f"{len(curves)} digitised trial(s)")
            + f"; model: QLV {reading}; dotted: pia damage / failure strains (20%, 28-48%)")
    return fig


def fig11(runs: Mapping[str, xr.Dataset], members: Members, pia: Mapping[str, Mapping],
          curves: Sequence[pd.DataFrame], reading: str) -> plt.Figure:
    """One panel per pellet: trajectories at the paper's min / average / max velocities, from
    first contact to separation at the experiment's 4,500 Hz (the free flight after it would set
    the scale), with any digitised trials."""
    measured = experimental_trials(curves)
    fig, axes = _panels(len(members))
    for ax, (pellet, pairs) in zip(axes, sorted(members.items())):
        for t, d in measured.get(pellet, []):
            ax.plot(1e3 * t, 1e3 * d, color="0.6", lw=0.8)
        for variant, run in pairs:
            t, d = run_trial(runs[run])
            ax.plot(1e3 * t, 1e3 * d,
                    label=f"{variant}: {runs[run].attrs['pellet_velocity']:.2f} m/s")
        ax.set_title(f"Pellet {pellet}")
        ax.set_xlabel("time from first contact (ms)")
        ax.set_ylabel("pellet displacement (mm)")
        ax.legend(fontsize=7, title="model, impact velocity", title_fontsize=7)
    fig.tight_layout()
    _footer(fig, (NO_DATA_NOTE if not curves else f"{len(curves)} digitised trial(s) in grey")
            + f"; model: QLV {reading}; velocities: data/paper/velocities.csv")
    return fig
