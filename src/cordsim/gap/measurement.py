"""How a clean simulated curve becomes a measured trial: sampling, a timing offset, noise and
digitisation, as a benchmark's virtual data must be made to resemble real records.

A high-speed-video trajectory (the impact channel) is sampled at the camera's rate from a
trigger that is not exactly first contact (a timing offset), tracked with an error that is not
white (a tracker's error drifts over a few frames: an AR(1) process of correlation time
``correlation_s``), and often exported or digitised on a grid (a quantum of
``quantum_m``, e.g. a pixel's share or a digitiser's resolution); the noise's marginal standard
deviation is given per trial. With ``correlation_s = 0`` and ``quantum_m = 0`` this is the
white-noise model of the diagnosis' own assumptions; the benchmark sets them otherwise, so that
its data break those assumptions the way real data would.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import lfilter

from cordsim.analysis import until_return
from cordsim.gap.trials import IMPACT_SAMPLE_RATE_HZ


def _check(key: str, value: float, ok: bool, allowed: str) -> None:
    if not ok:
        raise ValueError(f"measurement.{key} = {value!r} is out of range; allowed: {allowed}")


@dataclass(frozen=True)
class Measurement:
    """The measurement model (module docstring); times in seconds, lengths in metres."""

    correlation_s: float = 0.0
    quantum_m: float = 0.0
    timing_offset_sd_s: float = 0.0
    sample_rate_Hz: float = IMPACT_SAMPLE_RATE_HZ

    def __post_init__(self) -> None:
        _check("correlation_s", self.correlation_s, 0.0 <= self.correlation_s < 0.01,
               "[0, 0.01) s")
        _check("quantum_m", self.quantum_m, 0.0 <= self.quantum_m < 1e-3, "[0, 1e-3) m")
        _check("timing_offset_sd_s", self.timing_offset_sd_s,
               0.0 <= self.timing_offset_sd_s < 0.002, "[0, 0.002) s")
        _check("sample_rate_Hz", self.sample_rate_Hz, 100.0 <= self.sample_rate_Hz <= 1e6,
               "[100, 1e6] Hz")


def correlated_noise(n: int, sd: float, phi: float, rng: np.random.Generator) -> np.ndarray:
    """A stationary AR(1) series e_k = phi e_(k-1) + w_k of marginal sd ``sd`` (e_0 drawn
    from the stationary law, so the first samples are as noisy as the rest); white noise
    (``phi = 0``) is ``n`` draws of N(0, sd^2)."""
    if phi == 0.0:
        return rng.normal(0.0, sd, n)
    w = rng.normal(0.0, sd * math.sqrt(1.0 - phi * phi), n)
    w[0] = rng.normal(0.0, sd)
    return lfilter([1.0], [1.0, -phi], w)


def noise(n: int, sd: float, m: Measurement, rng: np.random.Generator) -> np.ndarray:
    """``n`` samples of the measurement's noise (sd ``sd``) at its sampling rate."""
    phi = (math.exp(-1.0 / (m.sample_rate_Hz * m.correlation_s)) if m.correlation_s > 0.0
           else 0.0)
    return correlated_noise(n, sd, phi, rng)


def timing_offset(m: Measurement, rng: np.random.Generator) -> float:
    """A trial's trigger error (s)."""
    return float(rng.normal(0.0, m.timing_offset_sd_s)) if m.timing_offset_sd_s else 0.0


def sampled(x: np.ndarray, y: np.ndarray, tau: float, m: Measurement
            ) -> tuple[np.ndarray, np.ndarray]:
    """The clean trajectory (time from first contact ``x`` in s, displacement ``y``) at the
    sampling times of a trigger offset by ``tau``, up to the pellet's return."""
    t = np.arange(0.0, x[-1] - abs(tau), 1.0 / m.sample_rate_Hz)
    return until_return(t, np.interp(t - tau, x, y, left=0.0))


def measure_trajectory(x: np.ndarray, y: np.ndarray, tau: float, noise_sd: float,
                       m: Measurement, rng: np.random.Generator
                       ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`sampled`, with the measurement's noise (marginal sd ``noise_sd``) and
    digitisation."""
    t, d = sampled(x, y, tau, m)
    d = d + noise(d.size, noise_sd, m, rng)
    if m.quantum_m:
        d = m.quantum_m * np.round(d / m.quantum_m)
    return t, d


def peak(x: np.ndarray, y: np.ndarray, tau: float, m: Measurement) -> float:
    """The peak of the sampled trajectory up to the return (not of ``y``, which goes on with
    the rebound past it): what a noise level relative to the peak is relative to."""
    return float(np.max(np.abs(sampled(x, y, tau, m)[1])))


__all__ = ["Measurement", "correlated_noise", "measure_trajectory", "noise", "peak", "sampled",
           "timing_offset"]
