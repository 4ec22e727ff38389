"""Experimental trials for the diagnosis, in the ``data/experimental/`` schema, and their phases.

An experiment directory holds ``impact/*.csv`` (one pellet trial per file: ``pellet, trial, time_ms,
displacement_mm[, source]``) and ``indentation/*.csv`` (one rate per file: ``compression_rate_per_s,
transverse_compression, force_N[, force_sd_N, source]``), each read and validated by
:func:`cordsim.data.experimental.read_curve` (the repository's schema; errors name file, column, row
and value). Nothing else in the directory is read. :func:`phase_masks` splits a trial into the
phases the gap is reported by: the impact's loading / rebound / unloading (the paper's method,
:func:`cordsim.analysis.split_phases`, on the trial itself) and the indentation below / above a
compression.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from cordsim.analysis import split_phases
from cordsim.data.experimental import read_curve
from cordsim.gap.library import Case
from cordsim.io import listed, write_csv

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Trial:
    """One curve: its case, trial id, abscissa (s or compression), ordinate (m or N), source,
    and an impact trial's measured velocity (m/s) when its file gives one."""

    case: Case
    trial: str
    x: np.ndarray
    y: np.ndarray
    source: str
    velocity: float | None = None

    @property
    def name(self) -> str:
        return f"{self.case.key}#{self.trial}"


#: the experiment's sampling rate (Persson 2009: 4,500 Hz); a denser impact trace is resampled
#: to it, since the fits interpolate every sample and a digitiser's export adds nothing above it
IMPACT_SAMPLE_RATE_HZ = 4500.0


def resampled(path: Path, t: np.ndarray, d: np.ndarray, rate: float = IMPACT_SAMPLE_RATE_HZ
              ) -> tuple[np.ndarray, np.ndarray]:
    """``(t, d)`` on a ``rate`` grid from its first time when the trace is over twice as dense
    (a warning names the file and both row counts); as given otherwise."""
    if len(t) < 2 or (t[-1] - t[0]) * rate * 2 >= len(t):
        return t, d
    grid = t[0] + np.arange(int((t[-1] - t[0]) * rate) + 1) / rate
    log.warning("%s: %d rows at %.3g Hz resampled to %d at the experiment's %g Hz", path, len(t),
                (len(t) - 1) / (t[-1] - t[0]), len(grid), rate)
    return grid, np.interp(grid, t, d)


def read_experiment(root: str | Path) -> list[Trial]:
    """Every trial in ``root/impact`` and ``root/indentation`` (sorted by file name; hidden
    files, such as a killed write's temporary, skipped; an impact trace denser than twice the
    experiment's rate :func:`resampled`); a directory without either raises, naming it."""
    root = Path(root)
    out = []
    for path in listed(root / "impact", "*.csv"):
        df = read_curve(path, "impact")
        t, d = resampled(path, df.time.to_numpy(float), df.displacement.to_numpy(float))
        out.append(Trial(Case("impact", str(df.pellet.iloc[0])), str(int(df.trial.iloc[0])),
                         t, d, str(df.source.iloc[0]),
                         float(df.velocity.iloc[0]) if "velocity" in df else None))
    for path in listed(root / "indentation", "*.csv"):
        df = read_curve(path, "indentation")
        out.append(Trial(Case("indentation", f"{float(df.compression_rate.iloc[0]):g}"),
                         path.stem, df.transverse_compression.to_numpy(float),
                         df.force.to_numpy(float), str(df.source.iloc[0])))
    if not out:
        raise ValueError(f"experiment directory {str(root)!r}: no impact/*.csv or "
                         "indentation/*.csv files (data/experimental/README.md: the schema)")
    return out


def write_impact_trial(path: str | Path, pellet: str, trial: int, t: np.ndarray,
                       d: np.ndarray, source: str = "virtual", velocity: float | None = None
                       ) -> None:
    """One impact trial file (times s, displacements m, written in ms and mm; the measured
    impact velocity, m/s, when given)."""
    df = pd.DataFrame({"pellet": pellet, "trial": int(trial), "time_ms": 1e3 * t,
                       "displacement_mm": 1e3 * d})
    if velocity is not None:
        df["velocity_m_s"] = float(velocity)
    df["source"] = source
    write_csv(df, path)


def write_indentation_curve(path: str | Path, rate: float, c: np.ndarray, f: np.ndarray,
                            sd: np.ndarray | None = None, source: str = "virtual") -> None:
    """One indentation file (mean force over specimens, N; its sd when several)."""
    df = pd.DataFrame({"compression_rate_per_s": rate, "transverse_compression": c,
                       "force_N": f})
    if sd is not None:
        df["force_sd_N"] = sd
    df["source"] = source
    write_csv(df, path)


def phase_masks(trial: Trial, split_compression: float) -> dict[str, np.ndarray]:
    """Phase name -> boolean mask of the trial's samples. Impact: loading / rebound /
    unloading from the trial's own phase split (one phase ``all`` when the trial is too short
    to split, logged); indentation: ``below_<c>`` / ``above_<c>``."""
    if trial.case.channel == "indentation":
        lo = trial.x < split_compression
        return {f"below_{split_compression:g}": lo, f"above_{split_compression:g}": ~lo}
    try:
        ph = split_phases(trial.x, trial.y)
    except ValueError as err:
        log.warning("%s: no phase split (%s); the gap is reported as one phase", trial.name, err)
        return {"all": np.ones(trial.x.size, bool)}
    return {"loading": trial.x < ph.t_load_end,
            "rebound": (trial.x >= ph.t_load_end) & (trial.x < ph.t_rebound_end),
            "unloading": trial.x >= ph.t_rebound_end}


def by_case(trials: Sequence[Trial]) -> dict[str, list[Trial]]:
    out: dict[str, list[Trial]] = {}
    for tr in trials:
        out.setdefault(tr.case.key, []).append(tr)
    return out
