"""Virtual experiments for the material fits: Table 1 curves with noise, labelled virtual.

The Jannesar 2018 and Jin 2006 curves are not public. Without digitised files the workflow shows
that the fit works by parameter recovery: it generates curves from a known material (Table 1) with
a fixed-seed noise model, fits them, and compares the fit with the truth. The curves are written in
the experimental CSV schema (so they pass the same reader and validation) with ``source =
virtual`` on every row; they are never called experimental.

Noise: multiplicative Gaussian, ``stress * (1 + noise_fraction * N(0, 1))``, which keeps the
sign the schema requires and scales with the stress like specimen-to-specimen scatter does.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from cordsim.fitting.fit import Curve, ResponseFn, model_stress


def virtual_curve(response: ResponseFn, spec: Mapping[str, Any], strain_rate_per_s: float,
                  final_strain: float, n_points: int, noise_fraction: float,
                  rng: np.random.Generator, n_steps: int) -> pd.DataFrame:
    """One virtual curve in the experimental schema's columns (strain from ``final_strain /
    n_points`` to ``final_strain``; stress in kPa; ``source`` = ``virtual``)."""
    if n_points < 2:
        raise ValueError(f"n_points {n_points} must be >= 2")
    if not 0.0 <= noise_fraction < 0.5:
        raise ValueError(f"noise_fraction {noise_fraction} is outside the allowed range [0, 0.5)")
    strain = np.linspace(final_strain / n_points, final_strain, n_points)
    template = Curve(strain_rate_per_s, strain, np.zeros_like(strain), "virtual")
    clean = model_stress(response, spec, template, n_steps)
    noisy = clean * (1.0 + noise_fraction * rng.standard_normal(n_points))
    return pd.DataFrame({
        "strain_rate_per_s": strain_rate_per_s,
        "engineering_strain": strain,
        "nominal_stress_kPa": noisy / 1e3,
        "source": "virtual",
    })


def virtual_curves(response: ResponseFn, spec: Mapping[str, Any],
                   rates_per_s: Sequence[float], final_strain: float, n_points: int,
                   noise_fraction: float, seed: int, n_steps: int) -> dict[float, pd.DataFrame]:
    """Virtual curves at each rate from one seeded generator (reproducible bit for bit)."""
    rng = np.random.default_rng(seed)
    return {float(rate): virtual_curve(response, spec, rate, final_strain, n_points,
                                       noise_fraction, rng, n_steps)
            for rate in rates_per_s}
