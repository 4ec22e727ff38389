"""Blind-suite scoring and the paper-gap assessment on cases with known answers."""

from __future__ import annotations

import numpy as np
import pytest
from test_gap_diagnose import NOMINAL, NUIS, library

from cordsim.gap import blind, emulator, paper_gap, space


def _report(cause, best, before=0.2, after=0.01):
    gap = {"calibration": {"total_rel_rms": before}, "held_out": {"total_rel_rms": before}}
    gap_after = {"calibration": {"total_rel_rms": after}, "held_out": {"total_rel_rms": after}}
    return {"cause": cause, "best_candidate": best, "ranking": [
        {"model": best, "delta_bic": -50.0, "parameters": {"cord_damage.softening": 0.35}}],
        "shrinkage": {"before": gap, "after": gap_after}}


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
    def report(best, before, after, delta_bic=-50.0):
        row = {"model": best, "delta_bic": delta_bic, "calibration_rel_rms": after}
        return {"scopes": {"impact": {"gap": before, "noise_floor": 0.004, "best": row,
                                      "held": [before, after]}},
                "settings": {"bic_margin": 10.0, "residual_fraction": 0.35,
                             "noise_multiple": 0.0, "gap_decision": "pooled"},
                "threshold": {"channels": {"impact": {"gap": before, "noise_floor": 0.004}}}}
    unresolved = report("cord_damage", 0.02, 0.001)
    unresolved["scopes"]["impact"]["best"] = None
    cases = [({"effects": {}}, report("fluid_flow", 0.01, 0.002)),
             ({"effects": {"cord_damage": {}}}, report("cord_damage", 0.02, 0.001)),
             ({"effects": {"cord_damage": {}}}, report("cord_damage", 0.02, 0.001, -5.0)),
             ({"effects": {"cord_stiffness": {}}}, unresolved)]
    df = blind.threshold_sweep(cases, [0.005, 0.015, 0.03]).set_index("gap_threshold")
    assert list(df.correct) == [2, 3, 1]
    assert list(df.false_findings) == [1, 0, 0]
    assert list(df.misses) == [0, 0, 3]
    assert list(df.wrong) == [2, 1, 3]
    for _, rep in cases:  # twice a 0.4% noise floor: 0.8%, above the lowest threshold only
        rep["settings"]["noise_multiple"] = 2.0
    noisy = blind.threshold_sweep(cases, [0.005, 0.015]).set_index("gap_threshold")
    assert list(noisy.correct) == [2, 3]  # 0.8% still below the null case's 1%
    for where in (cases[0][1]["scopes"]["impact"], cases[0][1]["threshold"]["channels"]["impact"]):
        where["noise_floor"] = 0.006  # 1.2%: the null case's 1% is noise
    noisy = blind.threshold_sweep(cases, [0.005, 0.015]).set_index("gap_threshold")
    assert list(noisy.correct) == [3, 3] and list(noisy.false_findings) == [0, 0]


def test_threshold_sweep_reads_each_channel_against_its_own_threshold_when_asked():
    """Damage that misses the impact trials by 2% and the indentation curve by 0.1%: pooled,
    the gap is sqrt((2^2 + 0.1^2) / 2) = 1.42%, missed at a 1.5% threshold; decided per
    channel the impact gap alone is read there and cord_damage is named. At 0.5% both name it;
    at 3% both miss it."""
    row = {"model": "cord_damage", "delta_bic": -50.0, "calibration_rel_rms": 0.001}
    pooled_gap = float(np.hypot(0.02, 0.001) / np.sqrt(2.0))
    rep = {"scopes": {"impact": {"gap": 0.02, "noise_floor": 0.001, "best": row,
                                 "held": [0.02, 0.002]},
                      "indentation": {"gap": 0.001, "noise_floor": 0.001, "best": None,
                                      "held": [0.02, 0.002]},
                      "impact+indentation": {"gap": pooled_gap, "noise_floor": 0.001,
                                             "best": row, "held": [0.02, 0.002]}},
           "settings": {"bic_margin": 10.0, "residual_fraction": 0.35, "noise_multiple": 2.0,
                        "gap_decision": "pooled"},
           "threshold": {"channels": {"impact": {"gap": 0.02, "noise_floor": 0.001},
                                      "indentation": {"gap": 0.001, "noise_floor": 0.001}}}}
    cases = [({"effects": {"cord_damage": {}}}, rep)]
    pooled = blind.threshold_sweep(cases, [0.005, 0.015, 0.03]).set_index("gap_threshold")
    rep["settings"]["gap_decision"] = "per_channel"
    per_channel = blind.threshold_sweep(cases, [0.005, 0.015, 0.03]).set_index("gap_threshold")
    assert list(pooled.correct) == [1, 0, 0] and list(pooled.misses) == [0, 1, 1]
    assert list(per_channel.correct) == [1, 1, 0] and list(per_channel.misses) == [0, 0, 1]
