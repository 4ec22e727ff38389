"""Material fits: forward model, Eq. 6 metrics, parametrisation, and parameter recovery."""

from __future__ import annotations

import numpy as np
import xarray as xr
import pytest
from scipy.integrate import quad

from cordsim.data import experimental

from cordsim.fitting import fit as f
from cordsim.fitting.virtual_curves import virtual_curves

PRONY = [{"G": 0.033, "beta_per_s": 2.0}, {"G": 0.296, "beta_per_s": 13.0},
         {"G": 0.406, "beta_per_s": 406.0}]
CORD = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0,
        "bulk_form": "paper", "viscoelastic": {"reading": "overstress", "prony": PRONY}}
PIA = {"model": "ogden", "mu_Pa": 42e3, "alpha": 12.58, "nu": 0.49, "density_kg_m3": 1130.0,
       "bulk_form": "paper"}
RATES = [0.32, 2.83, 25.44, 77.22]
BOUNDS = {"mu": [1.0, 1e6], "alpha": [0.5, 50.0], "beta": [1e-2, 1e5], "z": [-15.0, 15.0]}
FIT = dict(initial_g=[0.25] * 3, initial_beta_per_s=[2.83, 25.44, 77.22], initial_alpha=2.0,
           bounds=BOUNDS, response=f.incompressible_response, n_steps=200, max_nfev=2000)


def with_reading(reading):
    return {**CORD, "viscoelastic": {"reading": reading, "prony": PRONY}}


def test_elastic_small_strain_modulus_is_3_mu0():
    # E = 3 mu0 = 1.5 mu alpha (docs/design.md, Materials); at 0.1% strain the secant differs by O(strain).
    ds = f.incompressible_response({**CORD, "viscoelastic": None}, 1.0, -1e-3, 10)
    secant = ds["nominal_stress"].values[-1] / ds["engineering_strain"].values[-1]
    assert secant == pytest.approx(1.5 * 209.0 * 7.52, rel=1e-2)


@pytest.mark.parametrize("reading", f.READINGS)
def test_qlv_recursion_matches_the_hereditary_integral(reading):
    # Eq. 5 by adaptive quadrature, independent of the recursion: sigma(T) =
    # int_0^T g(T - tau) d sigma_E/d tau dtau with g = g_inf + sum G_i exp(-beta_i t).
    mu, alpha, rate, final = 209.0, 7.52, 25.44, -0.4
    g_inf = 1.0 if reading == "overstress" else 1.0 - sum(t["G"] for t in PRONY)
    T = abs(final) / rate

    def dsig(tau):
        lam, dlam = 1.0 - rate * tau, -rate
        return mu * (alpha * lam ** (alpha - 1) + 0.5 * alpha * lam ** (-0.5 * alpha - 1)) * dlam

    def g(t):
        return g_inf + sum(p["G"] * np.exp(-p["beta_per_s"] * t) for p in PRONY)

    exact, _ = quad(lambda tau: g(T - tau) * dsig(tau), 0.0, T, limit=400, epsabs=1e-9)
    ds = f.incompressible_response(with_reading(reading), rate, final, 2000)
    # The recursion is exact for sigma_E linear within a step: error O(dt^2) ~ 1e-6 relative.
    assert ds["true_stress"].values[-1] == pytest.approx(exact, rel=1e-5)


def test_qlv_limits_of_the_two_readings():
    # Very fast ramp: instantaneous factor 1 + sum G (overstress) or 1 (normalized); very slow:
    # 1 and 1 - sum G. Tolerance 1e-3: residual relaxation at the ramp ends (beta*T ~ 1e-3).
    elastic = f.incompressible_response({**CORD, "viscoelastic": None}, 1.0, -0.3, 50)
    s_e = elastic["nominal_stress"].values[-1]
    g_sum = sum(t["G"] for t in PRONY)
    cases = {("overstress", 1e6): 1 + g_sum, ("overstress", 1e-5): 1.0,
             ("normalized", 1e6): 1.0, ("normalized", 1e-5): 1 - g_sum}
    for (reading, rate), factor in cases.items():
        ds = f.incompressible_response(with_reading(reading), rate, -0.3, 50)
        assert ds["nominal_stress"].values[-1] / s_e == pytest.approx(factor, rel=1e-3)


def test_r_squared_and_rmse_by_hand():
    y, m = np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.0, 4.0])
    assert f.r_squared(y, m) == pytest.approx(1 - 1 / 2)  # RSS = 1, TSS = 2
    assert f.rmse(y, m) == pytest.approx(np.sqrt(1 / 3))
    assert f.r_squared(y, y) == 1.0


def test_pooled_r_squared_and_curve_change_by_hand():
    """Two curves fitted by a model that is exact on one and 10% low on the other: the pooled
    R^2 is 1 - RSS / TSS over all six points about their common mean (hand-computed), and the
    largest curve change is 10% of that curve's peak."""
    def response(spec, rate, final, n_steps):  # stress = -k * rate * strain (a toy law)
        e = np.linspace(0.0, final, 11)
        return xr.Dataset({"engineering_strain": ("p", e),
                           "nominal_stress": ("p", spec["k"] * rate * e)})

    strain = np.array([-0.1, -0.2, -0.3])
    curves = [f.Curve(1.0, strain, strain, "a"), f.Curve(2.0, strain, 2 * strain, "b")]
    exact, low = {"k": 1.0}, {"k": 0.9}
    assert f.pooled_r_squared(response, exact, curves, 10) == pytest.approx(1.0)
    y = np.concatenate([strain, 2 * strain])
    m = np.concatenate([0.9 * strain, 1.8 * strain])
    rss, tss = np.sum((y - m) ** 2), np.sum((y - y.mean()) ** 2)  # 0.0070, 0.1750
    assert f.pooled_r_squared(response, low, curves, 10) == pytest.approx(1 - rss / tss)
    assert f.curve_change(response, exact, low, curves, 10) == pytest.approx(0.1)


def test_parametrisation_keeps_paper_constraints_everywhere_in_the_box():
    lo, hi = f.CordParameters.bounds(BOUNDS)
    rng = np.random.default_rng(0)
    for theta in rng.uniform(lo, hi, size=(500, lo.size)):
        p = f.CordParameters.decode(theta)
        g = np.array([p["G1"], p["G2"], p["G3"]])
        assert (g > 0).all() and (g <= 1).all() and g.sum() < 1
        assert p["beta1"] <= p["beta2"] <= p["beta3"]
    theta = f.CordParameters.encode(209.0, 7.52, [0.25] * 3, [77.22, 2.83, 25.44])
    assert theta[2:5] == pytest.approx([0.0, 0.0, 0.0])  # the paper's initial G_i = 0.25
    p = f.CordParameters.decode(theta)
    assert [p["beta1"], p["beta2"], p["beta3"]] == pytest.approx([2.83, 25.44, 77.22])
    with pytest.raises(ValueError, match="sum < 1"):
        f.CordParameters.encode(209.0, 7.52, [0.5, 0.3, 0.3], [1, 2, 3])


def test_model_is_aligned_to_nonuniform_data_strains():
    elastic = {**CORD, "viscoelastic": None}
    strain = np.array([-0.013, -0.05, -0.21, -0.33, -0.4])
    curve = f.Curve(1.0, strain, np.zeros_like(strain), "x")
    lam = 1 + strain
    exact = 209.0 * (lam ** 6.52 - lam ** (-4.76))  # P = mu (l^(a-1) - l^(-a/2-1))
    # 800 steps to 0.4: linear interpolation error ~ (dstrain)^2 f''/8, below 1e-4 relative.
    assert f.model_stress(f.incompressible_response, elastic, curve, 800) == \
        pytest.approx(exact, rel=1e-4)


def test_each_curve_weighs_the_same_whatever_its_scale_and_length():
    a = f.Curve(1.0, np.linspace(-0.1, -0.4, 10), np.linspace(-1, -4, 10), "a")
    b = f.Curve(1.0, np.linspace(-0.1, -0.4, 40), np.linspace(-1e3, -4e3, 40), "b")
    ra = f._weighted(a.stress * 1.1, a)
    rb = f._weighted(b.stress * 1.1, b)
    assert np.sum(ra**2) == pytest.approx(np.sum(rb**2), rel=0.02)  # 2%: grid sampling only


def test_unknown_reading_is_named():
    with pytest.raises(ValueError, match=r"reading 'viscous' is unknown; allowed"):
        f.fit_cord([f.Curve(1.0, np.array([-0.1, -0.2]), np.array([-1.0, -2.0]), "x")],
                   {**CORD, "viscoelastic": {"reading": "viscous", "prony": PRONY}}, **FIT)


def clean_curves(spec, n_points=40):
    return [f.Curve(r, s := np.linspace(-0.01, -0.4, n_points),
                    f.model_stress(f.incompressible_response, spec,
                                   f.Curve(r, s, 0 * s, "t"), 400), "virtual") for r in RATES]


@pytest.mark.parametrize("reading", f.READINGS)
def test_noise_free_recovery_of_table1(reading):
    # Truth on a 400-step ramp, fit on 200 steps: discretisation differences ~1e-5 of stress,
    # so every parameter, Prony terms included, must come back within 0.5%.
    spec = with_reading(reading)
    res = f.fit_cord(clean_curves(spec), spec, **FIT)
    truth = {"mu": 209.0, "alpha": 7.52, "G1": 0.033, "G2": 0.296, "G3": 0.406,
             "beta1": 2.0, "beta2": 13.0, "beta3": 406.0}
    assert res.params == pytest.approx(truth, rel=5e-3)
    assert min(c["r2"] for c in res.curves) > 0.99999
    assert res.r2_overall > 0.99999
    # converged by the paper's rule (curves change < 0.5%), by orders of magnitude
    assert res.convergence_curve_change < 1e-4


def test_recovery_from_noisy_virtual_curves_through_the_schema(tmp_path):
    # Virtual curves (2% noise, fixed seed) written in the experimental schema, read back and
    # validated, then fitted. (mu, alpha) are identified: within 3 Gauss-Newton standard errors
    # and within 5% / 2%. The Prony terms trade off with each other (reported, not asserted);
    # what is identified is the rate response: at an unseen rate (10 /s) and strain the fitted
    # model is within 1% of the truth (2% noise on 160 points averages down to ~0.2%).
    frames = virtual_curves(f.incompressible_response, CORD, RATES, -0.4, 40, 0.02, 7, 400)
    curves = []
    for rate, df in frames.items():
        path = tmp_path / f"virtual_{rate}.csv"
        df.to_csv(path, index=False)
        curves.append(f.Curve.from_frame(
            experimental.read_curve(path, "cord_compression"), path.name))
    assert {c.source for c in curves} == {"virtual"}
    res = f.fit_cord(curves, CORD, **FIT)
    for name, truth, cap in (("mu", 209.0, 0.05), ("alpha", 7.52, 0.02)):
        err = abs(np.log(res.params[name] / truth))
        assert err < min(3 * res.coordinate_std[f"ln_{name}"], cap), name
    fitted = f.incompressible_response(res.spec, 10.0, -0.4, 200)["nominal_stress"].values
    truth = f.incompressible_response(CORD, 10.0, -0.4, 200)["nominal_stress"].values
    assert np.max(np.abs(fitted - truth)) < 0.01 * np.max(np.abs(truth))
    assert all(c["r2"] > 0.99 for c in res.curves)
    # Table 1 as printed, read in the reading the curves came from, fits them; read in the other
    # reading (a factor 1.735 stiffer or softer) it does not: the evidence the reading leaves.
    assert all(c["r2"] > 0.99 for c in res.table1_by_reading["overstress"])
    assert all(c["r2"] < 0.5 for c in res.table1_by_reading["normalized"])
    assert res.equivalent_other_reading["viscoelastic"]["reading"] == "normalized"
    # Noise sets the floor: RMSE close to 2% of the rms stress, not far below (no overfit).
    for c, curve in zip(res.curves, curves):
        rms = np.sqrt(np.mean(curve.stress**2))
        assert 0.01 * rms < c["rmse_Pa"] < 0.03 * rms


def test_pia_recovery_from_a_noisy_virtual_tension_curve():
    # One-term Ogden to 0.05 /s tension to 20%, 2% noise on 40 points. ln mu and ln alpha
    # correlate at -0.99 here (they trade off), so each is asserted within 3 of its standard
    # errors (capped at 10% / 5%), and the curve itself within 2% of the truth.
    df = virtual_curves(f.incompressible_response, PIA, [0.05], 0.2, 40, 0.02, 3, 400)[0.05]
    curve = f.Curve(0.05, df["engineering_strain"].to_numpy(),
                    df["nominal_stress_kPa"].to_numpy() * 1e3, "virtual")
    res = f.fit_pia([curve], PIA, initial_alpha=2.0, bounds=BOUNDS,
                    response=f.incompressible_response, n_steps=200, max_nfev=500)
    for name, truth, cap in (("mu", 42e3, 0.10), ("alpha", 12.58, 0.05)):
        err = abs(np.log(res.params[name] / truth))
        assert err < min(3 * res.coordinate_std[f"ln_{name}"], cap), name
    assert res.correlation[0][1] < -0.9
    fitted = f.incompressible_response(res.spec, 0.05, 0.2, 100)["nominal_stress"].values
    truth = f.incompressible_response(PIA, 0.05, 0.2, 100)["nominal_stress"].values
    assert np.max(np.abs(fitted - truth)) < 0.02 * np.max(truth)
    assert res.curves[0]["r2"] > 0.99


def test_single_element_and_incompressible_responses_agree():
    # nu = 0.499 vs incompressible and the materials package's choice of relaxed stress measure
    # (docs/design.md, Materials: 0.3-3.6% between measures) bound the difference: 1% elastic, 5% with QLV.
    for spec, tol in (({**CORD, "viscoelastic": None}, 0.01), (CORD, 0.05)):
        a = f.single_element_response(spec, 2.83, -0.4, 200)["nominal_stress"].values
        b = f.incompressible_response(spec, 2.83, -0.4, 200)["nominal_stress"].values
        assert np.max(np.abs(a - b)) < tol * np.max(np.abs(b))


def test_rate_sweep_stacks_rates():
    ds = f.rate_sweep(f.incompressible_response, CORD, RATES, -0.4, 20)
    assert ds["nominal_stress"].dims == ("strain_rate", "step")
    assert ds["strain_rate"].values.tolist() == RATES
    assert ds["time"].sel(strain_rate=0.32).values[-1] == pytest.approx(0.4 / 0.32)
    # faster ramps are stiffer at the same strain (QLV)
    peak = -ds["nominal_stress"].isel(step=-1).values
    assert np.all(np.diff(peak) > 0)


def test_assumed_cord_strain_range_matches_the_papers_fit_statistics():
    # Eq. 6: data std = RMSE / sqrt(1 - R^2). With the reported mean RMSE (1.01 kPa) and R^2 in
    # [0.976, 0.994] the curves' own spread is 6.5-13 kPa; the Table 1 model sampled uniformly
    # over the assumed range must spread as much (else the R^2 could not have been reported).
    from cordsim.data import paper

    a = paper.load_table("assumptions").set_index("quantity")["value"]
    final = -float(a["cord_compression_final_strain"])
    rmse_paper = paper.reported_value("cord_fit_rmse_mean", "cord_all_rates")
    lo, hi = (rmse_paper / np.sqrt(1 - paper.reported_value(q, "cord_all_rates"))
              for q in ("cord_fit_r2_min", "cord_fit_r2_max"))
    spread = np.mean([np.std(f.incompressible_response(CORD, r, final, 400)["nominal_stress"])
                      for r in RATES])
    assert lo < spread < hi
    spread_40 = np.mean([np.std(f.incompressible_response(CORD, r, -0.4, 400)["nominal_stress"])
                         for r in RATES])
    assert spread_40 < 0.2 * lo  # a 40% range would be far too narrow


def _config():
    """The study configuration and its schema."""
    import yaml
    from pathlib import Path

    from cordsim.config.schema import config_schema

    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((root / "config" / "config.yaml").read_text())
    return cfg, config_schema()


def test_config_matches_the_recorded_assumptions():
    from cordsim.data import paper

    cfg, _ = _config()
    a = paper.load_table("assumptions").set_index("quantity")["value"]
    a = {k: float(a[k]) for k in ("cord_compression_final_strain", "pia_tension_final_strain",
                                  "virtual_noise_fraction")}
    se, virtual = cfg["single_element"], cfg["fitting"]["virtual"]
    assert se["cord_final_strain"] == -a["cord_compression_final_strain"]
    assert se["pia_final_strain"] == a["pia_tension_final_strain"]
    assert virtual["noise_fraction"] == a["virtual_noise_fraction"]
    assert se["cord_rates_per_s"] == RATES


@pytest.mark.parametrize("path, value, message", [
    (("fitting", "forward_model"), "lsopt", r"fitting.forward_model"),
    (("fitting", "virtual", "noise_fraction"), -0.1, r"fitting.virtual.noise_fraction = -0.1"),
    (("single_element", "readings"), ["viscous"], r"single_element.readings\[0\]"),
    (("fitting", "cord", "initial_G"), [0.5, 0.25, 0.25], r"fitting.cord.initial_G\[0\] = 0.5"),
    (("fitting", "cord", "typo"), 1, r"fitting.cord.typo: unknown key"),
])
def test_bad_fitting_values_are_named(path, value, message):
    from cordsim.config.validate import ConfigError, validate_config

    cfg, schema = _config()
    section = cfg
    for key in path[:-1]:
        section = section[key]
    section[path[-1]] = value
    with pytest.raises(ConfigError, match=message):
        validate_config(cfg, schema)


@pytest.mark.parametrize("source", ["virtual", "jannesar_0.32.csv"])
def test_figures_say_when_data_are_virtual(source):
    from cordsim.reporting.plots.materials import fig4, fig5

    sweep = f.rate_sweep(f.incompressible_response, CORD, [0.32], -0.4, 20)
    s = np.linspace(-0.02, -0.4, 10)
    curve = f.Curve(0.32, s, f.model_stress(f.incompressible_response, CORD,
                                            f.Curve(0.32, s, 0 * s, "t"), 50), source)
    fig = fig4([curve], {"overstress": sweep}, "overstress", sweep, {0.32: 0.99})
    title = fig.axes[0].get_title()
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    if source == "virtual":
        assert "VIRTUAL" in title and "virtual data 0.32 /s" in labels
        assert not any("experimental" in t for t in labels)
    else:
        assert "VIRTUAL" not in title and source in title
    pia = f.rate_sweep(f.incompressible_response, PIA, [0.05], 0.2, 20)
    tension = f.Curve(0.05, -s / 2, np.abs(curve.stress), source)
    assert ("VIRTUAL" in fig5([tension], pia, pia, [0.99]).axes[0].get_title()) == \
        (source == "virtual")


def test_the_two_readings_are_reparametrisations_of_each_other():
    # overstress (mu, G) == normalized (mu (1 + sum G), G / (1 + sum G)) for the deviatoric
    # response: identical incompressible curves (round-off), and the conversion round-trips.
    norm = f.convert_reading(CORD, "normalized")
    assert norm["mu_Pa"] == pytest.approx(209.0 * 1.735)
    assert sum(t["G"] for t in norm["viscoelastic"]["prony"]) == pytest.approx(0.735 / 1.735)
    for rate in RATES:
        a = f.incompressible_response(CORD, rate, -0.6, 100)["nominal_stress"].values
        b = f.incompressible_response(norm, rate, -0.6, 100)["nominal_stress"].values
        np.testing.assert_allclose(b, a, rtol=1e-12)
    back = f.convert_reading(norm, "overstress")
    assert back["mu_Pa"] == pytest.approx(209.0)
    assert [t["G"] for t in back["viscoelastic"]["prony"]] == pytest.approx([0.033, 0.296, 0.406])


def test_fit_through_the_single_element_model_recovers_table1():
    # Curves from the closed form (independent code), fitted with the materials package's
    # single-element response (nu = 0.499, which differs from incompressible by < 0.5% in
    # stress): mu and alpha within 2%, and the fitted single-element curves within 1% of the data.
    spec = {**CORD, "viscoelastic": {"reading": "overstress", "prony": PRONY}}
    curves = clean_curves(spec, n_points=25)
    res = f.fit_cord(curves, spec, **{**FIT, "response": f.single_element_response,
                                      "n_steps": 100, "max_nfev": 300})
    assert res.params["mu"] == pytest.approx(209.0, rel=0.02)
    assert res.params["alpha"] == pytest.approx(7.52, rel=0.02)
    for c in curves:
        y = f.model_stress(f.single_element_response, res.spec, c, 100)
        assert np.max(np.abs(y - c.stress)) < 0.01 * np.max(np.abs(c.stress))
