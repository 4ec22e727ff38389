"""Model evidence, model and mechanism probabilities, the set-valued answer and its scoring, and
the emulator-level benchmark, on closed-form cases and the analytic library of
test_gap_diagnose."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy import integrate
from test_gap_diagnose import NOMINAL, library, ranking_row, trials_from

from cordsim.gap import answer, blind, decision, emulator_benchmark, evidence
from cordsim.gap.diagnose import diagnose
from cordsim.gap.diagnosis import DiagnosisSettings
from cordsim.gap.library import Case
from cordsim.gap.space import Dimension


def _linear_gaussian(seed: int = 0, n: int = 40, sigma: float = 0.5):
    rng = np.random.default_rng(seed)
    x = np.column_stack([np.ones(n), np.linspace(-1.0, 1.0, n)])
    y = x @ np.array([0.4, -0.7]) + rng.normal(0.0, sigma, n)
    theta = np.linalg.lstsq(x, y, rcond=None)[0]

    def loglik(t):
        r = y - x @ t
        return -0.5 * n * math.log(2 * math.pi * sigma**2) - 0.5 * float(r @ r) / sigma**2

    return x, theta, loglik, x.T @ x / sigma**2


def test_laplace_evidence_of_a_linear_gaussian_model_is_its_marginal_likelihood():
    """y = X theta + N(0, s^2), theta uniform on a box far wider than the posterior: ln Z by
    Laplace equals ln of the integral of L over the box (numerical, over theta^ +- 10 posterior
    sd, where all but ~1e-23 of the mass lies) over the box's volume within 1e-8: the posterior
    is Gaussian, so Laplace is exact but for the mass outside the box (~1e-40 here)."""
    _, theta, loglik, info = _linear_gaussian()
    widths = np.array([6.0, 8.0])  # box [-3, 3] x [-4, 4]: the optimum >12 sd inside
    sd = np.sqrt(np.diag(np.linalg.inv(info)))
    top = loglik(theta)
    mass, _ = integrate.dblquad(lambda b, a: math.exp(loglik(np.array([a, b])) - top),
                                theta[0] - 10 * sd[0], theta[0] + 10 * sd[0],
                                theta[1] - 10 * sd[1], theta[1] + 10 * sd[1],
                                epsabs=0.0, epsrel=1e-12)
    exact = top + math.log(mass) - math.log(widths.prod())
    assert evidence.laplace_log_evidence(top, info, widths) == pytest.approx(exact, abs=1e-8)


def test_an_optimum_on_a_bound_keeps_half_the_mass_and_a_flat_direction_costs_nothing():
    """1-D: L ~ exp(-h theta^2 / 2) on [0, w] with its maximum at the bound 0 integrates to half
    the Gaussian (exact within 1e-8); a direction the data do not pin (h w^2 < 2 pi) has Occam
    factor 1: ln Z = ln L^ (the exact value is at most that)."""
    h, w = 400.0, 2.0
    mass, _ = integrate.quad(lambda t: math.exp(-0.5 * h * t * t), 0.0, w, epsabs=0.0,
                             epsrel=1e-13)
    got = evidence.laplace_log_evidence(-3.0, np.array([[h]]), [w], [True])
    assert got == pytest.approx(-3.0 + math.log(mass / w), abs=1e-8)
    assert evidence.laplace_log_evidence(-3.0, np.array([[1.0]]), [w], [False]) == -3.0


def test_model_prior_and_posterior_sum_to_one():
    """Equal prior on the number of effects (baseline, singles, pairs), split within each size;
    the posterior is Bayes' rule on the evidences, normalised (sums to 1 within 1e-12)."""
    names = ["none", "a", "b", "a+b"]
    prior = evidence.model_prior(names)
    assert prior == pytest.approx({"none": 1 / 3, "a": 1 / 6, "b": 1 / 6, "a+b": 1 / 3})
    assert evidence.model_prior(["none", "a", "b"]) == pytest.approx(
        {"none": 0.5, "a": 0.25, "b": 0.25})
    post = evidence.posterior({"none": 0.0, "a": 2.0, "b": 30.0, "a+b": -5.0}, prior)
    assert sum(post.values()) == pytest.approx(1.0, abs=1e-12)
    assert post["a"] / post["none"] == pytest.approx(0.5 * math.exp(2.0), rel=1e-12)


def test_a_tempered_posterior_takes_the_evidence_to_the_power_one_over_t():
    """With temperature 3 the odds of two models are the prior odds times the Bayes factor to
    the 1/3: ln Z 2 against 0 at prior odds 1/2 gives 0.5 exp(2/3); T = 1 is Bayes' rule."""
    prior = evidence.model_prior(["none", "a", "b"])
    z = {"none": 0.0, "a": 2.0, "b": -4.0}
    post = evidence.posterior(z, prior, temperature=3.0)
    assert sum(post.values()) == pytest.approx(1.0, abs=1e-12)
    assert post["a"] / post["none"] == pytest.approx(0.5 * math.exp(2.0 / 3.0), rel=1e-12)
    assert evidence.posterior(z, prior, 1.0) == evidence.posterior(z, prior)


def test_presence_probabilities_sum_the_models_that_hold_a_mechanism():
    probs = {"none": 0.1, "a": 0.3, "b": 0.2, "a+b": 0.4}
    assert answer.mechanism_probabilities(probs) == pytest.approx({"a": 0.7, "b": 0.6})
    assert answer.set_probability(("a", "b"), probs) == pytest.approx(0.9)


@pytest.mark.parametrize("probs, expected", [
    ({"none": 0.02, "a": 0.96, "b": 0.02}, ("single", ("a",), "a")),
    ({"none": 0.02, "a": 0.49, "b": 0.49}, ("set", ("a", "b"), "a|b")),
    ({"none": 0.02, "a": 0.03, "b": 0.01, "a+b": 0.94}, ("pair", ("a", "b"), "a+b")),
    ({"none": 0.01, "a": 0.50, "b": 0.45, "c": 0.04}, ("set", ("a", "b"), "a|b")),
])
def test_the_answer_is_the_smallest_set_above_the_threshold(probs, expected):
    kind, members, prob, model = answer.supported(probs, 0.9)
    assert (kind, members, answer.label(kind, members)) == expected
    assert prob > 0.9 and set(members) & set(model.split("+"))


def test_no_set_when_the_baseline_holds_more_than_one_minus_the_threshold():
    assert answer.supported({"none": 0.2, "a": 0.5, "b": 0.3}, 0.9) is None


def test_evidence_temperature_is_checked():
    base = {"calibration": ["impact_I"], "evidence_temperature": 3}
    assert DiagnosisSettings.from_config(base, ["cord_damage"]).evidence_temperature == 3
    for bad in (0.5, 0, -1, 101, "warm"):
        with pytest.raises(ValueError, match=r"gap\.diagnosis\.evidence_temperature = .* "
                                             r"allowed: \[1, 100\]"):
            DiagnosisSettings.from_config({**base, "evidence_temperature": bad}, ["cord_damage"])


def test_name_probability_is_checked():
    base = {"calibration": ["impact_I"], "name_probability": 0.95}
    assert DiagnosisSettings.from_config(base, ["cord_damage"]).name_probability == 0.95
    for bad in (0.5, 1.0, 1.2, -0.1, "high"):
        with pytest.raises(ValueError, match=r"gap\.diagnosis\.name_probability = .* allowed: "
                                             r"\(0\.5, 1\)"):
            DiagnosisSettings.from_config({**base, "name_probability": bad}, ["cord_damage"])


@pytest.fixture(scope="module")
def ems_with_twin():
    """The analytic library plus ``pia_failure`` as an exact twin of cord_damage (its emulator
    with renamed parameters): two mechanisms no data can tell apart."""
    ems = library(["none", "cord_damage", "rate_extension"])
    names = ("failure_strain", "band_strain", "residual")
    for case in ("impact_I", "impact_II"):
        em = ems[("cord_damage", case)]
        it = iter(names)
        dims = tuple(Dimension(f"pia_failure.{next(it)}", d.low, d.high, d.log)
                     if d.key.startswith("cord_damage.") else d for d in em.dims)
        ems[("pia_failure", case)] = dataclasses.replace(em, dims=dims)
    return ems


def _settings(candidates):
    return DiagnosisSettings(calibration=("impact_I",), candidates=candidates, pairs=False,
                             n_starts=2, gap_threshold=0.02)


def _gates(gap=0.05, threshold=0.005):
    return answer.Gates(gap, threshold, residual_fraction=0.35, emulator_margin=1.0)


def _answer(rows, held=None, held_error=0.0, gates=None, probs=None, cause="cord_damage"):
    """decide_answer on ``rows`` (and a baseline far behind), rivals within bic_margin 10 as
    the diagnosis finds them (:func:`cordsim.gap.decision.alternatives`); ``held``: every
    model's held-out gaps, or a mapping of them by model."""
    rows = {"none": ranking_row("none", bic=100.0, calibration_rel_rms=0.05), **rows}
    def rivals(c):
        return tuple(sorted(a.model for a in decision.alternatives(c, list(rows.values()), 10.0)))
    def held_gaps(m):
        return held.get(m) if isinstance(held, dict) else held
    return answer.decide_answer(
        cause, "point reason", gates or _gates(), probs or {"none": 0.0, "cord_damage": 1.0},
        rows, held_gaps, lambda m: held_error, rivals, name_probability=0.9)


@pytest.mark.parametrize("held,named", [((0.05, 0.015), True), ((0.05, 0.02), False),
                                         ((0.05, 0.06), False), ((0.004, 0.0045), True)])
def test_a_named_cause_must_explain_the_held_out_gap_too(held, named):
    """A supported cause whose model fits the calibration is named only when it also leaves at
    most residual_fraction (35%) of the held-out gap, or the threshold where that is larger:
    0.015 of 0.05 passes, 0.02 (40%) does not, nor a held-out gap that grows; a held-out gap
    already within the threshold (0.004) cannot fail it."""
    got = _answer({"cord_damage": ranking_row("cord_damage", calibration_rel_rms=0.004)}, held)
    assert (got.label == "cord_damage") is named, got.reason
    if not named:
        assert got.label == "unexplained" and "held-out gap" in got.reason


def test_the_gates_allow_for_the_models_emulator_error():
    """A model cannot fit or predict closer than its emulator: with the calibration gap 0.02,
    threshold 0.005 and an emulator error of 0.008, a residual of 0.009 (45%) is within
    hypot(0.005, 0.008) = 0.0094 and passes; 0.010 does not. On the held-out trials the same
    with the held-out emulator error: 0.009 of 0.02 passes with an error of 0.008 there, fails
    with 0.002 (hypot 0.0054)."""
    gates = _gates(gap=0.02)
    def row(rms):
        return {"cord_damage": ranking_row("cord_damage", calibration_rel_rms=rms,
                                           emulator_error=0.008)}
    assert _answer(row(0.009), gates=gates).label == "cord_damage"
    assert _answer(row(0.010), gates=gates).label == "unexplained"
    calibrated = {"cord_damage": ranking_row("cord_damage", calibration_rel_rms=0.003)}
    assert _answer(calibrated, (0.02, 0.009), 0.008, gates).label == "cord_damage"
    assert _answer(calibrated, (0.02, 0.009), 0.002, gates).label == "unexplained"


def test_a_model_may_resolve_the_gap_on_the_held_out_trials():
    """A model that removes less of the calibration gap than its emulator's error (0.02 -> 0.004
    with an error of 0.02: its ranking row unresolved) is still named when its prediction of
    the held-out pellet removes more than its emulator's error there (0.02 -> 0.004 with
    0.005), and not when that error is 0.02 as well."""
    rows = {"cord_damage": ranking_row("cord_damage", resolved=False, calibration_rel_rms=0.004,
                                       emulator_error=0.02)}
    gates = _gates(gap=0.02)
    assert _answer(rows, (0.02, 0.004), 0.005, gates).label == "cord_damage"
    got = _answer(rows, (0.02, 0.004), 0.02, gates)
    assert got.label == "unexplained" and "removes no more" in got.reason


def test_the_answer_is_carried_by_the_most_probable_model_within_it_that_explains_the_gap():
    """P(cord_damage) = 0.95, spread over cord_damage (0.6), which fits the calibration but
    leaves 0.03 of the held-out gap 0.05, and the pair (0.35), which leaves 0.01: the answer is
    cord_damage, carried by the pair. A model outside the answer (fluid_flow, 0.05) never
    carries it, whatever it explains; with every model within failing, unexplained, and the
    reason is the most probable one's."""
    probs = {"none": 0.0, "cord_damage": 0.6, "cord_damage+fluid_flow": 0.35, "fluid_flow": 0.05}
    rows = {m: ranking_row(m, bic=b, calibration_rel_rms=0.004)
            for m, b in (("cord_damage", 0.0), ("cord_damage+fluid_flow", 5.0),
                         ("fluid_flow", 20.0))}
    assert [m for m in answer.models_within("single", ("cord_damage",), probs)] == [
        "cord_damage", "cord_damage+fluid_flow"]
    held = {"cord_damage": (0.05, 0.03), "cord_damage+fluid_flow": (0.05, 0.01),
            "fluid_flow": (0.05, 0.0), "none": (0.05, 0.05)}
    got = _answer(rows, held, probs=probs)
    assert (got.label, got.model) == ("cord_damage", "cord_damage+fluid_flow"), got.reason
    assert got.probability == pytest.approx(0.95)
    got = _answer(rows, {**held, "cord_damage+fluid_flow": (0.05, 0.02)}, probs=probs)
    assert got.label == "unexplained" and got.model is None
    assert "no model within it" in got.reason and "its model cord_damage leaves" in got.reason


def test_a_single_cause_with_rivals_in_bic_is_a_set():
    """P(cord_damage) = 1 names it alone only when every other single candidate fits the
    calibration worse by at least bic_margin (10) in BIC: pia_failure 9.9 above it joins the
    set, 10.1 above it does not; a pair rival never widens the answer."""
    probs = {"none": 0.0, "cord_damage": 1.0, "pia_failure": 0.0, "fluid_flow+pia_failure": 0.0}
    def rows(bic_pia):
        return {"cord_damage": ranking_row("cord_damage", bic=0.0, calibration_rel_rms=0.004),
                "pia_failure": ranking_row("pia_failure", bic=bic_pia),
                "fluid_flow+pia_failure": ranking_row("fluid_flow+pia_failure", bic=-5.0)}
    got = _answer(rows(9.9), probs=probs)
    assert (got.label, got.kind, got.model) == ("cord_damage|pia_failure", "set", "cord_damage")
    assert got.probability == pytest.approx(1.0) and "pia_failure fit" in got.reason
    assert _answer(rows(10.1), probs=probs).label == "cord_damage"


def test_a_clear_single_mechanism_is_named(ems_with_twin):
    """cord_damage data (softening 0.4) against cord_damage and rate_extension (which shortens
    the loading instead): the answer is cord_damage with P > 0.9, as the point decision."""
    trials = trials_from({**NOMINAL, "cord_damage.softening": 0.4}, np.random.default_rng(0))
    rep = diagnose(trials, ems_with_twin, _settings(("cord_damage", "rate_extension")))
    assert rep.cause == "cord_damage"
    assert rep.answer.label == "cord_damage" and rep.answer.kind == "single"
    assert rep.answer.probability > 0.9
    assert sum(rep.model_probabilities.values()) == pytest.approx(1.0, abs=1e-12)
    assert rep.mechanism_probabilities["cord_damage"] == pytest.approx(rep.answer.probability)


def test_two_indistinguishable_mechanisms_give_a_set(ems_with_twin):
    """The same data against cord_damage and its twin: neither is named alone (each holds about
    half), the answer is the set of both with P > 0.9, and the report says what it means."""
    trials = trials_from({**NOMINAL, "cord_damage.softening": 0.4}, np.random.default_rng(0))
    rep = diagnose(trials, ems_with_twin, _settings(("cord_damage", "pia_failure")))
    assert rep.answer.label == "cord_damage|pia_failure" and rep.answer.kind == "set"
    assert rep.answer.members == ("cord_damage", "pia_failure")
    p = rep.mechanism_probabilities
    assert max(p.values()) < 0.9 and rep.answer.probability > 0.9
    from cordsim.gap import report as gap_report
    md = gap_report.markdown(rep)
    assert "**Answer: `cord_damage|pia_failure`**" in md
    assert "One or more of cord_damage or pia_failure" in md


def test_blind_scoring_of_sets_and_wrong_single_causes():
    single = ("candidate", "cord_damage")
    assert blind.answer_outcome(*single, "cord_damage|pia_failure") == "correct_set"
    assert blind.answer_outcome(*single, "fluid_flow|pia_failure") == "wrong"
    assert blind.answer_outcome(*single, "cord_damage") == "correct"
    pair = ("combined", "cord_damage+rate_extension")
    assert blind.answer_outcome(*pair, "cord_damage|pia_failure") == "partial"
    assert blind.answer_outcome(*pair, "cord_damage|rate_extension") == "correct_set"
    assert blind.answer_outcome("none", "none", "cord_damage|pia_failure") == "wrong"
    truth = {"cord_damage": {"softening": 0.4}}
    assert blind.wrong_single(truth, "pia_failure")
    assert not blind.wrong_single(truth, "cord_damage")
    assert not blind.wrong_single(truth, "cord_damage|pia_failure")
    assert not blind.wrong_single({}, "unexplained") and not blind.wrong_single({}, "none")


def test_emulator_benchmark_draws_inside_the_bounds_and_counts_every_case(ems_with_twin):
    """Three cases (none, cord_damage, rate_extension) at one noise level: the hidden values lie
    in the effects' bounds, impact trials are sampled at 4,500 Hz, and each rule's counts
    account for every case."""
    ems = {k: v for k, v in ems_with_twin.items() if k[0] != "pia_failure"}
    settings = _settings(("cord_damage", "rate_extension"))
    rng = np.random.default_rng(1)
    case = emulator_benchmark.synthetic_case("x", "cord_damage", ems,
                                             [Case.from_key("impact_I")], settings, 0.002, 2,
                                             1e-4, rng)
    assert 0.0 <= case.effects["cord_damage"]["softening"] <= 0.6
    assert np.diff(case.trials[0].x) == pytest.approx(1 / 4500)
    rows = emulator_benchmark.run(ems, ems, {}, settings, [0.002], 3, seed=2)
    assert list(rows.truth) == ["none", "cord_damage", "rate_extension"]
    t = emulator_benchmark.table(rows)
    for _, r in t.iterrows():
        named = r.cases - r.none - r.unexplained
        assert r.correct + r.correct_set + r.partial <= r.cases and r.wrong_single <= named
