"""Progress reporting: log lines at a steady wall-clock interval (job logs), the terminal bar
only where asked, and a dynamic run's updates reaching the log. A fake clock makes every count
exact (no test depends on real timing)."""

from __future__ import annotations

import io
import logging
from functools import partial

import pytest

from cordsim.solver import dynamics
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.engine import Engine
from cordsim.solver.model import NodalBC, PartSpec, RunSettings
from cordsim.solver.progress import Progress


class FakeClock:
    """Wall seconds that advance by ``step`` on every reading."""

    def __init__(self, step: float) -> None:
        self.now, self.step = 0.0, step

    def __call__(self) -> float:
        self.now += self.step
        return self.now


def _messages(caplog) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.name == "cordsim.solver.progress"]


def test_log_lines_at_the_interval_with_time_cycles_wall_and_eta(caplog):
    """10 s per update, a 60 s interval, 20 updates over the run: a line at 60, 120 and 180 s
    of wall time, each with simulated / end time, cycles, wall time and the ETA the rate so far
    gives (at 60 s, 6 of 20 ms done: 140 s left)."""
    prog = Progress(20e-3, enabled=False, stream=io.StringIO(), label="impact",
                    log_interval=60.0, clock=FakeClock(10.0))
    with caplog.at_level(logging.INFO, logger="cordsim"):
        for n in range(1, 21):
            prog.update(100 * n, 1e-3 * n)
    assert _messages(caplog) == [
        "impact: t = 0.006 / 0.02 s (30.0%), 600 cycles, wall 1m00s, ETA 2m20s",
        "impact: t = 0.012 / 0.02 s (60.0%), 1200 cycles, wall 2m00s, ETA 1m20s",
        "impact: t = 0.018 / 0.02 s (90.0%), 1800 cycles, wall 3m00s, ETA 20s",
    ]


def test_an_open_ended_run_shows_its_eta_as_an_upper_bound(caplog):
    """A run a sensor may end early (``open_end``): the same ETA, to ``end_time``, as ``<=``."""
    prog = Progress(20e-3, enabled=False, stream=io.StringIO(), label="impact",
                    log_interval=60.0, open_end=True, clock=FakeClock(10.0))
    with caplog.at_level(logging.INFO, logger="cordsim"):
        for n in range(1, 7):
            prog.update(100 * n, 1e-3 * n)
    assert _messages(caplog) == [
        "impact: t = 0.006 / 0.02 s (30.0%), 600 cycles, wall 1m00s, ETA <= 2m20s"]


def test_bar_only_when_enabled_and_logging_regardless(caplog):
    """``enabled=False`` (what the workflow's runs pass) draws no bar but still logs;
    ``enabled=True`` redraws the bar in place and ends its line on ``force``."""
    quiet, bar = io.StringIO(), io.StringIO()
    with caplog.at_level(logging.INFO, logger="cordsim"):
        for stream, enabled in ((quiet, False), (bar, True)):
            prog = Progress(1.0, enabled=enabled, stream=stream, log_interval=2.0,
                            clock=FakeClock(1.0))
            prog.update(1, 0.5)
            prog.update(2, 1.0, force=True)
    assert quiet.getvalue() == ""
    assert bar.getvalue().count("\r") >= 2 and bar.getvalue().endswith("ETA 0s\n")
    assert len(_messages(caplog)) == 2


def test_log_interval_from_the_environment(monkeypatch):
    monkeypatch.setenv("CORDSIM_PROGRESS_LOG_S", "5")
    assert Progress(1.0, stream=io.StringIO()).log_interval == 5.0
    monkeypatch.setenv("CORDSIM_PROGRESS_LOG_S", "-1")
    with pytest.raises(ValueError, match="CORDSIM_PROGRESS_LOG_S = '-1'"):
        Progress(1.0, stream=io.StringIO())


def _logged_vibration(elastic, monkeypatch, caplog, stop=None):
    """A free bending vibration run through run_dynamic with one wall second a clock reading
    and a log line every 10 s: (the engine, the progress lines)."""
    monkeypatch.setattr(dynamics, "Progress",
                        partial(Progress, log_interval=10.0, clock=FakeClock(1.0)))
    mesh = box_mesh((1e-3, 1e-3, 4e-3), (1, 1, 4))
    eng = Engine(mesh, {"box": PartSpec(elastic, "full")}, bulk_q1=0.0, bulk_q2=0.0,
                 bcs=[NodalBC(mesh.node_sets["zmin"], (0, 1, 2))])
    eng.v[:, 0] = 0.01 * mesh.nodes[:, 2] / 4e-3
    with caplog.at_level(logging.INFO, logger="cordsim"):
        dynamics.run_dynamic(eng, RunSettings(end_time=2e-4, output_interval=5e-5,
                                              progress=False), stop=stop)
    return eng, _messages(caplog)


def test_dynamic_run_logs_its_progress(elastic, monkeypatch, caplog):
    """run_dynamic feeds its Progress every cycle: a run of n cycles logs about n / 10 lines
    labelled 'dynamic', each with a true ETA (no stop condition)."""
    eng, lines = _logged_vibration(elastic, monkeypatch, caplog)
    assert len(lines) == pytest.approx(eng.cycles / 10, abs=1)
    assert all(line.startswith("dynamic: t = ") and "ETA <=" not in line for line in lines)


def test_a_dynamic_run_with_a_stop_condition_shows_an_upper_bound(elastic, monkeypatch, caplog):
    """With a termination sensor the ETA to end_time is an upper bound, and says so."""
    _, lines = _logged_vibration(elastic, monkeypatch, caplog, stop=lambda row: False)
    assert lines and all(", ETA <= " in line for line in lines)
