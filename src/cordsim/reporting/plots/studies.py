"""Figs 3, 10 and 11: the trajectory average, the pia study and the velocity study.

* Fig. 3 (pellet I, as in the paper): pellet trajectories split into loading / rebound /
  unloading (lines, cubic, lines) and the pointwise average of the fitted trials by the paper's
  method (:func:`cordsim.analysis.average_trials`), drawn over the phases it is shaded with: from
  first contact to the mean end of the unloading. The trials are the digitised files of
  ``data/experimental/impact/`` when present; otherwise the model's runs at the paper's min /
  average / max pellet velocities, drawn as VIRTUAL trials (generated, not measured);
* Fig. 10: maximum transverse compression against pia thickness (the linear elastic pia marked),
  maximum deformation per pia variant, and the pia strain distribution in the impact zone;
* Fig. 11: pellet trajectories at the min / average / max velocities of the paper's table.

Every function takes ``runs`` (run name -> dataset), ``members`` (pellet -> [(variant, run)]),
``pia`` (run -> its pia model and thickness, :attr:`cordsim.studies.impact.StudyPlan.pia`), the
digitised ``curves`` (``read_curve(.., "impact")`` frames) and the QLV ``reading`` of the runs.
Runs that are not the paper's model are stamped (:func:`cordsim.reporting.plots.common.title`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from cordsim.analysis import TrialAverage, average_trials  # noqa: E402
from cordsim.data.experimental import experimental_trials  # noqa: E402
from cordsim.reporting.plots.common import (PHASE_COLORS, data_note, footer, title,  # noqa: E402
                                            unique_legend)
from cordsim.studies.impact import run_trial  # noqa: E402

Members = Mapping[str, Sequence[Sequence[str]]]
VIRTUAL_NOTE = ("VIRTUAL trials: model runs at the paper's min / average / max pellet velocities "
                "(generated, not measured); no digitised trials in data/experimental/impact/")
#: the pellet of the paper's Fig. 3
FIG3_PELLET = "I"
PIA_MODELS = {"none": "no pia", "ogden": "Ogden pia", "linear_elastic": "linear elastic pia"}


def _panels(n: int, height: float = 3.8) -> tuple[plt.Figure, np.ndarray]:
    fig, axes = plt.subplots(1, n, figsize=(4.4 * n, height), squeeze=False)
    return fig, axes[0]


def phase_average(avg: TrialAverage) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, mean, std) of the fitted trials from first contact to the mean end of their
    unloading (the end of the phases' mean durations), on the average's time step: a trial
    whose unloading ends sooner stays at its contact displacement after its end."""
    step = avg.t[1] - avg.t[0]
    t = np.arange(0.0, sum(avg.durations_mean.values()) + 0.5 * step, step)
    fitted = np.vstack([np.where(t <= s.t_end, s.evaluate(t), s.loading(s.t_start))
                        for s in avg.splits])
    return t, fitted.mean(axis=0), fitted.std(axis=0, ddof=1 if len(avg.splits) > 1 else 0)


def fig3(runs: Mapping[str, xr.Dataset], members: Members, pia: Mapping[str, Mapping],
         curves: Sequence[pd.DataFrame], reading: str) -> plt.Figure:
    """The trials of pellet I (the first pellet when I has none), their phases and their
    average over the phases (see the module doc)."""
    measured = experimental_trials(curves)
    pellet = FIG3_PELLET if FIG3_PELLET in members else sorted(members)[0]
    pairs = members[pellet]
    virtual = pellet not in measured
    trials = [run_trial(runs[run]) for _, run in pairs] if virtual else measured[pellet]
    labels = ([f"virtual: {variant} velocity, {runs[run].attrs['pellet_velocity']:.2f} m/s"
               for variant, run in pairs] if virtual
              else [f"trial {k} (mm)" for k in range(1, len(trials) + 1)])
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for (t, d), label in zip(trials, labels):
        ax.plot(1e3 * t, 1e3 * d, lw=0.8, alpha=0.6, label=label)
    try:
        avg = average_trials(trials)
    except ValueError as err:
        ax.text(0.5, 0.5, f"no phase split:\n{err}", transform=ax.transAxes, ha="center",
                va="center", fontsize=6, wrap=True)
    else:
        ends = np.cumsum([0.0, *avg.durations_mean.values()])
        for k, ((name, color), lo, hi) in enumerate(zip(PHASE_COLORS.items(), ends[:-1],
                                                         ends[1:]), start=1):
            ax.axvspan(1e3 * lo, 1e3 * hi, color=color, alpha=0.12,
                       label=f"{k}) {name} {1e3 * (hi - lo):.2f} ms")
        t, mean, std = phase_average(avg)
        ax.plot(1e3 * t, 1e3 * mean, "k-", lw=2.0, label="average of the fitted trials (mm)")
        ax.fill_between(1e3 * t, 1e3 * (mean - std), 1e3 * (mean + std), color="k", alpha=0.1,
                        lw=0, label="average +- SD (mm)")
        ax.set_xlim(0.0, 1.03e3 * max(ends[-1], max(t[-1] for t, _ in trials)))
    ax.set_title(f"Pellet {pellet}" + (" (VIRTUAL trials)" if virtual else ""), fontsize=9)
    ax.set_xlabel("time from first contact (ms)")
    ax.set_ylabel("pellet displacement (mm)")
    ax.axhline(0.0, color="0.7", lw=0.5)
    ax.legend(fontsize=6)
    fig.tight_layout()
    title(fig, f"Fig. 3: pellet {pellet} trajectories in three phases and their average",
          [runs[run] for _, run in pairs])
    footer(fig, (VIRTUAL_NOTE if virtual else data_note(len(curves)))
           + f"; model: QLV {reading}; phases: loading and unloading linear, rebound cubic")
    return fig


def pia_label(model: Mapping) -> str:
    """A pia variant with its unit: ``no pia``, ``Ogden pia 0.13 mm``."""
    name = PIA_MODELS.get(model["model"], f"{model['model'].replace('_', ' ')} pia")
    return name if model["thickness_mm"] == 0 else f"{name} {model['thickness_mm']:g} mm"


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
    ax_a.set_title("(a) compression vs pia thickness", fontsize=9)
    ax_a.legend(fontsize=6)
    variants = list(dict.fromkeys(df["variant"]))
    pellets = sorted(df["pellet"].unique())
    width = 0.8 / len(variants)
    for k, variant in enumerate(variants):
        sub = df[df["variant"] == variant].set_index("pellet").reindex(pellets)
        ax_b.bar(np.arange(len(pellets)) + (k - (len(variants) - 1) / 2) * width,
                 1e3 * sub["deformation"], width,
                 label=pia_label(pia[sub["run"].dropna().iloc[0]]))
    measured = experimental_trials(curves)
    for i, pellet in enumerate(pellets):
        if pellet in measured:
            mean = np.mean([d.max() for _, d in measured[pellet]])
            ax_b.hlines(1e3 * mean, i - 0.45, i + 0.45, colors="k",
                        label="experimental mean (mm)" if i == 0 else None)
    ax_b.set_xticks(np.arange(len(pellets)), [f"Pellet {p}" for p in pellets])
    ax_b.set_ylabel("max pellet displacement (mm)")
    ax_b.set_title("(b) maximum deformation per pia variant", fontsize=9)
    top = ax_b.get_ylim()[1]
    ax_b.set_ylim(0.0, 1.6 * top)  # headroom: the legend sits above the bars, not on them
    ax_b.legend(fontsize=6, title="model, pia variant", title_fontsize=6, loc="upper center",
                ncol=2)
    first = pellets[0]
    for variant, run in members[first]:
        ds = runs[run]
        if "pia_strain_fraction" in ds:
            ax_c.plot(100 * ds.strain_threshold, 100 * ds.pia_strain_fraction,
                      label=pia_label(pia[run]))
    for s in (20, 28, 48):
        ax_c.axvline(s, color="0.5", ls=":", lw=0.8)
    ax_c.set_xlabel("max principal strain over the contact, threshold (%)")
    ax_c.set_title(f"(c) pellet {first}: pia strain in the impact zone", fontsize=9)
    ax_c.set_ylabel("pia volume with strain >= threshold (%)")
    ax_c.legend(fontsize=6)
    fig.tight_layout()
    title(fig, "Fig. 10: the pia mater study (thickness and linear elastic pia)",
          [runs[run] for run in df["run"]])
    footer(fig, data_note(len(curves))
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
            ax.plot(1e3 * t, 1e3 * d, color="0.6", lw=0.8, label="trial (mm)")
        for variant, run in pairs:
            t, d = run_trial(runs[run])
            ax.plot(1e3 * t, 1e3 * d,
                    label=f"{variant}: {runs[run].attrs['pellet_velocity']:.2f} m/s")
        ax.set_title(f"Pellet {pellet}", fontsize=9)
        ax.set_xlabel("time from first contact (ms)")
        ax.set_ylabel("pellet displacement (mm)")
        unique_legend(ax, fontsize=7, title="model, impact velocity", title_fontsize=7)
    fig.tight_layout()
    title(fig, "Fig. 11: velocity sensitivity of the pellet trajectories",
          [runs[run] for pairs in members.values() for _, run in pairs])
    footer(fig, (data_note(len(curves)) + (" in grey" if curves else ""))
           + f"; model: QLV {reading}; velocities: data/paper/velocities.csv")
    return fig
