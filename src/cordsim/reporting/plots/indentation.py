"""Fig. 6: indenter force vs transverse compression at the three nominal rates.

One colour per rate, solid for the default QLV reading and dashed for the other, so the reading
question (docs/design.md) can be judged by eye. Experimental mean +- SD corridors are drawn
only from digitised curves in ``data/experimental/indentation/`` (never generated data); when there
are none the figure says so. A vertical line marks the compression above which the paper reports
the model stiffer than the experiment (60%: damage and pia tearing, not modelled).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

NO_DATA_NOTE = "no experimental curves are bundled (data/experimental/indentation/ is empty)"


def fig6(runs: Mapping[tuple[float, str], xr.Dataset], default_reading: str,
         curves: Sequence[pd.DataFrame], divergence_compression: float) -> plt.Figure:
    """``runs``: (rate /s, reading) -> indentation dataset; ``curves``: validated experimental
    frames (``cordsim.data.experimental.read_curve``, kind ``indentation``), possibly none."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    rates = sorted({rate for rate, _ in runs})
    colors = dict(zip(rates, plt.get_cmap("viridis")(np.linspace(0.0, 0.8, len(rates)))))
    for (rate, reading), ds in sorted(runs.items()):
        default = reading == default_reading
        ax.plot(100 * ds["compression"], ds["indenter_force"], "-" if default else "--",
                color=colors[rate], lw=1.4 if default else 0.9,
                label=f"model {rate:g} /s, {reading}")
    for df in curves:
        rate = float(df["compression_rate"].iloc[0])
        color = colors.get(rate, "0.4")
        c, f = 100 * df["transverse_compression"], df["force"]
        ax.plot(c, f, ":", color=color, lw=1.6, label=f"experiment {rate:g} /s (mean)")
        if "force_sd" in df:
            ax.fill_between(c, f - df["force_sd"], f + df["force_sd"], color=color, alpha=0.15,
                            label=f"experiment {rate:g} /s (+- SD)")
    ax.axvline(100 * divergence_compression, color="0.3", lw=0.8, ls="-.")
    ax.text(100 * divergence_compression, 0.98, "paper: model stiffer than\nexperiment above this ",
            transform=ax.get_xaxis_transform(), fontsize=6, va="top", ha="right")
    ax.set_xlabel("transverse compression after preload (%)")
    ax.set_ylabel("indenter force, whole specimen (N)")
    title = "Fig. 6: transverse indentation, porcine cord-pia (Fradet et al. 2016)"
    ax.set_title(title + ("" if curves else "\n" + NO_DATA_NOTE), fontsize=9)
    reach = max(float(ds["compression"].max()) for ds in runs.values())
    ax.set_xlim(0.0, max(75.0, 100 * reach))
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=6, ncol=2)
    ax.grid(alpha=0.3)
    return fig
