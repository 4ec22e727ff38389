"""Progress of long runs: a line through :mod:`logging` at a steady wall-clock interval (what a
workflow job log shows: ``cordsim.io.script_logging`` routes the ``cordsim`` logger there), and
a bar rewritten in place, at most once a second, when the stream is a terminal.

The log interval is ``log_interval`` seconds (default: the ``CORDSIM_PROGRESS_LOG_S``
environment variable, else 60 s), so a 10-70 minute impact run shows a sign of life every minute
without flooding its log; runs shorter than the interval log nothing."""

from __future__ import annotations

import logging
import os
import sys
import time
from collections.abc import Callable
from typing import TextIO

log = logging.getLogger(__name__)

#: seconds between log lines when neither ``log_interval`` nor the environment says
DEFAULT_LOG_INTERVAL_S = 60.0
#: seconds between terminal bar updates
BAR_INTERVAL_S = 1.0


def _log_interval_from_env() -> float:
    raw = os.environ.get("CORDSIM_PROGRESS_LOG_S")
    if raw is None:
        return DEFAULT_LOG_INTERVAL_S
    try:
        value = float(raw)
    except ValueError:
        value = float("nan")
    if not value > 0:
        raise ValueError(f"CORDSIM_PROGRESS_LOG_S = {raw!r}; allowed: a number of seconds > 0")
    return value


def _duration(seconds: float) -> str:
    """``seconds`` as ``1h02m03s`` / ``2m03s`` / ``3s`` (``?`` when not finite)."""
    if not seconds < float("inf"):
        return "?"
    m, s = divmod(round(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h}h{m:02d}m{s:02d}s" if h else f"{m}m{s:02d}s" if m else f"{s}s"


class Progress:
    """Report ``update(cycle, t)`` against ``end_time`` (simulated seconds). ``enabled`` is the
    terminal bar's switch (``None``: if ``stream``, default stderr, is a terminal); the log
    lines do not depend on it. ``open_end``: the run may stop before ``end_time`` (a termination
    sensor), so the ETA, which counts to ``end_time``, is shown as an upper bound (``ETA <=``).
    ``clock`` (wall seconds) is replaceable for tests."""

    def __init__(self, end_time: float, enabled: bool | None = None,
                 stream: TextIO | None = None, label: str = "run",
                 log_interval: float | None = None, open_end: bool = False,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.stream = sys.stderr if stream is None else stream  # the current one, not import's
        self.end_time, self.label, self.clock = end_time, label, clock
        self.eta_label = "ETA <=" if open_end else "ETA"
        self.bar = self.stream.isatty() if enabled is None else enabled
        self.log_interval = _log_interval_from_env() if log_interval is None else log_interval
        self.start = self.last_bar = self.last_log = clock()

    def _status(self, t: float, now: float) -> tuple[float, str, str]:
        """Fraction done, wall time so far and ETA (the wall rate so far times what is left)."""
        frac = min(t / self.end_time, 1.0) if self.end_time > 0 else 1.0
        wall = now - self.start
        eta = wall * (1.0 - frac) / frac if frac > 0 else float("inf")
        return frac, _duration(wall), _duration(eta)

    def update(self, cycle: int, t: float, force: bool = False) -> None:
        """Log a line if ``log_interval`` has passed since the last; redraw the bar if a second
        has (``force``: redraw now and end the bar's line, at the end of a run)."""
        now = self.clock()
        log_due = now - self.last_log >= self.log_interval
        bar_due = self.bar and (force or log_due or now - self.last_bar >= BAR_INTERVAL_S)
        if not (log_due or bar_due):
            return
        frac, wall, eta = self._status(t, now)
        if log_due:
            self.last_log = now
            if self.bar:  # clear the bar's line, so a log line on the same terminal starts clean
                self.stream.write("\r\x1b[K")
                self.stream.flush()
            log.info("%s: t = %.4g / %.4g s (%.1f%%), %d cycles, wall %s, %s %s",
                     self.label, t, self.end_time, 100 * frac, cycle, wall, self.eta_label, eta)
        if bar_due:
            self.last_bar = now
            self.stream.write(f"\r\x1b[K{self.label}: cycle {cycle}  t = {t:.4e} s "
                              f"({100 * frac:5.1f}%)  wall {wall}  {self.eta_label} {eta}"
                              + ("\n" if force else ""))
            self.stream.flush()
