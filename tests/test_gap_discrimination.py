"""The discrimination matrix (cordsim.gap.discrimination) on the analytic library of
test_gap_diagnose: cord damage lengthens the unloading, a rate extension shortens the loading,
so one pellet's trajectory tells them apart at low noise and nothing is detectable at high."""

from __future__ import annotations

import math

import pandas as pd
import pytest
from test_gap_diagnose import library

from cordsim.gap import discrimination as disc
from cordsim.gap.diagnosis import DiagnosisSettings


@pytest.fixture(scope="module")
def ems():
    return library(["none", "cord_damage", "rate_extension"])


def settings():
    return DiagnosisSettings(calibration=("impact_I",), candidates=("cord_damage",
                             "rate_extension"), pairs=False, n_starts=2)


def test_protocols_add_every_combination_of_the_other_cases_fewest_first():
    assert disc.protocols(["impact_I", "impact_II", "indentation_r50"], ["impact_I"]) == [
        ("impact_I",), ("impact_I", "impact_II"), ("impact_I", "indentation_r50"),
        ("impact_I", "impact_II", "indentation_r50")]


def test_one_pellet_separates_damage_and_a_rate_extension_both_ways(ems):
    """0.6% noise (of each trajectory's peak up to the return), six draws per truth (seed 1),
    every trial its own specimen: hidden cord damage is detectable in most draws and the rate
    extension loses to it by more than the BIC margin of 10 in every detectable one; a hidden
    rate extension is detectable in only 3 of 6 (each specimen's velocity and size absorb part
    of it; with one nuisance set per case it was 4 of 6) and is told from damage in each of
    those on pellet I alone, so no added pellet is recommended. (The recommendation itself:
    test_recommendation_is_the_smallest_protocol_that_separates_a_pair.)"""
    table = disc.matrix(ems, ems, settings(), disc.protocols(["impact_I", "impact_II"],
                        ["impact_I"]), noise_rel=0.006, n_draws=6, seed=1)
    t = table.set_index(["protocol", "truth", "rival"])
    assert len(t) == 8 and (t["n_draws"] == 6).all()
    damage = t.xs("cord_damage", level="truth")
    assert (damage["n_detectable"] >= 4).all() and (damage["delta_bic_median"] > 10.0).all()
    rival = damage.xs("rate_extension", level="rival")
    assert rival["separable"].all() and (rival["separable_fraction"] == 1.0).all()
    detection = damage.xs("none", level="rival")  # the detection rate, over all six draws
    assert (detection["separable_fraction"] == detection["n_detectable"] / 6).all()
    for p in ("impact_I", "impact_I+impact_II"):
        rate = t.loc[(p, "rate_extension", "cord_damage")]
        assert rate["n_detectable"] == 3 and rate["separable_fraction"] == 1.0
        assert rate["separable"]
    assert disc.recommend(table, ["impact_I"]).empty


def test_an_effect_hidden_by_the_noise_separates_nothing(ems):
    """Noise of 50% of the peak hides a rate extension in every draw: no detectable draw, a
    detection rate of 0, no separable pair, and the separable share against the other
    candidate undefined (NaN), not zero."""
    t = disc.matrix(ems, ems, settings(), [("impact_I",)], noise_rel=0.5, n_draws=2, seed=2)
    rate = t[t["truth"] == "rate_extension"].set_index("rival")
    assert (rate["n_detectable"] == 0).all() and not rate["separable"].any()
    assert rate.loc["none", "separable_fraction"] == 0.0
    assert math.isnan(rate.loc["cord_damage", "separable_fraction"])


def test_recommendation_is_the_smallest_protocol_that_separates_a_pair():
    rows = [("impact_I", "a", "b", False, 0.5), ("impact_I+impact_II", "a", "b", True, 1.0),
            ("impact_I+impact_II+indentation_r50", "a", "b", True, 1.0),
            ("impact_I", "b", "a", False, 0.4), ("impact_I+impact_II", "b", "a", False, 0.6),
            ("impact_I", "a", "none", False, 0.0)]
    table = pd.DataFrame([{"protocol": p, "truth": t, "rival": r, "separable": s,
                           "separable_fraction": f} for p, t, r, s, f in rows])
    rec = disc.recommend(table, ["impact_I"]).set_index(["truth", "rival"])
    assert len(rec) == 2  # the baseline rival is a detectability row, not a pair
    assert tuple(rec.loc[("a", "b"), ["protocol", "add"]]) == ("impact_I+impact_II", "impact_II")
    assert rec.loc[("b", "a"), "protocol"] == "none" and rec.loc[("b", "a"), "add"] == ""
    assert rec.loc[("b", "a"), "separable_fraction_on"] == 0.4


@pytest.mark.parametrize("kw, message", [({"required": 0.0}, r"required = 0.0 is out of range"),
                                         ({"n_draws": 0}, r"n_draws = 0 is out of range")])
def test_bad_arguments_are_named(ems, kw, message):
    args = {"noise_rel": 0.01, "n_draws": 1, "seed": 0, **kw}
    with pytest.raises(ValueError, match=message):
        disc.matrix(ems, ems, settings(), [("impact_I",)], **args)
