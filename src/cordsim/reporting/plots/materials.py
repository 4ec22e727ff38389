"""Figs 4-5: the material models in uniaxial single-element tests against the fitted data.

Fig. 4: cord in unconfined compression at the four rates (Table 1 model in both QLV readings,
our fit, and the data); Fig. 5: pia in tension at 0.05 /s. Compression is plotted as positive
strain and stress, as in the paper. When the data are virtual (generated from Table 1 with noise,
because no experimental curves ship) the title says so, and the markers are labelled virtual.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from cordsim.fitting.fit import Curve  # noqa: E402

VIRTUAL_NOTE = "VIRTUAL data: generated from Table 1 + noise, not experimental"


def _data_label(curves: Sequence[Curve]) -> str:
    return "virtual data" if all(c.source == "virtual" for c in curves) else "experimental data"


def _title(base: str, curves: Sequence[Curve]) -> str:
    virtual = all(c.source == "virtual" for c in curves)
    return f"{base}\n{VIRTUAL_NOTE}" if virtual else f"{base}\ndata: " + ", ".join(
        sorted({c.source for c in curves}))


def fig4(curves: Sequence[Curve], table1: Mapping[str, xr.Dataset], default_reading: str,
         fitted: xr.Dataset, r2: Mapping[float, float]) -> plt.Figure:
    """Cord: ``table1`` maps QLV reading -> rate sweep of the Table 1 model; ``fitted`` is the
    rate sweep of our fit; ``r2`` maps rate -> R^2 of the fit on that curve."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, len(curves)))
    for i, (color, curve) in enumerate(zip(colors, sorted(curves, key=lambda c: c.strain_rate))):
        rate = curve.strain_rate
        ax.plot(-curve.strain, -curve.stress / 1e3, "o", ms=3, color=color, mfc="none",
                label=f"{_data_label([curve])} {rate:g} /s")
        for reading, ds in table1.items():
            if rate in ds["strain_rate"].values:
                sel = ds.sel(strain_rate=rate)
                style = "-" if reading == default_reading else "--"
                ax.plot(-sel["engineering_strain"], -sel["nominal_stress"] / 1e3, style,
                        color=color, lw=1.2 if style == "-" else 0.8,
                        label=f"Table 1, {reading}" if i == 0 else None)
        if rate in fitted["strain_rate"].values:
            sel = fitted.sel(strain_rate=rate)
            ax.plot(-sel["engineering_strain"], -sel["nominal_stress"] / 1e3, ":", color=color,
                    lw=2.0, label=f"fit, R$^2$ = {r2[rate]:.3f}")
    ax.set_xlabel("compressive engineering strain (-)")
    ax.set_ylabel("compressive nominal stress (kPa)")
    ax.set_title(_title("Fig. 4: cord, unconfined compression (single element)", curves),
                 fontsize=9)
    ax.legend(fontsize=6, ncol=2)
    ax.grid(alpha=0.3)
    return fig


def fig5(curves: Sequence[Curve], table1: xr.Dataset, fitted: xr.Dataset,
         r2: Sequence[float]) -> plt.Figure:
    """Pia: data, Table 1 one-term Ogden and our fit (``r2`` per curve), nominal stress vs
    engineering strain."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for i, curve in enumerate(curves):
        ax.plot(curve.strain, curve.stress / 1e3, "o", ms=3, mfc="none", color=f"C{i + 2}",
                label=f"{_data_label([curve])} {curve.strain_rate:g} /s, fit R$^2$ = {r2[i]:.3f}")
    ax.plot(table1["engineering_strain"].squeeze(), table1["nominal_stress"].squeeze() / 1e3,
            "-", color="C0", label="Table 1 Ogden")
    ax.plot(fitted["engineering_strain"].squeeze(), fitted["nominal_stress"].squeeze() / 1e3,
            ":", lw=2.0, color="C3", label="fit")
    ax.set_xlabel("engineering strain (-)")
    ax.set_ylabel("nominal stress (kPa)")
    ax.set_title(_title("Fig. 5: pia mater, uniaxial tension (single element)", curves),
                 fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return fig
