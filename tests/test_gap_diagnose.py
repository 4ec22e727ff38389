"""The diagnosis end to end on an analytic 'library' (no solver): trajectories from a closed-form
model whose effects change known features, so the right answer is known exactly.

Forward model (impact channel, pellet displacement): a half sine of duration T and peak A, then
the pellet leaves at the return speed. T and A come from the nuisances (cord_scale, velocity,
friction) and the pellet; cord_damage.softening stretches the unloading half by (1 + 2 s);
rate_extension.G shortens the loading by (1 - G). The other parameters of those effects do not
move the curve (identifiability must say so). Emulators are fitted on a Latin hypercube of this
model exactly as on simulation runs."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import xarray as xr
from scipy.interpolate import RBFInterpolator

from cordsim.gap import emulator, space, stats
from cordsim.gap import report as gap_report
from cordsim.gap.decision import alternatives, case_weights, model_error, noise_floor, parsimonious
from cordsim.gap.diagnose import diagnose, emulators_from_library
from cordsim.gap.diagnosis import Alternative, Diagnosis, DiagnosisSettings, RankingRow
from cordsim.gap.fit import Predictor, discretisation_key, fit_model, model_for
from cordsim.gap.library import Case
from cordsim.gap.trials import Trial
from cordsim.gap.where import gap_split

NUIS = {"friction": (0.05, 0.15), "velocity_m_s": (4.2, 4.8), "cord_scale": (0.95, 1.05)}
GRID = np.arange(0.0, 9e-3 + 1e-9, 0.05e-3)
PELLET_T = {"I": 4e-3, "II": 3.5e-3}


def forward(case: str, values: dict, mesh_error: float = 0.0) -> np.ndarray:
    """The analytic trajectory; ``mesh_error`` (a coarse mesh's error) adds that share of the
    peak as a third harmonic over the contact: a shape no parameter or nuisance makes."""
    pellet = case.split("_")[1]
    s = values.get("cord_damage.softening", 0.0)
    g = values.get("rate_extension.G", 0.0)
    t_half = 0.5 * PELLET_T[pellet] * values["cord_scale"]
    t_load = t_half * (1 - g) * (1 + values["friction"])
    t_unl = t_half * (1 + 2 * s)
    amp = values["velocity_m_s"] * 2 * t_load / np.pi
    t = GRID
    y = np.where(t < t_load, amp * np.sin(0.5 * np.pi * t / t_load),
                 amp * np.cos(0.5 * np.pi * np.minimum(t - t_load, t_unl) / t_unl))
    after = t > t_load + t_unl
    y = y + mesh_error * amp * np.sin(3 * np.pi * np.minimum(t / (t_load + t_unl), 1.0))
    return np.where(after, -amp * 0.5 * np.pi / t_unl * (t - t_load - t_unl), y)


def library(effects, n=40, seed=3):
    ems = {}
    for effect in effects:
        for case in ("impact_I", "impact_II"):
            dims = space.dimensions(effect, NUIS, "impact")
            u = space.design(dims, n if effect != "none" else 20, seed)
            points = [space.point(dims, row) for row in u]
            Y = np.vstack([forward(case, p) for p in points])
            ems[(effect, case)] = emulator.fit(dims, GRID, points, Y)
    return ems


@pytest.fixture(scope="module")
def ems():
    return library(["none", "cord_damage", "rate_extension"])


def trials_from(values: dict, rng, n=2, noise=10e-6):
    out = []
    for case in ("impact_I", "impact_II"):
        for k in range(n):
            t = np.arange(0.0, 8e-3, 1 / 4500)
            y = np.interp(t, GRID, forward(case, values)) + rng.normal(0, noise, t.size)
            stop = int(np.argmax(y)) + int(np.flatnonzero(y[np.argmax(y):] <= 0)[0]) + 1
            out.append(Trial(Case.from_key(case), str(k + 1), t[:stop], y[:stop], "virtual"))
    return out


def settings():
    return DiagnosisSettings(calibration=("impact_I",), candidates=("cord_damage",
                             "rate_extension"), pairs=False, n_starts=2, gap_threshold=0.02)


NOMINAL = {"friction": 0.1, "velocity_m_s": 4.5, "cord_scale": 1.0}


def ranking_row(model: str, bic: float = 0.0, resolved: bool = True, **fields) -> RankingRow:
    """A ranking row of ``model`` with ``bic``, ``resolved`` and ``fields``; zeros elsewhere."""
    zeros = {"k": 0, "loglik": 0.0, "n_eff": 0.0, "delta_bic": 0.0, "parameters": {},
             "discretisation": {}, "specimens": {}, "identifiability": {},
             "calibration_rel_rms": 0.0, "emulator_error": 0.0, "log_evidence": 0.0,
             "probability": 0.0}
    return RankingRow(model=model, bic=bic, resolved=resolved, **{**zeros, **fields})


def test_emulator_reproduces_the_analytic_model_off_design():
    """Thin-plate emulator of the 4-D damage space (40 runs) within 2% of the peak at 5 fresh
    points (measured ~0.5%; the kink at the phase change is what limits it)."""
    ems = library(["cord_damage"])
    dims = ems[("cord_damage", "impact_I")].dims
    pts = [space.point(dims, u) for u in space.design(dims, 5, 99)]
    val = emulator.validate(ems[("cord_damage", "impact_I")], pts,
                            np.vstack([forward("impact_I", p) for p in pts]))
    assert val.rms_rel < 0.02


def test_leave_one_out_is_exact_on_a_linear_response_and_pessimistic_on_the_analytic_one():
    """A thin-plate spline with a linear tail reproduces a linear curve field exactly, so each
    left-out run is predicted to round-off. On the analytic damage model the leave-one-out
    error bounds the error at 200 fresh points from above (each refit has one run fewer, and a
    left-out corner run is extrapolated), within a factor 2.5 (measured 1.4 at 20 runs, 1.5 at
    40), and falls as the library grows."""
    dims = space.dimensions("cord_damage", NUIS, "impact")
    u = space.design(dims, 12, 4)
    points = [space.point(dims, row) for row in u]
    Y = (1.0 + u @ np.arange(1.0, len(dims) + 1.0))[:, None] * np.linspace(0.0, 1.0, 7)
    loo = emulator.cross_validate(dims, np.arange(7.0), points, Y)
    assert loo.n_runs == 12 and loo.max_rel < 1e-9
    fresh = [space.point(dims, row) for row in space.design(dims, 200, 99)]
    y_fresh = np.vstack([forward("impact_I", p) for p in fresh])
    errors = []
    for n in (20, 40):
        points = [space.point(dims, row) for row in space.design(dims, n, 3)]
        Y = np.vstack([forward("impact_I", p) for p in points])
        loo = emulator.cross_validate(dims, GRID, points, Y).rms_rel
        val = emulator.validate(emulator.fit(dims, GRID, points, Y), fresh, y_fresh).rms_rel
        assert val <= loo <= 2.5 * val
        errors.append(loo)
    assert errors[1] < errors[0]
    with pytest.raises(ValueError, match="need >= 2"):
        emulator.cross_validate(dims, GRID, points[:1], Y[:1])


def test_leave_one_out_residuals_in_closed_form_equal_the_refits():
    """Rippa's identity: the spline's leave-one-out residuals from one solve equal those of n
    explicit refits (SciPy's RBFInterpolator on the other runs), with and without smoothing, to
    round-off (measured 2e-15 of a residual scale of 0.6)."""
    rng = np.random.default_rng(1)
    U = rng.random((12, 3))
    Y = np.column_stack([np.sin(3 * U[:, 0]) + U[:, 1] ** 2, np.exp(U[:, 2]) * U[:, 0]])
    for smoothing in (0.0, 1e-3):
        refits = np.array([Y[i] - RBFInterpolator(np.delete(U, i, 0), np.delete(Y, i, 0),
                                                  kernel="thin_plate_spline", degree=1,
                                                  smoothing=smoothing)(U[i:i + 1])[0]
                           for i in range(len(U))])
        assert emulator.loo_residuals(U, Y, smoothing) == pytest.approx(refits, abs=1e-12)


def test_anisotropic_scales_follow_a_switch_along_one_parameter():
    """A response that switches sharply along one parameter (tanh over 0.05 of the failure
    strain's range, like pia tearing at its onset), mildly linear in two others and flat in the
    fourth, 24 runs: the chosen scales stretch the switching dimension most and shrink the flat
    one to the grid's end; at 300 fresh points the error is at least 3x below the isotropic
    spline's (measured 0.062 against 0.294 of the peak), and the leave-one-out error, selection
    repeated for every left-out run, is within a factor 1.5 of it (measured 0.055)."""
    t = np.linspace(0.0, 1.0, 50)

    def switch(u):
        return (np.tanh((0.6 - u[:, 1]) / 0.05)[:, None] * np.sin(np.pi * t)
                + (0.3 * u[:, 0] + 0.2 * u[:, 2])[:, None] * t)

    dims = space.dimensions("pia_failure", {"velocity_m_s": (4.2, 4.8)}, "impact")
    u, fresh = space.design(dims, 24, 5), space.design(dims, 300, 77)
    points, fresh_points = ([space.point(dims, r) for r in v] for v in (u, fresh))
    em = emulator.fit(dims, t, points, switch(u), anisotropic=True)
    assert np.argmax(em.scales) == 1 and em.scales[3] == emulator.SCALE_GRID[0]
    val = emulator.validate(em, fresh_points, switch(fresh)).rms_rel
    loo = emulator.cross_validate(dims, t, points, switch(u), anisotropic=True).rms_rel
    assert loo == pytest.approx(val, rel=0.5)
    isotropic = emulator.fit(dims, t, points, switch(u))
    assert np.all(isotropic.scales == 1.0)
    assert 3 * val < emulator.validate(isotropic, fresh_points, switch(fresh)).rms_rel


def test_diagnosis_finds_the_true_effect_and_its_value(ems):
    """Data from cord_damage (softening 0.4): the winner is cord_damage, the fitted softening
    within 0.05 of 0.4 (12% of its 0-0.6 range; the emulator's error sets it), the two
    parameters that do not move the curve far less certain than it: the energy scale flagged
    not identifiable, beta's standard error over 20 times the softening's (measured 31 times:
    0.21 of its range, pinned only by the emulator's spurious slope near its bound), and the
    held-out pellet's gap shrinks by more than half."""
    rng = np.random.default_rng(0)
    truth = {**NOMINAL, "cord_damage.softening": 0.4}
    rep = diagnose(trials_from(truth, rng), ems, settings())
    assert rep.cause == "cord_damage", rep.cause_reason
    top = rep.ranking[0]
    assert top.model == "cord_damage"
    assert top.parameters["cord_damage.softening"] == pytest.approx(0.4, abs=0.05)
    ident = top.identifiability
    assert ident["cord_damage.softening"].identifiable
    assert not ident["cord_damage.energy_scale_Pa"].identifiable
    assert (ident["cord_damage.beta"].rel_std_error
            > 20 * ident["cord_damage.softening"].rel_std_error)
    s = rep.shrinkage
    assert s.after.held_out.total_rel_rms < 0.5 * s.before.held_out.total_rel_rms
    # where: the gap is in the unloading, not the loading
    phases = rep.where.channels["impact"].phases
    assert phases["unloading"].share > phases["loading"].share
    # rate_extension shortens the loading instead: no alternative to the named cause
    assert rep.alternatives == ()
    assert "not told apart" not in gap_report.markdown(rep)
    rep = dataclasses.replace(rep, alternatives=(Alternative("rate_extension", 3.0, True),))
    assert ("not told apart from it by these data: `rate_extension` (delta BIC +3.0, resolves "
            "the gap)") in gap_report.markdown(rep)


def test_the_json_form_reads_back_as_the_same_report(ems, tmp_path):
    """gap_report.json read back (what the workflow's scoring and confirmation read) is the
    report less its curves: the same JSON form and the same Markdown, for a report with
    held-out cases and one without."""
    trials = trials_from({**NOMINAL, "cord_damage.softening": 0.4}, np.random.default_rng(0))
    for s in (settings(), dataclasses.replace(settings(), calibration=("impact_I", "impact_II"))):
        rep = diagnose(trials, ems, s)
        gap_report.write(rep, tmp_path)
        back = gap_report.read(tmp_path / "gap_report.json")
        assert back.curves is None and back == rep
        assert json.dumps(back.to_dict(), sort_keys=True) == json.dumps(rep.to_dict(),
                                                                        sort_keys=True)
        assert gap_report.markdown(back) == (tmp_path / "gap_report.md").read_text()
        assert back == Diagnosis.from_dict(json.loads(json.dumps(rep.to_dict())))


def test_no_gap_gives_none(ems):
    """Baseline data (nominal nuisances): cause none."""
    rep = diagnose(trials_from(NOMINAL, np.random.default_rng(1)), ems, settings())
    assert rep.cause == "none", rep.cause_reason


def test_an_effect_outside_the_list_is_unexplained(ems):
    """Data whose peak is 30% higher at the same timing (no candidate changes the amplitude
    alone; velocity is bounded to +-7%): unexplained."""
    rng = np.random.default_rng(2)
    trials = [Trial(t.case, t.trial, t.x, 1.3 * t.y, t.source)
              for t in trials_from(NOMINAL, rng)]
    rep = diagnose(trials, ems, settings())
    assert rep.cause == "unexplained", rep.cause_reason


def test_bad_settings_name_the_key():
    with pytest.raises(ValueError, match="gap_threshold"):
        DiagnosisSettings(calibration=("impact_I",), candidates=(), gap_threshold=2.0)
    with pytest.raises(ValueError, match="effect 'magic'"):
        DiagnosisSettings(calibration=("impact_I",), candidates=("magic",))
    with pytest.raises(ValueError, match=r"gap_decision = 'channel'.*'per_channel'"):
        DiagnosisSettings(calibration=("impact_I",), candidates=(), gap_decision="channel")


def test_thin_library_falls_back_to_an_interpolating_linear_basis():
    """Fewer runs than d + 2 (4 runs, 6 dimensions): a linear RBF with a constant tail, still
    exact on its runs (1e-12 of the peak; the solve is well conditioned at 4 points)."""
    dims = space.dimensions("cord_damage", NUIS, "impact")
    points = [space.point(dims, u) for u in space.design(dims, 4, 1)]
    Y = np.vstack([forward("impact_I", p) for p in points])
    em = emulator.fit(dims, GRID, points, Y)
    assert em.kind == "linear"
    np.testing.assert_allclose(em.predict(points[2]), Y[2], atol=1e-12 * np.abs(Y).max())


def test_held_out_cases_get_their_own_specimen_nuisances(ems):
    """No effect, but pellet I's specimens were hit at 4.7 m/s and pellet II's at 4.3: the
    velocity fitted on pellet I does not transfer (the effect parameters are what transfers), so
    each held-out case's nuisances are refitted. Its gap is then at the level of the noise and
    the emulator error (< 1% of the peak); at pellet I's velocity it is 6.4%."""
    rng = np.random.default_rng(1)
    data = [t for t in trials_from({**NOMINAL, "velocity_m_s": 4.7}, rng)
            if t.case.key == "impact_I"]
    data += [t for t in trials_from({**NOMINAL, "velocity_m_s": 4.3}, rng)
             if t.case.key == "impact_II"]
    rep = diagnose(data, ems, settings())
    assert rep.cause == "none", rep.cause_reason
    assert rep.shrinkage.before.held_out.total_rel_rms < 0.01


def test_the_discretisation_mode_keeps_a_coarse_library_from_inventing_an_effect():
    """The library's 'mesh' adds a 6% error over the contact and its refinement 2.7% (an h^2
    error at 2/3 of the size); the data are the converged model (no error). Without the mode the
    coarse baseline misses the data by more than the 2% threshold (measured 3.0%) and the
    diagnosis reports a gap; with it the baseline fits to the noise (0.1%): cause none, and the
    amplitude is the extrapolation's 1 / (1 - 4/9) = 1.8 within the emulator's error (0.05;
    measured 1.802). Data with damage (softening 0.4) still give cord_damage at its value
    within 0.05 (measured 0.377; the damage runs' own mesh error is stretched with their
    unloading, so the baseline's mode removes it only in part) and a held-out gap below 1%.
    That value leans on the isotropic emulator's own error, 9% of the peak at the point it
    fits: with anisotropic emulators (0.4% there) the softening comes out 0.295, the stretched
    mesh error being a shape no parameter holds (docs/notes/2026-12-gap-runs.md, "A sixth run")."""
    coarse, fine = 0.06, 0.06 * 4 / 9

    def runs(effect, error, n, seed, design):
        out = {}
        for case in ("impact_I", "impact_II"):
            dims = space.dimensions(effect, NUIS, "impact")
            for k, u in enumerate(space.design(dims, n, seed)):
                p = space.point(dims, u)
                out[f"{effect}__{case}__{design}_{k:03d}"] = xr.Dataset(
                    {"y": ("x", forward(case, p, error))}, coords={"x": GRID},
                    attrs={"point": json.dumps(p)})
        return out

    lib = {**runs("none", coarse, 20, 3, "d"), **runs("refined", fine, 20, 3, "d"),
           **runs("cord_damage", coarse, 40, 3, "d"),
           **runs("rate_extension", coarse, 40, 3, "d")}
    with_mode, checks = emulators_from_library(lib, NUIS)
    assert ("refined", "impact_I") in with_mode and "refined/impact_I" not in checks
    without = {k: v for k, v in with_mode.items() if k[0] != "refined"}
    converged = trials_from(NOMINAL, np.random.default_rng(1))
    rep = diagnose(converged, without, settings())
    assert rep.cause != "none"
    assert rep.shrinkage.before.calibration.total_rel_rms > 0.02
    rep = diagnose(converged, with_mode, settings())
    assert rep.cause == "none", rep.cause_reason
    base = next(r for r in rep.ranking if r.model == "none")
    assert base.discretisation[discretisation_key("impact")] == pytest.approx(1.8, abs=0.05)
    damaged = trials_from({**NOMINAL, "cord_damage.softening": 0.4}, np.random.default_rng(0))
    rep = diagnose(damaged, with_mode, settings())
    assert rep.cause == "cord_damage", rep.cause_reason
    assert rep.ranking[0].parameters["cord_damage.softening"] == pytest.approx(0.4, abs=0.05)
    assert rep.shrinkage.after.held_out.total_rel_rms < 0.01


def test_each_channel_has_its_own_discretisation_amplitude():
    """Impact and indentation have their own library and refinement meshes, so their modes
    converge at different amplitudes (1 / (1 - r^-2): 3.3 for 1.2 -> 1.0 mm, 4.3 for 0.8 ->
    0.7 mm): a model fits one amplitude per channel, and each scales only its own channel's
    mode. Emulators of constant curves (baseline 1 and 10, modes 0.1 and 0.5), so every curve is
    exact."""
    def constant(channel, level, n=6):
        dims = space.dimensions("none", NUIS, channel)
        points = [space.point(dims, u) for u in space.design(dims, n, 0)]
        return emulator.fit(dims, GRID, points, np.full((n, GRID.size), level))

    ems = {("none", "impact_I"): constant("impact", 1.0),
           ("refined", "impact_I"): constant("impact", 0.1),
           ("none", "indentation_r50"): constant("indentation", 10.0),
           ("refined", "indentation_r50"): constant("indentation", 0.5)}
    pred = Predictor(model_for("none"), ems, (0.0, 5.0))
    keys = {d.key: (d.low, d.high) for d in pred.dims}
    a_imp, a_ind = discretisation_key("impact"), discretisation_key("indentation")
    assert keys[a_imp] == keys[a_ind] == (0.0, 5.0)
    values = {**NOMINAL, a_imp: 3.3, a_ind: 4.3}
    np.testing.assert_allclose(pred.curve("impact_I", values)[1], 1.0 + 3.3 * 0.1, rtol=1e-9)
    np.testing.assert_allclose(pred.curve("indentation_r50", values)[1], 10.0 + 4.3 * 0.5,
                               rtol=1e-9)
    other = {**values, a_ind: 0.0}  # the indentation amplitude leaves the impact curve alone
    np.testing.assert_array_equal(pred.curve("impact_I", other)[1],
                                  pred.curve("impact_I", values)[1])


def test_a_model_has_only_the_parameters_its_data_can_see(ems):
    """A library holding both channels, data of one: the model fitted to impact data has no
    indentation amplitude, the one fitted to indentation data no impact velocity (each would be
    a parameter that moves no residual, so unidentified and a free point of BIC's penalty). A
    case outside the fitted ones whose channel has no amplitude is predicted on the library
    mesh: its curve is the baseline's."""
    def constant(channel, level, n=6):
        dims = space.dimensions("none", NUIS, channel)
        points = [space.point(dims, u) for u in space.design(dims, n, 0)]
        return emulator.fit(dims, GRID, points, np.full((n, GRID.size), level))

    both = {**ems, ("refined", "impact_I"): constant("impact", 0.1),
            ("none", "indentation_r50"): constant("indentation", 10.0),
            ("refined", "indentation_r50"): constant("indentation", 0.5)}
    a_imp, a_ind = discretisation_key("impact"), discretisation_key("indentation")
    impact_only = Predictor(model_for("none"), both, (0.0, 5.0), frozenset({"impact_I"}))
    assert {d.key for d in impact_only.dims} == {*NUIS, a_imp}
    np.testing.assert_array_equal(impact_only.curve("indentation_r50", NOMINAL)[1], 10.0)
    indentation_only = Predictor(model_for("none"), both, (0.0, 5.0),
                                 frozenset({"indentation_r50"}))
    assert {d.key for d in indentation_only.dims} == {"friction", "cord_scale", a_ind}

    data = trials_from({**NOMINAL, "cord_damage.softening": 0.4}, np.random.default_rng(0))
    rep = diagnose(data, both, settings())
    for row in rep.ranking:
        assert a_ind not in row.discretisation and a_ind not in row.identifiability, row.model
        assert a_imp in row.discretisation, row.model
    assert rep.cause == "cord_damage", rep.cause_reason


def test_noisy_data_need_a_gap_above_their_own_noise(ems):
    """Baseline data with 100 um noise (1.6% of the ~6 mm peak, ten times the suites'): the
    baseline misses by the noise itself, above a 0.5% gap_threshold, so the noise would be
    read as a gap; with noise_multiple 2 the threshold is twice the noise floor estimated from
    the data and the cause is none. The estimate from the 76 samples of the four trials
    scatters: over 200 seeds its ratio to the true noise is 1.05 +- 0.19 (0.63-1.56), so it is
    checked to within 40% (about two standard deviations); this seed's is 1.14."""
    data = trials_from(NOMINAL, np.random.default_rng(4), noise=100e-6)
    cal = [t for t in data if t.case.key == "impact_I"]
    true_rel = 100e-6 / max(float(np.max(np.abs(t.y))) for t in cal)
    strict = dataclasses.replace(settings(), gap_threshold=0.005)
    rep = diagnose(data, ems, strict)
    assert rep.shrinkage.before.calibration.total_rel_rms > 0.01
    assert rep.cause != "none"
    assert rep.threshold.noise_floor == pytest.approx(true_rel, rel=0.4)
    rep = diagnose(data, ems, dataclasses.replace(strict, noise_multiple=2.0))
    assert rep.threshold.applied == pytest.approx(2.0 * rep.threshold.noise_floor)
    assert rep.cause == "none", rep.cause_reason


def test_a_candidate_is_named_only_when_it_removes_more_than_its_emulator_error(ems):
    """Damage data (softening 0.4; the baseline misses by ~28% of the peak): with cord_damage's
    emulator checked at 1% leave-one-out error it is named; were that error 50%, the 28% it
    removes would be within what the emulator alone could fake, so it is not resolved and
    nothing else explains the gap: unexplained. A pair's error is the root sum of squares of
    its effects' errors; over two calibration channels each effect's is weighted as the gap
    weights them, half each: 3% and 1% give sqrt(0.5 x 9 + 0.5 x 1) % = 2.24%, not the larger
    3%."""
    def checks(err):
        return {"cord_damage/impact_I": {"loo_rms_rel": err, "rms_rel": 0.0},
                "cord_damage/impact_II": {"loo_rms_rel": 0.9, "rms_rel": 0.0},  # held out
                "cord_damage/indentation_r50": {"loo_rms_rel": 0.01, "rms_rel": 0.0},
                "rate_extension/impact_I": {"loo_rms_rel": None, "rms_rel": 0.02}}
    data = trials_from({**NOMINAL, "cord_damage.softening": 0.4}, np.random.default_rng(0))
    rep = diagnose(data, ems, settings(), checks(0.01))
    assert rep.cause == "cord_damage", rep.cause_reason
    rep = diagnose(data, ems, settings(), checks(0.5))
    assert rep.cause == "unexplained", rep.cause_reason
    row = next(r for r in rep.ranking if r.model == "cord_damage")
    assert row.emulator_error == 0.5 and not row.resolved
    assert model_error("cord_damage+rate_extension", {"impact_I": 1.0}, checks(0.03)) == \
        pytest.approx(np.hypot(0.03, 0.02))
    assert model_error("none", {"impact_I": 1.0}, checks(0.03)) == 0.0
    assert model_error("cord_damage", {"impact_I": 0.5, "indentation_r50": 0.5},
                       checks(0.03)) == pytest.approx(np.sqrt(5e-4))


def two_channel_trials(n_impact: int, n_indentation: int) -> list[Trial]:
    """An impact trial (unit peak) and an indentation curve (peak 2 N) of the given lengths."""
    t = np.linspace(0.0, 6e-3, n_impact)
    c = np.linspace(0.01, 0.72, n_indentation)
    return [Trial(Case.from_key("impact_I"), "1", t, np.sin(np.pi * t / 6e-3), "virtual"),
            Trial(Case.from_key("indentation_r50"), "1", c, 2.0 * c ** 2 / 0.72 ** 2, "virtual")]


def test_the_gap_weights_channels_equally_however_densely_they_are_sampled():
    """A 2% gap (residual 0.02 x the peak, 31 samples) on the impact trial and none on the
    indentation curve: the total is 2% / sqrt(2) = 1.41% whether the curve has 20 or 200
    samples (pooled by samples, 200 would dilute it to 0.54%); the shares are 1 and 0 and the
    case weights half each, split by samples within a channel. The noise floor weights the
    channels alike: noise on the impact trial only gives its level over sqrt(2)."""
    noise = np.random.default_rng(3).normal(0.0, 0.01, 31)
    for n_ind in (20, 200):
        trials = two_channel_trials(31, n_ind)
        noisy = dataclasses.replace(trials[0], y=trials[0].y + noise)
        level = stats.noise_sd(noisy.y) / np.max(np.abs(noisy.y))
        assert noise_floor([noisy, trials[1]], [noisy, trials[1]]) == pytest.approx(
            level / np.sqrt(2.0), rel=1e-6)
        res = {trials[0].name: np.full(31, 0.02), trials[1].name: np.zeros(n_ind)}
        g = gap_split(trials, res, 0.6)
        assert g.total_rel_rms == pytest.approx(0.02 / np.sqrt(2.0))
        assert g.channels["impact"].share == pytest.approx(1.0)
        assert g.channels["impact"].rel_rms == pytest.approx(0.02)
        assert g.channels["indentation"].share == 0.0
        assert case_weights(trials, res) == {"impact_I": 0.5, "indentation_r50": 0.5}
    second = Trial(Case.from_key("impact_II"), "1", trials[0].x[:10], trials[0].y[:10], "virtual")
    res[second.name] = np.zeros(10)
    assert case_weights([*trials, second], res) == pytest.approx(
        {"impact_I": 0.5 * 31 / 41, "impact_II": 0.5 * 10 / 41, "indentation_r50": 0.5})


def test_alternatives_are_the_single_candidates_within_the_bic_margin():
    """Named c (BIC -48): b within 10 (-40) and a below it (-50, unresolved) are alternatives,
    best first, with their BIC differences; pairs, the baseline and d (-30) are not."""
    row = ranking_row
    rows = [row("a", -50.0, resolved=False), row("a+c", -49.0), row("c", -48.0),
            row("b", -40.0), row("d", -30.0), row("none", 0.0, resolved=False)]
    alts = alternatives("c", rows, 10.0)
    assert alts == (Alternative("a", -2.0, False), Alternative("b", 8.0, True))
    assert alternatives("c", rows, 5.0) == alts[:1]


def test_a_pair_must_beat_its_best_member_by_the_pair_margin():
    """The pair a+b is 4 BIC units better than a alone: with pair_margin 10 a is chosen, with 0
    (off) or 3 the pair; an unresolved member is never chosen, nor a model outside the pair."""
    row = ranking_row
    rows = [row("a+b", -50.0), row("c", -48.0), row("a", -46.0), row("b", -20.0)]
    assert parsimonious(rows[0], rows, 10.0).model == "a"
    assert parsimonious(rows[0], rows, 3.0).model == "a+b"
    assert parsimonious(rows[0], rows, 0.0).model == "a+b"
    rows[2] = row("a", -46.0, resolved=False)
    assert parsimonious(rows[0], rows, 10.0).model == "a+b"
    assert parsimonious(rows[1], rows, 10.0).model == "c"
    assert parsimonious(None, rows, 10.0) is None


COMPRESSION = np.linspace(0.0, 0.72, 73)


def indentation_curve(values: dict) -> np.ndarray:
    """An analytic indentation force (2 N peak, scaled by cord_scale) that no effect moves."""
    return 2.0 * values["cord_scale"] * (COMPRESSION / 0.72) ** 2


def test_per_channel_decision_reads_the_gap_where_it_lies():
    """Damage (softening 0.06) misses the impact trajectory by 0.97% and leaves the indentation
    curve (0.15% noise) alone, at 0.16%: pooled with equal channel weights the gap is 0.70%
    (sqrt((0.97^2 + 0.16^2) / 2)), below a 0.8% threshold, so the diagnosis says none; decided
    per channel, the impact gap is above it and cord_damage, which fits the impact trials to
    0.15%, is named. On impact trials alone the two decisions are the same. (Each impact
    specimen's own cross-section scale, allowed 25% beyond its range, absorbs part of the
    damage: at softening 0.03 the gap is below 0.3%.)"""
    ems = library(["none", "cord_damage"])
    for effect in ("none", "cord_damage"):
        dims = space.dimensions(effect, NUIS, "indentation")
        points = [space.point(dims, u) for u in space.design(dims, 20, 3)]
        ems[(effect, "indentation_r50")] = emulator.fit(
            dims, COMPRESSION, points, np.vstack([indentation_curve(p) for p in points]))
    rng = np.random.default_rng(5)
    data = trials_from({**NOMINAL, "cord_damage.softening": 0.06}, rng)
    c = COMPRESSION[1:]
    data.append(Trial(Case.from_key("indentation_r50"), "1", c,
                      np.interp(c, COMPRESSION, indentation_curve(NOMINAL))
                      + rng.normal(0.0, 0.003, c.size), "virtual"))
    pooled = DiagnosisSettings(calibration=("impact_I", "indentation_r50"),
                               candidates=("cord_damage",), pairs=False, n_starts=2,
                               gap_threshold=0.008)
    rep = diagnose(data, ems, pooled)
    gaps = {ch: v.gap for ch, v in rep.threshold.channels.items()}
    assert gaps["impact"] == pytest.approx(0.0097, abs=0.001)
    assert gaps["indentation"] == pytest.approx(0.0016, abs=0.0005)
    assert rep.scopes["impact+indentation"].gap == pytest.approx(
        np.sqrt((gaps["impact"] ** 2 + gaps["indentation"] ** 2) / 2), rel=1e-9)
    assert rep.cause == "none", rep.cause_reason
    rep = diagnose(data, ems, dataclasses.replace(pooled, gap_decision="per_channel"))
    assert rep.cause == "cord_damage", rep.cause_reason
    assert rep.decision_channels == ("impact",)
    assert rep.scopes["impact"].gap == pytest.approx(gaps["impact"], rel=1e-9)
    assert rep.ranking[0].calibration_rel_rms < 0.35 * gaps["impact"]
    impact_only = [t for t in data if t.case.channel == "impact"]
    one = dataclasses.replace(pooled, calibration=("impact_I",))
    a, b = (diagnose(impact_only, ems, dataclasses.replace(one, gap_decision=d))
            for d in ("pooled", "per_channel"))
    assert a.cause == b.cause and a.ranking == b.ranking


def test_the_report_gives_the_papers_numbers_before_and_after(ems):
    """The Markdown report's last table: per pellet, the number of trials, the experiment's
    unloading duration and the two models' (ms, share of the experiment's), the maximum
    deformation (mm) and CORA, from the report's case metrics, each mean with the half-width of
    its 95% interval over the two trials."""
    rep = diagnose(trials_from({**NOMINAL, "cord_damage.softening": 0.4},
                               np.random.default_rng(0)), ems, settings())
    text = gap_report.markdown(rep).split("## In the paper's terms (baseline -> cord_damage")[1]
    rows = [ln for ln in text.splitlines() if ln.startswith("| impact_")]
    assert [r.split(" | ")[0] for r in rows] == ["| impact_I", "| impact_II"]
    b, a = rep.where.cases["impact_II"], rep.after.cases["impact_II"]
    exp = b.mean.durations.unloading_experiment_s
    ci_b, ci_a = b.ci95, a.ci95
    cells = rows[1].split(" | ")
    assert cells[1] == "2" and b.n_trials == 2
    assert cells[2] == f"{1e3 * exp:.2f} +- {1e3 * ci_b.durations.unloading_experiment_s:.2f}"
    model = a.mean.durations.unloading_model_s
    assert cells[4] == (f"{1e3 * model:.2f} +- {1e3 * ci_a.durations.unloading_model_s:.2f} "
                        f"({100 * model / exp:.0f}%)")
    assert cells[5] == (f"{1e3 * b.mean.peak_experiment:.3f} +- "
                        f"{1e3 * ci_b.peak_experiment:.3f}")
    # the two trials differ only by their noise: the experiment's peak interval is of its size
    assert 0 < ci_b.peak_experiment < 1e-4


def test_mean_interval_is_students_t_over_the_finite_values():
    """Half-width t(0.975, n - 1) s / sqrt(n): for 1, 2, 3 (s = 1) 4.3027 / sqrt(3); NaN
    entries are left out, and one finite value gives no interval."""
    from cordsim.gap.where import mean_interval
    assert mean_interval([1.0, 2.0, 3.0, float("nan")]) == pytest.approx(4.302653 / np.sqrt(3),
                                                                          rel=1e-6)
    assert mean_interval([1.0, float("nan")]) is None


def test_a_measured_velocity_holds_the_specimen_within_two_sd_of_it(ems):
    """A trial file that gives its impact velocity: the fit keeps that specimen's velocity
    within 2 velocity_sd of the measurement (4.6 +- 0.02 m/s here, though the curve was made at
    4.5), the other trial's stays free (fitted near its true 4.5), and a bad sd is refused."""
    trials = trials_from(NOMINAL, np.random.default_rng(3))
    cal = [t for t in trials if t.case.key == "impact_I"]
    cal[0] = dataclasses.replace(cal[0], velocity=4.6)
    pred = Predictor(model_for("none"), ems, (0.0, 3.0), frozenset({"impact_I"}))
    fit = fit_model(pred, cal, 0.5e-3, n_starts=1, specimen_margin=0.25, velocity_sd=0.01)
    measured, free = (fit.values_for(t.name)["velocity_m_s"] for t in cal)
    assert 4.58 - 1e-9 <= measured <= 4.62 + 1e-9
    assert free == pytest.approx(4.5, abs=0.02)
    with pytest.raises(ValueError, match=r"velocity_sd_m_s = 0 is out of range; allowed: \(0, 1\]"):
        DiagnosisSettings(calibration=("impact_I",), candidates=(), velocity_sd=0)
