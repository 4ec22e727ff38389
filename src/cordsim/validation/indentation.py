"""The indentation case against the experiment, and the indentation stage's rows of the
reproduction table (:func:`reproduction_rows`): the pia's share of the study mesh, and the
largest compression up to which the model force stays within the digitised Fradet (2016) mean
+- SD at every rate (:func:`within_sd_limit`); without curves for every rate those rows are
written empty with the reason."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr

from cordsim.validation.reproduction import row


def within_sd_limit(ds: xr.Dataset, curve: pd.DataFrame) -> float:
    """Largest experimental compression up to which the model force stays within the curve's
    mean +- SD (the paper's 'within one standard deviation ... up to 60%')."""
    c = curve["transverse_compression"].to_numpy()
    c = c[c <= ds["compression"].values[-1]]
    model = np.interp(c, ds["compression"].values, ds["indenter_force"].values)
    mean, sd = curve["force"].to_numpy()[:c.size], curve["force_sd"].to_numpy()[:c.size]
    outside = np.flatnonzero(np.abs(model - mean) > sd)
    return float(c[-1] if outside.size == 0 else c[max(outside[0] - 1, 0)])


def reproduction_rows(runs: Mapping[float, xr.Dataset], curves: Sequence[pd.DataFrame],
                      paper: Mapping[str, float]) -> list[dict]:
    """Rows of results/tables/reproduction.csv this case fills. ``runs``: rate -> dataset of the
    default reading on the study mesh; ``paper``: reported value (%) per quantity."""
    ds = next(iter(runs.values()))
    pia = ds["element_part"].values == list(ds["part"].values).index("pia")
    volume = ds["element_volume"].values
    rows = [row("pia_area_fraction", "indentation_0.13_mm", paper["pia_area_fraction"],
                100.0 * volume[pia].sum() / volume.sum(), "%",
                "pia share of the study mesh's volume (= of its cross-section: prismatic mesh)")]
    with_sd = {float(c["compression_rate"].iloc[0]): c for c in curves if "force_sd" in c}
    limits = [within_sd_limit(runs[r], with_sd[r]) for r in sorted(runs) if r in with_sd]
    have_all = len(limits) == len(runs)
    project = 100.0 * min(limits) if have_all else math.nan
    note = ("lowest over the rates of the largest compression with the model inside mean +- SD"
            if have_all else "needs digitised Fradet 2016 mean +- SD curves for every rate in "
            "data/experimental/indentation/ (none are bundled)")
    for quantity in ("indentation_within_one_sd_limit_compression",
                     "indentation_agreement_limit_compression",
                     "indentation_divergence_onset_compression"):
        rows.append(row(quantity, "all_rates", paper[quantity], project, "%", note))
    return rows
