"""What the impact and study figures share: phase colours, notes, titles and the model stamp.

A figure drawn from runs that are not the paper's model (the smoke configuration's coarse, short
specimen, or any other mesh) is stamped in red above its title, so a PNG taken out of the report
still says what it is. The paper's model is recognised by its size: the whole specimen's element
count (``n_elements / model_fraction``) within :data:`PAPER_MODEL_TOLERANCE` of the paper's
37,100 cord + 9,100 pia elements (our 0.8 mm O-grid: 47,872, +3.6%; without the pia 39,424,
-14.7%; the smoke model: 1,120).
"""

from __future__ import annotations

from collections.abc import Iterable

import matplotlib.pyplot as plt
import xarray as xr

from cordsim.data.paper import reported_value

PHASE_COLORS = {"loading": "tab:blue", "rebound": "tab:orange", "unloading": "tab:green"}
NO_DATA_NOTE = "no experimental curves are bundled (data/experimental/impact/ is empty)"
#: relative difference from the paper's element count within which a run is the paper's model
PAPER_MODEL_TOLERANCE = 0.2


def paper_element_count() -> float:
    """Elements of the paper's whole impact specimen (Methods: 37,100 cord + 9,100 pia)."""
    return sum(reported_value(f"element_count_{part}", "impact_0.8_mm") for part in ("cord", "pia"))


def model_stamp(runs: Iterable[xr.Dataset]) -> str:
    """'' when every run is the paper's model, else a line naming the other runs' meshes (two,
    then how many more), their whole-specimen element counts and run lengths."""
    paper = paper_element_count()
    meshes, counts, ends = set(), [], set()
    for ds in runs:
        whole = ds.attrs["n_elements"] / ds.attrs.get("model_fraction", 1.0)
        if abs(whole - paper) > PAPER_MODEL_TOLERANCE * paper:
            meshes.add(ds.attrs["mesh_name"])
            counts.append(whole)
            if "setting_end_time" in ds.attrs:
                ends.add(f"{1e3 * ds.attrs['setting_end_time']:g}")
    if not meshes:
        return ""
    names = sorted(meshes)
    more = f" +{len(names) - 2} more" if len(names) > 2 else ""
    low, high = f"{min(counts):,.0f}", f"{max(counts):,.0f}"
    size = low if low == high else f"{low}-{high}"
    run = f", run to {' / '.join(sorted(ends))} ms" if ends else ""
    return (f"NOT THE PAPER'S MODEL: {', '.join(names[:2])}{more} ({size} elements){run} "
            f"(paper: {paper:,.0f} elements of 0.8 mm)")


def stamp(fig: plt.Figure, runs: Iterable[xr.Dataset], y: float = 1.0) -> None:
    """The :func:`model_stamp` of ``runs`` in red at height ``y`` (figure fraction), if any;
    call after ``tight_layout`` (saving with a tight box keeps it)."""
    text = model_stamp(runs)
    if text:
        fig.text(0.5, y, text, ha="center", va="bottom", fontsize=8, color="tab:red",
                 weight="bold")


def title(fig: plt.Figure, text: str, runs: Iterable[xr.Dataset]) -> None:
    """``text`` (``Fig. N: ...``) as the figure's title above the axes, with the
    :func:`model_stamp` of ``runs`` above it; call after ``tight_layout``."""
    fig.suptitle(text, y=1.0, va="bottom", fontsize=10)
    stamp(fig, runs, y=1.06)


def unique_legend(ax: plt.Axes, **kwargs) -> None:
    """A legend with each label once (bars drawn per group repeat theirs)."""
    handles, labels = ax.get_legend_handles_labels()
    by_label = dict(zip(labels, handles))
    ax.legend(by_label.values(), by_label.keys(), **kwargs)


def footer(fig: plt.Figure, text: str) -> None:
    """A note under the axes (call after ``tight_layout``; saving with a tight box keeps it)."""
    fig.text(0.5, 0.0, text, ha="center", va="top", fontsize=8, wrap=True)


def data_note(n_curves: int) -> str:
    """What the experimental side of a figure rests on: the digitised trials, or none."""
    return f"{n_curves} digitised trial(s)" if n_curves else NO_DATA_NOTE
