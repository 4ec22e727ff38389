"""What an indentation run's dataset (:mod:`cordsim.scenarios.indentation`) is read for: the
indenter force at given compressions, averaged over :data:`FORCE_WINDOW` (:func:`force_at`, the
window the preload trigger averages over too), the contact instability of a force curve
(:func:`excess_variation`) and how far the run is from quasi-static (:func:`inertia_summary`)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import xarray as xr

from cordsim.scenarios.indentation_settings import check

#: compression window of the force comparisons (:func:`force_at`): ~8 output rows at the default
#: output step (each already a mean over its step), narrow against the 10% study steps
FORCE_WINDOW = 0.02


def force_at(ds: xr.Dataset, compressions: Sequence[float], window: float = FORCE_WINDOW
             ) -> np.ndarray:
    """Indenter force (N, whole specimen) at the given compressions: the mean over a window of
    ``window`` compression centred on each, so the per-cycle chatter of the contact force (a
    node leaving and re-entering contact) does not decide a comparison; exact for a linear
    force. A window that does not fit inside the run raises, naming the compression."""
    c, force = ds["compression"].values, ds["indenter_force"].values
    half = 0.5 * window
    out = []
    for value in compressions:
        check("compressions", value, c[0] <= value - half and value + half <= c[-1],
              f"[{c[0] + half:.3g}, {c[-1] - half:.3g}] (the run +- half the window)")
        grid = np.linspace(value - half, value + half, 41)
        out.append(np.interp(grid, c, force).mean())
    return np.array(out)


def excess_variation(ds: xr.Dataset, lo: float, hi: float) -> float:
    """Total variation of the force over compressions [lo, hi] divided by its net rise, minus 1.

    Zero for a force that rises monotonically; each contact jump (a node slipping past the
    indenter's edge, a node chattering on and off the face) adds twice its size. The measure of
    'contact instability' in the mesh study."""
    c, force = ds["compression"].values, ds["indenter_force"].values
    sel = (c >= lo) & (c <= hi)
    check("compressions", (lo, hi), sel.sum() >= 3, "a range with at least 3 output rows")
    f = force[sel]
    rise = f[-1] - f[0]
    return float(np.abs(np.diff(f)).sum() / rise - 1.0) if rise > 0 else math.inf


def inertia_summary(ds: xr.Dataset, compression_min: float = 0.05) -> dict[str, float]:
    """Largest kinetic/internal ratio and |indenter - support| / indenter force above
    ``compression_min`` (the first rows after the preload trigger still carry its transient)."""
    sel = ds["compression"].values >= compression_min
    fi, fs = ds["indenter_force"].values[sel], ds["support_force"].values[sel]
    return {"max_kinetic_internal_ratio": float(ds["kinetic_internal_ratio"].values[sel].max()),
            "max_force_imbalance": float(np.max(np.abs(fi - fs)
                                                / np.maximum(fi, 1e-3 * fi.max())))}
