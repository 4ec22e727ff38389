"""Verification of the semi-analytic uniaxial-stress response (cordsim.materials.uniaxial)."""

from __future__ import annotations

import numpy as np
import pytest

from cordsim.materials import build
from cordsim.materials.uniaxial import uniaxial_response, uniaxial_response_incompressible_ogden

PRONY = [{"G": 0.033, "beta_per_s": 2.0}, {"G": 0.296, "beta_per_s": 13.0},
         {"G": 0.406, "beta_per_s": 406.0}]
SUM_G = 0.033 + 0.296 + 0.406


def ogden(mu=209.0, alpha=7.52, nu=0.4999, reading=None):
    spec = {"model": "ogden", "mu_Pa": mu, "alpha": alpha, "nu": nu, "density_kg_m3": 1040.0}
    if reading is not None:
        spec["viscoelastic"] = {"reading": reading, "prony": PRONY}
    return build(spec, "materials.test")


def _max_rel_error(ds, mu, alpha, scale=1.0, first=1):
    """Largest relative difference to ``scale`` x the closed form, from step ``first`` on."""
    closed = scale * uniaxial_response_incompressible_ogden(mu, alpha, ds.stretch.values[first:])
    return np.max(np.abs(ds.nominal_stress.values[first:] / closed - 1.0))


@pytest.mark.parametrize("mu, alpha, final_strain", [
    (209.0, 7.52, -0.5),  # cord, compression
    (42e3, 12.58, 0.25),  # pia, tension
])
def test_incompressible_limit_matches_closed_form(mu, alpha, final_strain):
    """nu -> 0.5: the compressible response tends to P = mu (l^(a-1) - l^(-a/2-1)) at first order
    in (1 - 2 nu) (the volumetric compliance mu0 / K ~ (1 - 2 nu)): at nu = 0.4999 the error must be
    < 1e-3 (measured 3e-4), and tenfold smaller (within 20 %) than at nu = 0.499."""
    errors = [_max_rel_error(uniaxial_response(ogden(mu, alpha, nu), 1.0, final_strain), mu, alpha)
              for nu in (0.499, 0.4999)]
    assert errors[1] < 1e-3
    assert errors[0] / errors[1] == pytest.approx(10.0, rel=0.2)


def test_closed_form_is_eq1_at_unit_jacobian():
    """The closed form follows from Eq. 1: at J = 1 (F = diag(l, l^-1/2, l^-1/2)) the decoupled
    law's deviatoric stress is the incompressible one, so sigma_xx - sigma_yy = l P exactly
    (the pressure cancels in the difference); round-off tolerance."""
    material = ogden()
    lam = np.array([0.5, 0.8, 0.99, 1.01, 1.3])
    for l, P in zip(lam, uniaxial_response_incompressible_ogden(209.0, 7.52, lam)):
        sigma, _, _ = material.kernel(material.params, material.new_state(1), 0,
                                      np.diag([l, l**-0.5, l**-0.5]), 1.0)
        assert sigma[0] - sigma[1] == pytest.approx(l * P, rel=1e-9)


def test_lateral_stress_vanishes():
    """Re-evaluating the kernel at the returned (l, lt, lt): the lateral Cauchy stress is zero to
    the iteration's round-off (bulk modulus x 1e-13 in lt), far below 1e-9 of the axial stress."""
    material = ogden(nu=0.499)
    ds = uniaxial_response(material, 2.83, -0.5, n_steps=50)
    for lam, lat, true in zip(ds.stretch.values, ds.lateral_stretch.values, ds.true_stress.values):
        F = np.diag([lam, lat, lat])
        sigma, _, _ = material.kernel(material.params, material.new_state(1), 0, F, 1.0)
        assert sigma[0] == pytest.approx(true, rel=1e-12, abs=1e-12)
        assert abs(sigma[1]) < 1e-9 * abs(ds.true_stress.values).max()
        assert sigma[2] == pytest.approx(sigma[1], abs=1e-9 * abs(ds.true_stress.values).max())
    np.testing.assert_allclose(ds.nominal_stress, ds.true_stress * ds.lateral_stretch**2, rtol=1e-14)


def test_linear_elastic_small_strain_is_hooke():
    """St. Venant-Kirchhoff at 1e-4 tension: nominal stress E e and lateral stretch 1 - nu e, up to
    the O(e) geometric nonlinearity (relative 1e-3 is 10 x e)."""
    material = build({"model": "linear_elastic", "E_Pa": 39.3e6, "nu": 0.3, "density_kg_m3": 1130.0})
    ds = uniaxial_response(material, 0.05, 1e-4, n_steps=10)
    e = ds.engineering_strain.values[1:]
    np.testing.assert_allclose(ds.nominal_stress.values[1:], 39.3e6 * e, rtol=1e-3)
    np.testing.assert_allclose(1.0 - ds.lateral_stretch.values[1:], 0.3 * e, rtol=1e-3)


@pytest.mark.parametrize("reading, instantaneous, long_term",
                         [("overstress", 1.0 + SUM_G, 1.0), ("normalized", 1.0, 1.0 - SUM_G)])
def test_qlv_rate_limits(reading, instantaneous, long_term):
    """QLV limits at nu = 0.4999 against the closed form: very slow loading (1e-4 /s) gives the
    long-term factor once t >> 1/beta_i (the viscous excess of a ramp is ~ sum G_i / (beta_i t):
    2.6e-3 at the first step, 2.7e-5 from 15 % strain on, where it is checked), very fast loading
    (1e5 /s: beta_3 t = 1.2e-3, so ~G_3 beta_3 t / 2 = 2.5e-4 relaxes during loading) gives the
    instantaneous one; tolerance 2e-3 covers those, divided by 0.265 for normalized, and the 3e-4
    compressibility error."""
    material = ogden(reading=reading)
    slow = uniaxial_response(material, 1e-4, -0.3, n_steps=200)
    fast = uniaxial_response(material, 1e5, -0.3, n_steps=200)
    assert _max_rel_error(slow, 209.0, 7.52, long_term, first=100) < 2e-3
    assert _max_rel_error(fast, 209.0, 7.52, instantaneous) < 2e-3


def test_default_steps_are_converged():
    """n_steps = 400 (the default) at the paper's 25.44 /s to 50 % compression: the O(dt^2) Prony
    error against 4 x the steps is below 1e-4 of the peak stress (the fit's 0.5 % target)."""
    material = ogden(nu=0.499, reading="overstress")
    coarse = uniaxial_response(material, 25.44, -0.5)
    fine = uniaxial_response(material, 25.44, -0.5, n_steps=1600)
    np.testing.assert_allclose(coarse.nominal_stress.values,
                               fine.nominal_stress.values[::4],
                               atol=1e-4 * abs(fine.nominal_stress.values).max())


def test_dataset_layout_and_signs():
    ds = uniaxial_response(ogden(reading="overstress"), 0.32, -0.4, n_steps=8)
    assert list(ds.coords) == ["time"] and ds.sizes["time"] == 9
    assert ds.time.values[-1] == pytest.approx(0.4 / 0.32, rel=1e-15)
    for name in ("engineering_strain", "stretch", "lateral_stretch", "nominal_stress", "true_stress"):
        assert {"units", "long_name"} <= set(ds[name].attrs)
    assert ds.engineering_strain.values[-1] == pytest.approx(-0.4, rel=1e-15)
    assert np.all(ds.nominal_stress.values[1:] < 0.0) and np.all(np.diff(ds.nominal_stress) < 0.0)
    assert np.all(ds.lateral_stretch.values[1:] > 1.0)
    assert ds.nominal_stress.attrs["units"] == "Pa" and ds.time.attrs["units"] == "s"


@pytest.mark.parametrize("kwargs, message", [
    ({"strain_rate_per_s": 0.0}, "strain_rate_per_s = 0.0: must be > 0"),
    ({"final_strain": -1.0}, "final_strain = -1.0: must be in (-1, inf), not 0"),
    ({"final_strain": 0.0}, "final_strain = 0.0"),
    ({"n_steps": 0}, "n_steps = 0: must be an integer >= 1"),
])
def test_bad_arguments_raise(kwargs, message):
    args = {"strain_rate_per_s": 1.0, "final_strain": -0.3, "n_steps": 10} | kwargs
    with pytest.raises(ValueError) as info:
        uniaxial_response(ogden(), **args)
    assert message in str(info.value)
