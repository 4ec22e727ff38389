"""The impact case against the experiment, and the impact stage's rows of the reproduction table.

For each pellet with digitised Persson (2009) trials (``data/experimental/impact``), the run of
the default QLV reading is compared the way the paper compares it:

* maximum deformation: ``|d_model - d_exp| / d_exp``, ``d_exp`` the mean over trials of each
  trial's maximum (the paper's 6.63 / 4.00 / 10.17%, mean 7%);
* CORA: the run's pellet trajectory rated against the average experimental curve (each trial
  split into phases and fitted, then averaged pointwise: :func:`cordsim.analysis.average_trials`)
  on that curve's time base from first contact, size and shape weighted 0.5 each
  (:attr:`cordsim.analysis.CoraRating.paper_rating`; the paper's 0.747-0.858, mean 0.815);
* unloading: ``(T_exp - T_model) / T_exp`` and ``T_exp - T_model``, ``T`` the unloading duration
  by the paper's phase split, ``T_exp`` the mean over trials (the paper's "shorter by 60%
  (5.2 ms) on average").

Without trials those rows are written empty with the reason. The model-only rows are the
compressions, area reductions and cord rate fractions of each run, and the element counts of the
impact mesh (a quarter model counts a quarter of the specimen: the rows give the full-model
equivalent, the note the quarter's own count).

:func:`reading_comparison` sets both QLV readings' runs against the paper's reported
compressions and area reductions (results/tables/qlv_reading.csv).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.analysis import average_trials, cora
from cordsim.data.experimental import NEEDS_IMPACT_TRIALS, experimental_trials
from cordsim.data.paper import reported_as_printed as printed
from cordsim.validation.reproduction import row
from cordsim.scenarios.impact_metrics import phases
from cordsim.scenarios.impact_settings import PAPER_PELLETS


#: reported quantity (data/paper/reported.csv) -> run attribute holding the project's value
REPORTED = {"transverse_compression": "max_transverse_compression",
            "cross_section_area_reduction": "max_area_reduction_cord",
            "cord_volume_fraction_above_77.22_per_s": "cord_fraction_above_rate_threshold"}


def reading_comparison(runs: Mapping[str, xr.Dataset], paper: Mapping[tuple[str, str], float]
                       ) -> list[dict[str, Any]]:
    """Both QLV readings on the reported compressions and area reductions: one row per reading,
    pellet and quantity (fractions), then per reading the mean |relative difference|.

    ``paper`` maps (quantity, case) -> reported value as a fraction (``cordsim.data.paper``)."""
    rows = []
    for run, ds in sorted(runs.items()):
        for quantity in ("transverse_compression", "cross_section_area_reduction"):
            ref = paper[(quantity, f"pellet_{ds.attrs['pellet']}")]
            value = float(ds.attrs[REPORTED[quantity]])
            rows.append({"reading": ds.attrs["reading"], "pellet": ds.attrs["pellet"],
                         "quantity": quantity, "paper": ref, "project": value,
                         "rel_diff": (value - ref) / ref})
    for reading in sorted({r["reading"] for r in rows}):
        diffs = [abs(r["rel_diff"]) for r in rows if r["reading"] == reading]
        rows.append({"reading": reading, "pellet": "all", "quantity": "mean_abs_rel_diff",
                     "paper": np.nan, "project": float(np.mean(diffs)), "rel_diff": np.nan})
    return rows


@dataclass(frozen=True)
class PelletComparison:
    """One pellet's run against the mean of its trials (lengths m, durations s)."""

    pellet: str
    n_trials: int
    max_deformation_model: float
    max_deformation_experiment: float
    cora: float
    cora_interval_s: float
    unloading_model: float
    unloading_experiment: float

    @property
    def max_deformation_rel_diff(self) -> float:
        """``|d_model - d_exp| / d_exp``."""
        return (abs(self.max_deformation_model - self.max_deformation_experiment)
                / self.max_deformation_experiment)

    @property
    def unloading_shortfall(self) -> float:
        """``(T_exp - T_model) / T_exp``: > 0 when the model unloads faster."""
        return (self.unloading_experiment - self.unloading_model) / self.unloading_experiment


def compare(ds: xr.Dataset, trials: Sequence[tuple[np.ndarray, np.ndarray]]) -> PelletComparison:
    """Compare one run with its pellet's (t, d) trials (SI, t = 0 at first contact)."""
    pellet = str(ds.attrs["pellet"])
    try:
        avg = average_trials(trials)
    except ValueError as err:
        raise ValueError(f"impact trials of pellet {pellet}: no phase split ({err})") from err
    t_model = ds.time_sampled.values
    t = avg.t[avg.t <= t_model[-1]]
    if t.size < 3:
        raise ValueError(f"impact: pellet {pellet}: the run's record ends at "
                         f"{1e3 * t_model[-1]:.3g} ms, before the trials' average starts")
    model = np.interp(t, t_model, ds.pellet_displacement_sampled.values)
    rating = cora(t, avg.mean[:t.size], model).paper_rating
    return PelletComparison(
        pellet=pellet, n_trials=len(trials),
        max_deformation_model=float(ds.attrs["max_deformation_m"]),
        max_deformation_experiment=float(np.mean([np.max(d) for _, d in trials])),
        cora=float(rating), cora_interval_s=float(t[-1] - t[0]),
        unloading_model=phases(ds).durations["unloading"],
        unloading_experiment=avg.durations_mean["unloading"])


def _model_rows(runs: Sequence[xr.Dataset]) -> list[dict[str, Any]]:
    rows, fractions = [], []
    for ds in runs:
        case = f"pellet_{ds.attrs['pellet']}"
        note = f"{ds.attrs['mesh_name']}, QLV {ds.attrs['reading']}"
        for quantity, attr in REPORTED.items():
            rows.append(row(quantity, case, printed(quantity, case, "%"),
                            100 * float(ds.attrs[attr]), "%", note))
        fractions.append(float(ds.attrs["cord_fraction_above_rate_threshold"]))
    if len(fractions) == len(PAPER_PELLETS):
        quantity = "cord_volume_fraction_above_77.22_per_s"
        rows.append(row(quantity, "mean", printed(quantity, "mean", "%"),
                        100 * float(np.mean(fractions)), "%", "mean of pellets I-III"))
    return rows


def _mesh_rows(quality: pd.Series, share: float) -> list[dict[str, Any]]:
    """Element counts of the impact mesh (its quality-table row), full-model equivalent;
    ``share``: the part of the specimen the mesh holds (0.25: quarter)."""
    name = str(quality["mesh"])
    where = name + ("" if "_h0.8_" in name else ", not the paper's 0.8 mm")
    rows = []
    for part in ("cord", "pia"):
        quantity, n = f"element_count_{part}", quality.get(f"n_{part}")
        paper = printed(quantity, "impact_0.8_mm", "count")
        if n is None or pd.isna(n):
            rows.append(row(quantity, "impact_0.8_mm", paper, math.nan, "count",
                            f"{where}: no {part} part"))
        else:
            rows.append(row(quantity, "impact_0.8_mm", paper, int(n) / share, "count",
                            f"{where}: {int(n)} elements in the modelled {share:g} of the "
                            f"specimen, x {1 / share:g}; the paper's is a full model"))
    return rows


def _deformation_row(ds: xr.Dataset, c: PelletComparison | None, any_trials: bool
                     ) -> dict[str, Any]:
    pellet = str(ds.attrs["pellet"])
    case = f"pellet_{pellet}"
    paper = printed("max_deformation_rel_diff", case, "%")
    if c is None:
        why = f"no digitised trials of pellet {pellet}" if any_trials else NEEDS_IMPACT_TRIALS
        return row("max_deformation_rel_diff", case, paper, math.nan, "%", why)
    sign = "above" if c.max_deformation_model > c.max_deformation_experiment else "below"
    return row("max_deformation_rel_diff", case, paper, 100 * c.max_deformation_rel_diff, "%",
               f"model {1e3 * c.max_deformation_model:.3f} mm, {sign} the mean of {c.n_trials} "
               f"trial(s), {1e3 * c.max_deformation_experiment:.3f} mm")


def _summary_rows(done: Sequence[PelletComparison], missing: Sequence[str]
                  ) -> list[dict[str, Any]]:
    """Over the pellets with trials: the mean and largest deformation difference, the CORA
    range and mean, the mean unloading shortfall (% and ms); empty, with why, without trials."""
    over = (f"over pellets {', '.join(c.pellet for c in done)}"
            + (f" (no trials of {', '.join(missing)})" if missing else ""))
    diff = [100 * c.max_deformation_rel_diff for c in done]
    ratings = [c.cora for c in done]
    cora_note = ("CORA 0.5 size + 0.5 shape against the average experimental curve (fitted "
                 "phases), from first contact")
    specs = [
        ("max_deformation_rel_diff", "mean", "%", np.mean, diff, f"mean {over}"),
        ("max_deformation_rel_diff_bound", "all_pellets", "%", np.max, diff,
         f"largest {over}; the paper's 7% is its mean, its largest 10.17%"),
        ("cora_rating_min", "all_pellets", "1", np.min, ratings, f"lowest {over}; {cora_note}"),
        ("cora_rating_max", "all_pellets", "1", np.max, ratings, f"highest {over}; {cora_note}"),
        ("cora_rating_mean", "all_pellets", "1", np.mean, ratings, f"mean {over}; {cora_note}"),
        ("unloading_duration_shortfall", "mean", "%", np.mean,
         [100 * c.unloading_shortfall for c in done],
         f"mean {over} of (T_exp - T_model) / T_exp, T: the unloading duration by the paper's "
         "phase split"),
        ("unloading_duration_shortfall", "mean", "ms", np.mean,
         [1e3 * (c.unloading_experiment - c.unloading_model) for c in done],
         f"mean {over} of T_exp - T_model"),
    ]
    return [row(quantity, case, printed(quantity, case, unit),
                float(stat(values)) if done else math.nan, unit,
                note if done else NEEDS_IMPACT_TRIALS)
            for quantity, case, unit, stat, values, note in specs]


def reproduction_rows(runs: Mapping[str, xr.Dataset], curves: Sequence[pd.DataFrame],
                      mesh_quality: pd.Series) -> list[dict[str, Any]]:
    """This case's rows of results/tables/reproduction.csv from the default-reading runs (one
    per pellet), the digitised trials (``read_curve(.., "impact")`` frames; may be none) and
    the impact mesh's row of the mesh quality table."""
    ordered = sorted(runs.values(), key=lambda d: d.attrs["pellet"])
    trials = experimental_trials(curves)
    done = {str(ds.attrs["pellet"]): compare(ds, trials[str(ds.attrs["pellet"])])
            for ds in ordered if str(ds.attrs["pellet"]) in trials}
    missing = [str(ds.attrs["pellet"]) for ds in ordered if str(ds.attrs["pellet"]) not in done]
    share = float(ordered[0].attrs["model_fraction"])
    return (_model_rows(ordered) + _mesh_rows(mesh_quality, share)
            + [_deformation_row(ds, done.get(str(ds.attrs["pellet"])), bool(trials))
               for ds in ordered]
            + _summary_rows(list(done.values()), missing))
