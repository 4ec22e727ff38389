"""Blind-suite scoring and the paper-gap assessment on cases with known answers."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_gap_diagnose import NOMINAL, NUIS, library, ranking_row

from cordsim.gap import blind, emulator, paper_gap, space
from cordsim.gap.answer import Answer
from cordsim.gap.diagnosis import (BestCandidate, ChannelThreshold, Diagnosis, DiagnosisSettings,
                                   Evaluation, GapSplit, ModelCases, ScopeVerdict, Shrinkage,
                                   Threshold, Where)

SETTINGS = DiagnosisSettings(calibration=("impact_I",), candidates=("cord_damage",),
                             noise_multiple=0.0, bic_margin=10.0, residual_fraction=0.35)


def report(**fields) -> Diagnosis:
    """A report with ``fields``; elsewhere no trials, no gap and the answer none."""
    nothing = Evaluation(GapSplit(0.0, {}), None)
    neutral = {"data_source": "virtual", "calibration_cases": ("impact_I",),
               "held_out_cases": (), "n_trials": 0, "where": Where(0.0, {}, {}, {}),
               "ranking": (), "answer": Answer("none", (), "none", None, None, ""),
               "mechanism_probabilities": {}, "model_probabilities": {}, "cause": "none",
               "cause_reason": "", "best_candidate": "none",
               "threshold": Threshold(0.03, 0.0, 0.0, 0.03, {}), "decision_channels": (),
               "scopes": {}, "alternatives": (), "shrinkage": Shrinkage("none", nothing, nothing),
               "after": ModelCases({}), "fitted": {}, "settings": SETTINGS,
               "emulator_validation": {}}
    return Diagnosis(**{**neutral, **fields})


def _report(cause, best, before=0.2, after=0.01):
    def gap(total):
        return Evaluation(GapSplit(total, {}), GapSplit(total, {}))
    return report(cause=cause, best_candidate=best, shrinkage=Shrinkage(best, gap(before),
                                                                        gap(after)),
                  ranking=(ranking_row(best, delta_bic=-50.0,
                                       parameters={"cord_damage.softening": 0.35}),))


def test_truth_classes():
    assert blind.truth_class({}) == ("none", "none")
    assert blind.truth_class({"cord_damage": {}}) == ("candidate", "cord_damage")
    assert blind.truth_class({"cord_stiffness": {}}) == ("outside", "unexplained")
    assert blind.truth_class({"rate_extension": {}, "cord_damage": {}}) == (
        "combined", "cord_damage+rate_extension")


def test_scoring_and_confusion():
    truth = {"effects": {"cord_damage": {"softening": 0.4}}, "label": "cord_damage"}
    rows = [blind.score_case("a", truth, _report("cord_damage", "cord_damage")),
            blind.score_case("b", {"effects": {}, "label": "none"}, _report("none", "fluid_flow")),
            blind.score_case("c", {"effects": {"cord_stiffness": {"mu_scale": 1.3}},
                                   "label": "cord_stiffness"},
                             _report("cord_damage", "cord_damage")),
            blind.score_case("d", {"effects": {"cord_damage": {}, "rate_extension": {}},
                                   "label": "cord_damage+rate_extension"},
                             _report("cord_damage", "cord_damage"))]
    df = blind.summary(rows)
    assert list(df.outcome) == ["correct", "correct", "wrong", "partial"]
    # fitted 0.35 against the true 0.4 on a 0-0.6 range: 0.05 / 0.6
    assert df.param_error_rel_range_max[0] == pytest.approx(0.05 / 0.6)
    conf = blind.confusion(df)
    assert conf.loc["unexplained", "cord_damage"] == 1 and conf.loc["none", "none"] == 1
    assert set(df.source) == {"virtual"}


def test_paper_gap_consistency_on_the_analytic_library():
    """Analytic model (tests/test_gap_diagnose.py): cord_damage stretches the unloading by up to
    1 + 2 x 0.6 = 2.2 and leaves the peak alone -> can reach the reported 2.5 within 20%;
    rate_extension only shortens the loading -> cannot (its unloading ratio stays near 1)."""
    ems = library(["none", "cord_damage", "rate_extension"])
    goal = paper_gap.targets()
    assert goal["unloading_ratio"] == pytest.approx(2.5)
    rows = {r["model"]: r for r in paper_gap.assess(ems, ["cord_damage", "rate_extension"],
                                                        NOMINAL, goal, n_search=64)}
    assert rows["cord_damage"]["consistent"]
    assert rows["cord_damage"]["parameters"]["cord_damage.softening"] > 0.4
    assert not rows["rate_extension"]["consistent"]
    assert abs(rows["rate_extension"]["unloading_ratio"] - 1.0) < 0.2
    assert np.isnan(rows["cord_damage"]["indentation_force_ratio_above_split"])


def test_paper_gap_asks_a_pair_by_superposition():
    """A pair's row searches both effects' parameters at once and predicts by first-order
    superposition, y_a + y_b - y_0, as the diagnosis does: its reported unloading ratio is
    the one of that sum at its reported values."""
    ems = library(["none", "cord_damage", "rate_extension"])
    goal = paper_gap.targets()
    (pair,) = paper_gap.assess(ems, ["cord_damage+rate_extension"], NOMINAL, goal, n_search=64)
    assert pair["model"] == "cord_damage+rate_extension"
    keys = {d.key for e in ("cord_damage", "rate_extension")
            for d in ems[(e, "impact_I")].dims if "." in d.key}
    assert set(pair["parameters"]) == keys
    vals = {**NOMINAL, **pair["parameters"]}
    ratios = []
    for case in ("impact_I", "impact_II"):
        y0 = ems[("none", case)].predict(NOMINAL)
        y = (ems[("cord_damage", case)].predict(vals) + ems[("rate_extension", case)].predict(vals)
             - ems[("none", case)].predict(vals))
        x = ems[("none", case)].x
        ratios.append(paper_gap.unloading(x, y) / paper_gap.unloading(x, y0))
    assert pair["unloading_ratio"] == pytest.approx(np.mean(ratios), rel=1e-12)


def test_paper_gap_reads_the_indentation_curve_only_over_the_experiments_range():
    """An indentation library to 85%: cord_damage's curve equals the baseline's up to 72% and is
    softer beyond (up to 20% at 85%). The paper's experiments end at 72%, where its curve shows
    no softening above the split, so the indentation evidence rules it out; read to 85% it
    would seem to show the reported softening."""
    grid = np.arange(0.0, 0.85 + 1e-9, 0.01)
    nuis = {k: v for k, v in NUIS.items() if k != "velocity_m_s"}

    def indentation(effect, n=12):
        dims = space.dimensions(effect, nuis, "indentation")
        points = [space.point(dims, u) for u in space.design(dims, n, 0)]
        base = 10.0 * grid ** 2
        rows = [base * (1.0 - (p.get("cord_damage.softening", 0.0) / 0.6) * 0.2
                        * np.clip((grid - 0.72) / 0.13, 0.0, None)) for p in points]
        return emulator.fit(dims, grid, points, np.vstack(rows))

    ems = {**library(["none", "cord_damage"]), ("none", "indentation_r50"): indentation("none"),
           ("cord_damage", "indentation_r50"): indentation("cord_damage")}
    goal = paper_gap.targets()
    deep, reported = (paper_gap.assess(ems, ["cord_damage"], NOMINAL, goal, n_search=64,
                                       max_compression=m)[0] for m in (0.85, 0.72))
    assert deep["consistent"] and deep["indentation_force_ratio_above_split"] < 0.99
    assert not reported["consistent"]
    assert reported["indentation_force_ratio_above_split"] == pytest.approx(1.0, abs=1e-6)


def test_threshold_sweep_redecides_each_case_with_the_reports_other_thresholds():
    """A null case whose baseline misses by 1% (fluid_flow fits it to 0.2%) and a damage case
    missing by 2%: at gap_threshold 0.5% the null case is a false finding, at 1.5% both are
    right, at 3% the damage is missed. The reports' own bic_margin (10) decides too: a third
    case, damage whose best candidate gains only 5 in BIC, is unexplained or missed, never
    named; and a fourth, an outside effect whose best candidate does not resolve its gap, is
    unexplained (correct) above the threshold."""
    def impact(best, before, after, delta_bic=-50.0, floor=0.004, noise_multiple=0.0,
               resolved=True):
        verdict = ScopeVerdict(("impact",), before, floor,
                               BestCandidate(best, delta_bic, after) if resolved else None, best,
                               (before, after), {})
        return report(scopes={"impact": verdict},
                      settings=dataclasses.replace(SETTINGS, noise_multiple=noise_multiple),
                      threshold=Threshold(0.03, floor, noise_multiple, 0.03,
                                          {"impact": ChannelThreshold(before, floor, 0.03)}))

    def suite(noise_multiple=0.0, null_floor=0.004):
        return [({"effects": {}}, impact("fluid_flow", 0.01, 0.002, floor=null_floor,
                                         noise_multiple=noise_multiple)),
                ({"effects": {"cord_damage": {}}},
                 impact("cord_damage", 0.02, 0.001, noise_multiple=noise_multiple)),
                ({"effects": {"cord_damage": {}}},
                 impact("cord_damage", 0.02, 0.001, -5.0, noise_multiple=noise_multiple)),
                ({"effects": {"cord_stiffness": {}}},
                 impact("cord_damage", 0.02, 0.001, noise_multiple=noise_multiple,
                        resolved=False))]
    df = blind.threshold_sweep(suite(), [0.005, 0.015, 0.03]).set_index("gap_threshold")
    assert list(df.correct) == [2, 3, 1]
    assert list(df.false_findings) == [1, 0, 0]
    assert list(df.misses) == [0, 0, 3]
    assert list(df.wrong) == [2, 1, 3]
    # twice a 0.4% noise floor: 0.8%, above the lowest threshold only
    noisy = blind.threshold_sweep(suite(2.0), [0.005, 0.015]).set_index("gap_threshold")
    assert list(noisy.correct) == [2, 3]  # 0.8% still below the null case's 1%
    # the null case's floor 0.6%, twice that 1.2%: its 1% is noise
    noisy = blind.threshold_sweep(suite(2.0, 0.006), [0.005, 0.015]).set_index("gap_threshold")
    assert list(noisy.correct) == [3, 3] and list(noisy.false_findings) == [0, 0]


def test_threshold_sweep_reads_each_channel_against_its_own_threshold_when_asked():
    """Damage that misses the impact trials by 2% and the indentation curve by 0.1%: pooled,
    the gap is sqrt((2^2 + 0.1^2) / 2) = 1.42%, missed at a 1.5% threshold; decided per
    channel the impact gap alone is read there and cord_damage is named. At 0.5% both name it;
    at 3% both miss it."""
    best = BestCandidate("cord_damage", -50.0, 0.001)
    pooled_gap = float(np.hypot(0.02, 0.001) / np.sqrt(2.0))

    def verdict(channels, gap, best):
        return ScopeVerdict(channels, gap, 0.001, best, "cord_damage", (0.02, 0.002), {})

    def case(gap_decision):
        settings = dataclasses.replace(SETTINGS, noise_multiple=2.0, gap_decision=gap_decision)
        channels = {"impact": ChannelThreshold(0.02, 0.001, 0.03),
                    "indentation": ChannelThreshold(0.001, 0.001, 0.03)}
        rep = report(scopes={"impact": verdict(("impact",), 0.02, best),
                             "indentation": verdict(("indentation",), 0.001, None),
                             "impact+indentation": verdict(("impact", "indentation"),
                                                           pooled_gap, best)},
                     settings=settings, threshold=Threshold(0.03, 0.001, 2.0, 0.03, channels))
        return [({"effects": {"cord_damage": {}}}, rep)]
    pooled = blind.threshold_sweep(case("pooled"), [0.005, 0.015, 0.03]).set_index(
        "gap_threshold")
    per_channel = blind.threshold_sweep(case("per_channel"), [0.005, 0.015, 0.03]).set_index(
        "gap_threshold")
    assert list(pooled.correct) == [1, 0, 0] and list(pooled.misses) == [0, 1, 1]
    assert list(per_channel.correct) == [1, 1, 0] and list(per_channel.misses) == [0, 0, 1]
