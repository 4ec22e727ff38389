"""The benchmark's measurement model, scoring and calibration (cordsim.gap.measurement,
cordsim.gap.benchmark) on closed-form cases, and its emulator-level development set
(cordsim.gap.emulator_suite) on the analytic library of test_gap_diagnose."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from test_gap_diagnose import library

from cordsim.gap import benchmark, emulator_suite
from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.library import Case
from cordsim.gap.measurement import (Measurement, correlated_noise, measure_trajectory, peak,
                                     sampled)
from cordsim.gap.stats import noise_sd


def test_correlated_noise_has_the_stated_sd_and_lag_one_correlation():
    """200,000 AR(1) samples: marginal sd and lag-1 correlation within 1% and 0.01 (their
    sampling errors are ~0.3% and ~0.002); the third-difference estimator the diagnosis uses
    reads about half the sd (white noise assumed: 20 s^2 (1 - phi)^2-ish for phi 0.64), which
    is why the benchmark's data are made correlated."""
    e = correlated_noise(200_000, 2.0, 0.64, np.random.default_rng(0))
    assert e.std() == pytest.approx(2.0, rel=0.01)
    assert np.corrcoef(e[1:], e[:-1])[0, 1] == pytest.approx(0.64, abs=0.01)
    assert noise_sd(e) < 0.6 * 2.0
    white = correlated_noise(200_000, 2.0, 0.0, np.random.default_rng(0))
    assert noise_sd(white) == pytest.approx(2.0, rel=0.02)


def test_a_trajectory_stops_at_the_return_and_its_peak_is_not_the_rebound():
    """A pellet curve that rebounds past zero to -3 x its peak: the samples stop at the return,
    the peak a relative noise is read against is the trajectory's (7 mm, not 21 mm), the noise
    has the given sd (within 5% over 40 trials of ~55 samples), and a quantum rounds every
    sample to its grid."""
    x = np.linspace(0.0, 0.03, 3001)
    y = 0.007 * np.sin(np.pi * x / 0.012)  # returns at 12 ms, then goes to -21 mm
    y = np.where(x > 0.012, -0.021 * np.sin(np.pi * (x - 0.012) / 0.036), y)
    m = Measurement()
    rng = np.random.default_rng(1)
    t0, clean = sampled(x, y, 0.0, m)
    assert 0.012 <= t0[-1] <= 0.012 + 1 / 4500 + 1e-12  # the first sample at or below zero
    assert peak(x, y, 0.0, m) == pytest.approx(0.007, rel=1e-3)
    err = np.concatenate([measure_trajectory(x, y, 0.0, 7e-5, m, rng)[1] - clean
                          for _ in range(40)])
    assert err.std() == pytest.approx(7e-5, rel=0.05)
    q = Measurement(quantum_m=7e-5)
    _, d = measure_trajectory(x, y, 0.0, 0.0, q, rng)
    assert np.allclose(d / 7e-5, np.round(d / 7e-5)) and np.abs(d - clean).max() <= 3.5e-5 + 1e-12


def test_bad_measurement_settings_name_the_key_and_range():
    with pytest.raises(ValueError, match=r"measurement.correlation_s = 0.5 .*\[0, 0.01\) s"):
        Measurement(correlation_s=0.5)


@pytest.mark.parametrize("effects,snr,expected", [
    ({}, 0.0, "none"),
    ({"cord_damage": {}}, 0.5, "none"),  # the oracle cannot see it
    ({"cord_damage": {}}, 4.0, "cord_damage"),
    ({"pia_failure": {}, "cord_damage": {}}, 4.0, "cord_damage+pia_failure"),
    ({"compliant_support": {}}, 4.0, "unexplained"),
    ({"compliant_support": {}, "cord_damage": {}}, 4.0, "unexplained"),
])
def test_expected_answer_follows_the_truth_and_the_oracle(effects, snr, expected):
    assert benchmark.expected_answer(effects, snr) == expected


@pytest.mark.parametrize("by_effect,expected", [
    ({"cord_damage": 5.0, "pia_failure": 3.0}, "cord_damage+pia_failure"),
    ({"cord_damage": 0.3, "pia_failure": 9.8}, "pia_failure"),  # the damage unseen on its own
    ({"cord_damage": 2.9, "pia_failure": 1.5}, "cord_damage"),  # neither: the more visible
])
def test_a_pair_expects_the_mechanisms_the_oracle_sees_on_their_own(by_effect, expected):
    effects = {"cord_damage": {}, "pia_failure": {}}
    assert benchmark.expected_answer(effects, 10.0, by_effect) == expected
    assert benchmark.expected_answer(effects, 0.5, by_effect) == "none"


@pytest.mark.parametrize("expected,answer,result", [
    ("none", "none", "correct"),
    ("none", "unexplained", "wrong"),
    ("none", "cord_damage|pia_failure", "wrong"),
    ("unexplained", "unexplained", "correct"),
    ("unexplained", "none", "missed"),
    ("unexplained", "cord_damage", "wrong"),
    ("cord_damage", "cord_damage", "correct"),
    ("cord_damage", "cord_damage|pia_failure", "correct_set"),
    ("cord_damage", "fluid_flow|pia_failure", "wrong"),
    ("cord_damage", "pia_failure", "wrong"),
    ("cord_damage", "cord_damage+pia_failure", "wrong"),  # asserts an absent tear
    ("cord_damage", "none", "missed"),
    ("cord_damage", "unexplained", "missed"),
    ("cord_damage+pia_failure", "cord_damage", "partial"),
    ("cord_damage+pia_failure", "cord_damage|fluid_flow", "partial"),
    ("cord_damage+pia_failure", "cord_damage|fluid_flow|pia_failure", "correct_set"),
])
def test_outcome_of_every_kind_of_answer(expected, answer, result):
    assert benchmark.outcome(expected, answer) == result


@pytest.mark.parametrize("answer,result", [
    ("pia_failure", "correct"),
    ("cord_damage+pia_failure", "correct"),  # the unseen damage is there: not wrong
    ("cord_damage", "partial"),
    ("cord_damage|fluid_flow", "partial"),
    ("fluid_flow|rate_extension", "wrong"),
    ("fluid_flow+pia_failure", "wrong"),
])
def test_a_present_mechanism_the_oracle_cannot_see_may_be_named(answer, result):
    assert benchmark.outcome("pia_failure", answer, {"cord_damage", "pia_failure"}) == result


def _rows(p_damage, expected, outcome="correct", probability=np.nan):
    return pd.DataFrame({"expected": expected, "p_cord_damage": p_damage,
                         "p_pia_failure": [0.0] * len(expected), "outcome": outcome,
                         "probability": probability, "snr": 5.0, "wrong_single": False})


def test_brier_and_reliability_of_stated_probabilities():
    """Two candidates, four cases: P(damage) 0.9, 0.9, 0.2, 0.6 against damage present in the
    first and the last; P(tear) 0 and no tear. Brier over the 8 events = (0.01 + 0.81 + 0.04
    + 0.16) / 8; the base rate 2/8 scores 8 x... (2 x 0.75^2 + 6 x 0.25^2) / 8 = 0.1875; the
    bin 0.9-1.0 holds two events of which one is right."""
    rows = _rows([0.9, 0.9, 0.2, 0.6], ["cord_damage", "none", "none", "cord_damage"],
                 ["correct", "wrong", "correct", "correct"], [0.9, 0.8, np.nan, np.nan])
    b = benchmark.brier(rows)
    assert b["events"] == 8
    assert b["brier_mechanisms"] == pytest.approx((0.01 + 0.81 + 0.04 + 0.16) / 8)
    assert b["brier_base_rate"] == pytest.approx(0.1875)
    assert b["answers_with_probability"] == 2
    assert b["brier_answers"] == pytest.approx((0.01 + 0.64) / 2)
    rel = benchmark.reliability(rows).set_index("low")
    assert rel.loc[0.9, "events"] == 2 and rel.loc[0.9, "observed"] == 0.5
    assert rel.loc[0.0, "events"] == 4 and rel.loc[0.0, "observed"] == 0.0
    assert rel["events"].sum() == 8


def test_strata_count_every_case_once_and_flag_wrong_singles():
    rows = pd.DataFrame({"expected": ["none", "cord_damage", "cord_damage", "unexplained",
                                      "none"],
                         "snr": [0.0, 2.0, 6.0, 6.0, np.nan],
                         "outcome": ["correct", "missed", "correct", "wrong", "correct"],
                         "wrong_single": [False, False, False, True, False]})
    s = benchmark.strata(rows)
    total = s[s["expected"] == "all"].iloc[0]
    assert total["cases"] == 5 and total["wrong_single"] == 1 and total["missed"] == 1
    assert s[s["expected"] != "all"]["cases"].sum() == 5
    assert s[s["snr"] == "no oracle"]["cases"].tolist() == [1]  # a suite run without it


def test_set_answers_are_counted_by_size_and_every_candidate_sets_apart():
    """Sets by number of members; a set of every candidate (here 3) counted on its own line;
    causes, pairs, none, unexplained and unreachable rows (no answer) are not sets."""
    rows = pd.DataFrame({"answer": ["a|b", "a", "a+b", "a|b|c", None, "none", "b|c",
                                    "unexplained"]})
    assert benchmark.set_sizes(rows, 3) == {"sets of 2": 2, "sets of 3": 1,
                                            "sets of every candidate": 1}


def test_oracle_snr_is_the_rms_of_the_change_over_the_noise():
    assert benchmark.oracle_snr([np.full(10, 3.0), np.full(30, 1.0)], [1.0, 0.5]) \
        == pytest.approx(math.sqrt((10 * 9 + 30 * 4) / 40))


@pytest.fixture(scope="module")
def ems():
    return library(["none", "cord_damage", "rate_extension"])


def test_unloading_stretch_keeps_the_loading_and_slows_the_return():
    x = np.linspace(0.0, 0.02, 2001)
    y = np.sin(np.pi * x / 0.01)
    s = emulator_suite.stretch_unloading(x, y, 2.0)
    k = int(np.argmax(y))
    assert np.array_equal(s[:k + 1], y[:k + 1])
    back = x[k:][np.argmax(s[k:] <= 0.0)]  # the return: 5 ms after the peak, doubled
    assert back == pytest.approx(0.005 + 2 * 0.005, abs=2e-5)


@pytest.mark.parametrize("hidden,snr", [("cord_damage", 5.0), ("emulator-stand-in", 2.0)])
def test_a_development_case_meets_its_target_snr_with_noise_in_range(ems, hidden, snr):
    """The noise level is set from the oracle's change so that the snr is the target; the
    trials' noise (by their third differences, correlation off here) is that level within
    the estimator's scatter over 6 short trials (35%)."""
    hidden = emulator_suite.STRETCH if hidden == "emulator-stand-in" else hidden
    ss = emulator_suite.SuiteSettings(measurement=Measurement(), noise_rel_range=(2e-3, 0.05))
    settings = DiagnosisSettings(calibration=("impact_I",), candidates=("cord_damage",
                                 "rate_extension"), pairs=False)
    cases = [Case.from_key(c) for c in ("impact_I", "impact_II")]
    case = emulator_suite.make_case("x", hidden, snr, ems, cases, settings, ss,
                                    np.random.default_rng(4))
    assert case.snr == snr and 2e-3 <= case.noise_rel <= 0.05 and set(case.effects) == {hidden}
    assert len(case.trials) == 2 * ss.n_trials and case.snr_by_effect == {}
    est = np.mean([noise_sd(t.y) / np.max(t.y) for t in case.trials])
    assert est == pytest.approx(case.noise_rel, rel=0.35)


def test_a_pair_case_gives_each_mechanism_its_own_snr_on_the_same_noise(ems):
    """A superposed pair's change is the sum of its members' changes on the same specimens,
    each over the same noise sd, so their snrs obey the triangle inequality about the pair's
    (a member's snr over the pair's peaks rather than its own would not need to)."""
    ss = emulator_suite.SuiteSettings(measurement=Measurement(), noise_rel_range=(1e-4, 0.05))
    settings = DiagnosisSettings(calibration=("impact_I",), candidates=("cord_damage",
                                 "rate_extension"), pairs=True)
    cases = [Case.from_key(c) for c in ("impact_I", "impact_II")]
    case = emulator_suite.make_case("x", "cord_damage+rate_extension", 5.0, ems, cases,
                                    settings, ss, np.random.default_rng(2))
    a, b = (case.snr_by_effect[e] for e in ("cord_damage", "rate_extension"))
    assert abs(a - b) - 1e-9 <= case.snr <= a + b + 1e-9 and min(a, b) > 0.0


def test_the_plan_holds_every_model_at_every_level_and_as_many_nulls():
    ss = emulator_suite.SuiteSettings(snr_levels=(1.0, 5.0))
    p = emulator_suite.plan(["a", "b"], ss, 2)
    models = emulator_suite.models(["a", "b"])
    assert models == ["a", "b", "a+b", emulator_suite.STRETCH]
    assert len(p) == 2 * (2 * 4 + 4 + 1) and p.count(("none", 0.0)) == 8
    assert sum(m == emulator_suite.PAPER_GAP for m, _ in p) == 2


def test_a_measured_velocity_travels_with_its_trial_file(tmp_path):
    """write_impact_trial's velocity column is read back as the trial's velocity (m/s), and a
    file without it gives None; the schema checks its range like every column's."""
    from cordsim.data.experimental import ExperimentalDataError
    from cordsim.gap.trials import read_experiment, write_impact_trial

    t = np.arange(0.0, 4e-3, 1 / 4500)
    d = 0.007 * np.sin(np.pi * t / 4e-3)
    write_impact_trial(tmp_path / "impact" / "I_01.csv", "I", 1, t, d, velocity=4.61)
    write_impact_trial(tmp_path / "impact" / "I_02.csv", "I", 2, t, d)
    got = {tr.trial: tr.velocity for tr in read_experiment(tmp_path)}
    assert got == {"1": pytest.approx(4.61), "2": None}
    write_impact_trial(tmp_path / "impact" / "I_03.csv", "I", 3, t, d, velocity=45.0)
    with pytest.raises(ExperimentalDataError, match=r"column 'velocity_m_s' row 2: value 45.0 "
                                                    r"is outside the allowed range \[0.5, 20.0\]"):
        read_experiment(tmp_path)
