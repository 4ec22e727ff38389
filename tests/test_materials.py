"""Verification of the material point kernels (cordsim.materials) against independent answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit
from scipy.integrate import quad
from scipy.spatial.transform import Rotation

from cordsim.materials import PARAMETERS, build
from cordsim.materials.eigen import eigvals_sym3
from cordsim.materials.tensor import VOIGT
from cordsim.materials.viscoelastic import prony_factors

PRONY = [{"G": 0.033, "beta_per_s": 2.0}, {"G": 0.296, "beta_per_s": 13.0},
         {"G": 0.406, "beta_per_s": 406.0}]
SUM_G = 0.033 + 0.296 + 0.406


def cord(reading=None, nu=0.499, bulk_form="paper"):
    spec = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": nu, "density_kg_m3": 1040.0,
            "bulk_form": bulk_form}
    if reading is not None:
        spec["viscoelastic"] = {"reading": reading, "prony": PRONY}
    return build(spec, "materials.cord")


def pia(bulk_form="paper"):
    return build({"model": "ogden", "mu_Pa": 42e3, "alpha": 12.58, "nu": 0.49,
                  "density_kg_m3": 1130.0, "bulk_form": bulk_form}, "materials.pia")


def pia_linear(reading=None):
    spec = {"model": "linear_elastic", "E_Pa": 39.3e6, "nu": 0.3, "density_kg_m3": 1130.0}
    if reading is not None:
        spec["viscoelastic"] = {"reading": reading, "prony": PRONY}
    return build(spec, "materials.pia_linear")


ELASTIC = {"cord": cord, "cord_lsdyna": lambda: cord(bulk_form="lsdyna"), "pia": pia,
           "pia_linear": pia_linear}


def call(material, F, state=None, dt=1e-6):
    """(sigma as a symmetric 3x3, c, w) of one kernel call at point 0."""
    state = material.new_state(1) if state is None else state
    sigma, c, w = material.kernel(material.params, state, 0, np.ascontiguousarray(F, dtype=float),
                                  dt)
    return voigt_to_matrix(sigma), c, w


def voigt_to_matrix(v):
    m = np.empty((3, 3))
    for s, (i, j) in enumerate(VOIGT):
        m[i, j] = m[j, i] = v[s]
    return m


def _ogden_moduli(mu, alpha, nu):
    mu0 = mu * alpha / 2.0  # Eq. 1 convention
    return 2.0 * mu0 * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu)), mu0


#: (K, initial shear modulus) written out from the test specs, independently of the library
MODULI = {
    "cord": _ogden_moduli(209.0, 7.52, 0.499),
    "cord_lsdyna": _ogden_moduli(209.0, 7.52, 0.499),
    "pia": _ogden_moduli(42e3, 12.58, 0.49),
    "pia_linear": (39.3e6 / (3.0 * (1.0 - 0.6)), 39.3e6 / (2.0 * 1.3)),
}


def ogden_principal_cauchy(mu, alpha, K, lam, lsdyna=False):
    """Principal Cauchy stresses of Eq. 1 for principal stretches ``lam``, written out here."""
    lam = np.asarray(lam, dtype=float)
    J = np.prod(lam)
    bar = J ** (-1.0 / 3.0) * lam
    s = np.sum(bar**alpha)
    pressure = K * (1.0 - 1.0 / J) if lsdyna else K * (J - 1.0)
    return mu * (bar**alpha - s / 3.0) / J + pressure


# ---------------------------------------------------------------- eigenvalues


def eigvals(A):
    """Eigenvalues (ascending) from the library's closed-form solve of a Voigt tuple."""
    return np.array(eigvals_sym3(tuple(A[i, j] for i, j in VOIGT)))


@pytest.mark.parametrize("values", [
    (0.3, 1.1, 2.5),  # distinct
    (1.0, 1.0, 1.0),  # identity: triple
    (0.81, 0.81, 1.44),  # double, the larger one single
    (0.81, 1.44, 1.44),  # double, the smaller one single
    (1.0 - 1e-9, 1.0 + 1e-9, 1.3),  # nearly double
    (1.0 - 1e-9, 1.0, 1.0 + 1e-9),  # nearly triple
])
def test_eigenvalues_repeated_and_distinct(values):
    """Rotated diagonal matrices. The trace and the eigenvalue farthest from the other two to
    1e-12; every eigenvalue to 8 sqrt(eps) p, p = the spread scale sqrt(tr(dev A)^2 / 6): at a
    (nearly) repeated pair det(B)/2 sits at +-1 - k eps (k a few: its own round-off), where acos
    amplifies that to sqrt(2 k eps) / 3 in phi and 2 p times it in the values (4e-8 p seen; this
    is harmless for the Ogden stress, which interpolates a smooth function at them:
    test_repeated_principal_stretches)."""
    rng = np.random.default_rng(1)
    exact = np.sort(values)
    p = math.sqrt(np.sum((exact - exact.mean()) ** 2) / 6.0)
    far = 2 if exact[2] - exact[1] >= exact[1] - exact[0] else 0
    for Q in Rotation.random(20, random_state=rng).as_matrix():
        A = Q @ np.diag(values) @ Q.T
        lam = eigvals(0.5 * (A + A.T))
        assert lam.sum() == pytest.approx(exact.sum(), abs=1e-12)
        assert lam[far] == pytest.approx(exact[far], abs=1e-12)
        np.testing.assert_allclose(lam, exact, rtol=0, atol=8.0 * math.sqrt(np.finfo(float).eps) * p + 1e-15)


def test_eigenvalues_random_and_identity_plus_round_off_against_numpy():
    """Random SPD matrices (to 1e-12 |A|, the backward error of both solvers) and C = I + O(eps),
    every undeformed mesh point (to 1e-14)."""
    rng = np.random.default_rng(2)
    for _ in range(200):
        X = rng.normal(size=(3, 3))
        A = X @ X.T
        np.testing.assert_allclose(eigvals(A), np.linalg.eigvalsh(A), atol=1e-12 * np.abs(A).max())
    for scale in (0.0, 1e-17, 1e-16, 4e-16):
        for _ in range(50):
            X = np.eye(3) + scale * rng.normal(size=(3, 3))
            A = X.T @ X
            np.testing.assert_allclose(eigvals(A), np.linalg.eigvalsh(A), rtol=0, atol=1e-14)


def test_ogden_matches_the_spectral_formula_on_random_deformations():
    """The eigenvector-free Ogden stress (matrix function of C, ogden.pk2_split) against the
    spectral sum written out here with NumPy's eigh, on 2,000 random deformation gradients with
    principal stretches >= 0.2 (80% compression, beyond any state the cases reach) and
    |J - 1| <= 5% (nu = 0.49-0.499 tissue never gets near), for the cord and the stiffer-exponent
    pia. Tolerance 1e-12 of the stress scale (|sigma| + mu0): stresses reach ~1e3 mu0 at these
    stretches with l*^a spanning 1e-9..1e5, and both sides round at ~1e-14 of the scale (6e-14
    seen; the eigenvector form this replaced: 4e-14)."""
    rng = np.random.default_rng(11)
    for material in (cord(), pia()):
        p = material.params
        checked = 0
        while checked < 1000:
            F = np.eye(3) + 0.3 * rng.normal(size=(3, 3))
            if np.linalg.det(F) <= 0.0:
                continue
            F *= (rng.uniform(0.95, 1.05) / np.linalg.det(F)) ** (1.0 / 3.0)
            if np.linalg.eigvalsh(F.T @ F)[0] < 0.04:
                continue
            c, N = np.linalg.eigh(F.T @ F)
            J = np.linalg.det(F)
            bar = J ** (-1.0 / 3.0) * np.sqrt(c)
            tau = p.mu[0] * (bar ** p.alpha[0] - np.sum(bar ** p.alpha[0]) / 3.0) \
                + p.K * J * (J - 1.0)
            expected = F @ ((N * (tau / c)) @ N.T) @ F.T / J
            sigma, _, _ = call(material, F)
            scale = np.abs(expected).max() + p.mu[0] * p.alpha[0] / 2.0
            np.testing.assert_allclose(sigma, expected, rtol=0, atol=1e-12 * scale)
            checked += 1


# ---------------------------------------------------------------- elastic laws


@pytest.mark.parametrize("name", ELASTIC)
def test_small_strain_is_hooke(name):
    """At strain 1e-7 every law reduces to Hooke's law with (K, mu0); the geometric and material
    nonlinearity is O(strain), so the relative difference must be below ~1e-6."""
    material = ELASTIC[name]()
    K, G = MODULI[name]
    rng = np.random.default_rng(3)
    H = 1e-7 * rng.normal(size=(3, 3))
    eps = 0.5 * (H + H.T)
    hooke = K * np.trace(eps) * np.eye(3) + 2.0 * G * (eps - np.trace(eps) / 3.0 * np.eye(3))
    sigma, _, w = call(material, np.eye(3) + H)
    np.testing.assert_allclose(sigma, hooke, atol=1e-6 * np.abs(hooke).max())
    w_hooke = 0.5 * np.sum(hooke * eps)
    assert w == pytest.approx(w_hooke, rel=1e-5)


@pytest.mark.parametrize("name", ELASTIC)
def test_stress_is_energy_derivative(name):
    """Cauchy stress equals (1/J) dW/dF F^T, with dW/dF by central differences of the returned
    energy (an independent check of every stress formula, including the bulk term). Step 1e-6:
    truncation ~1e-12 relative, round-off ~eps W / h ~ 1e-10 relative; tolerance 1e-6."""
    material = ELASTIC[name]()
    rng = np.random.default_rng(4)
    F = np.eye(3) + 0.15 * rng.normal(size=(3, 3))
    sigma, _, _ = call(material, F)
    P = np.empty((3, 3))
    h = 1e-6
    for i in range(3):
        for j in range(3):
            dF = np.zeros((3, 3))
            dF[i, j] = h
            P[i, j] = (call(material, F + dF)[2] - call(material, F - dF)[2]) / (2 * h)
    np.testing.assert_allclose(sigma, P @ F.T / np.linalg.det(F), atol=1e-6 * np.abs(sigma).max())


@pytest.mark.parametrize("name", ["cord", "cord_lsdyna", "pia", "pia_linear", "cord_qlv"])
def test_rotation_invariance(name):
    """sigma(QF) = Q sigma(F) Q^T and w, c unchanged, to round-off (1e-12 of the stress scale),
    for random rotations; for QLV along a whole loading history."""
    material = cord("overstress") if name == "cord_qlv" else ELASTIC[name]()
    rng = np.random.default_rng(5)
    Fs = [np.eye(3) + 0.05 * k * rng.normal(size=(3, 3)) for k in range(1, 5)]
    for Q in Rotation.random(5, random_state=rng).as_matrix():
        s_ref, s_rot = material.new_state(1), material.new_state(1)
        for F in Fs:
            sigma, c, w = call(material, F, s_ref, dt=1e-3)
            sigma_q, c_q, w_q = call(material, Q @ F, s_rot, dt=1e-3)
            scale = np.abs(sigma).max()
            np.testing.assert_allclose(sigma_q, Q @ sigma @ Q.T, atol=1e-12 * scale)
            assert w_q == pytest.approx(w, rel=1e-12, abs=1e-14 * scale)
            assert c_q == pytest.approx(c, rel=1e-12)


@pytest.mark.parametrize("stretches", [
    (1.0, 1.0, 1.0),
    (1.25, 0.9, 0.9),
    (0.8, 1.1, 1.1),
    (1.2, 1.0 + 1e-9, 1.0 - 1e-9),
    (1.0 + 1e-9, 1.0 - 1e-9, 1.0),
])
@pytest.mark.parametrize("bulk_form", ["paper", "lsdyna"])
def test_repeated_principal_stretches(stretches, bulk_form):
    """Rotated pure stretches F = Q diag(l) Q^T with repeated and nearly repeated l: the stress is
    Q diag(sigma_k) Q^T with sigma_k written out from Eq. 1, no NaN. Tolerance 1e-9 of the stress
    scale (K |J - 1| + mu0): the eigen-solve resolves nearly equal stretches to ~1e-9 relative
    (sqrt(eps) on their spacing), which moves the deviatoric stress by less than mu0 * 1e-8."""
    material = pia(bulk_form)
    p = material.params
    rng = np.random.default_rng(6)
    expected_principal = ogden_principal_cauchy(p.mu[0], p.alpha[0], p.K, stretches,
                                                lsdyna=bulk_form == "lsdyna")
    for Q in Rotation.random(10, random_state=rng).as_matrix():
        sigma, c, w = call(material, Q @ np.diag(stretches) @ Q.T)
        assert np.all(np.isfinite(sigma)) and np.isfinite(c) and np.isfinite(w)
        scale = np.abs(expected_principal).max() + MODULI["pia"][1]
        np.testing.assert_allclose(sigma, Q @ np.diag(expected_principal) @ Q.T, atol=1e-9 * scale)
    if stretches == (1.0, 1.0, 1.0):  # unrotated identity: exactly stress- and energy-free
        sigma, _, w = call(material, np.eye(3))
        assert np.all(sigma == 0.0) and w == 0.0


def test_bulk_forms_agree_to_second_order():
    """Pure dilatation J = 1 + d: pressure(paper) - pressure(lsdyna) = K (J-1) - K (1 - 1/J)
    = K d^2 / J, so the difference over K d^2 tends to 1 (within d) and the ratio of successive
    differences shows order 2 (within 1%); the energies differ by K d^3 / 3 (order 3)."""
    paper, lsdyna = cord(), cord(bulk_form="lsdyna")
    K = paper.params.K
    diffs, energy_diffs = [], []
    for d in (1e-2, 1e-3, 1e-4):
        F = (1.0 + d) ** (1.0 / 3.0) * np.eye(3)
        s_p, _, w_p = call(paper, F)
        s_l, _, w_l = call(lsdyna, F)
        diffs.append(s_p[0, 0] - s_l[0, 0])
        energy_diffs.append(w_p - w_l)
        assert diffs[-1] / (K * d * d) == pytest.approx(1.0, abs=1.1 * d)
    orders = np.log10(np.array(diffs[:-1]) / np.array(diffs[1:]))
    np.testing.assert_allclose(orders, 2.0, atol=0.01)
    assert energy_diffs[0] / (K * 1e-6 / 3.0) == pytest.approx(1.0, abs=0.02)


@pytest.mark.parametrize("name", ["cord", "pia", "pia_linear"])
def test_wave_speed_at_reference(name):
    """c(F = I) = sqrt((K + 4/3 mu0) / rho), from the kernel and from wave_speed0 (to round-off)."""
    material = ELASTIC[name]()
    K, mu0 = MODULI[name]
    expected = math.sqrt((K + 4.0 / 3.0 * mu0) / material.density)
    assert call(material, np.eye(3))[1] == pytest.approx(expected, rel=1e-13)
    assert material.wave_speed0 == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("reading, factor", [("overstress", 1.0 + SUM_G), ("normalized", 1.0)])
def test_wave_speed_qlv_includes_instantaneous_factor(reading, factor):
    """QLV: the instantaneous factor multiplies the deviatoric (relaxing) modulus only; the bulk
    part is elastic: c(F = I) = sqrt((K + 4/3 f mu0) / rho)."""
    material = cord(reading)
    K, mu0 = MODULI["cord"]
    expected = math.sqrt((K + 4.0 / 3.0 * factor * mu0) / material.density)
    assert call(material, np.eye(3))[1] == pytest.approx(expected, rel=1e-13)
    assert material.wave_speed0 == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("name", ["pia", "cord_lsdyna", "pia_linear"])
def test_wave_speed_is_current_tangent(name):
    """rho0 c^2 = max_k l_k^2 d^2W/dl_k^2 along the principal stretches: checked against a
    second central difference of the returned energy (step 1e-4: truncation ~1e-8 relative,
    round-off ~eps W / h^2 ~ 1e-8 of the modulus; tolerance 1e-5). The pia (alpha = 12.58) at
    60 % stretch: the deviatoric tangent grows ~l*^12.58 and c more than doubles despite K."""
    material = ELASTIC[name]()
    lam = np.array([1.6, 0.78, 0.8])
    _, c, _ = call(material, np.diag(lam))
    h = 1e-4
    m = []
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        w = [call(material, np.diag(lam + s * e))[2] for s in (-1, 0, 1)]
        m.append(lam[k] ** 2 * (w[0] - 2 * w[1] + w[2]) / h**2)
    assert material.density * c**2 == pytest.approx(max(m), rel=1e-5)
    if name == "pia":
        assert c > 2.0 * material.wave_speed0


# ---------------------------------------------------------------- QLV


def isochoric(lam):
    return np.diag([lam, lam**-0.5, lam**-0.5])


def test_prony_factors_against_expm1():
    """(g, h) over beta dt = 1e-12 .. 1e3 against exp and the cancellation-free
    -expm1(-x) / x: h to 3e-14 relative (the branch bound eps / 1e-2 = 2.2e-14, and the series'
    truncation < 2e-16 below it), g to 1 ulp; the limits at 0 and inf exact."""
    for x in np.concatenate([np.logspace(-12, 3, 400), [9.999e-3, 1e-2, 1.0001e-2]]):
        g, h = prony_factors(x, 1.0)
        assert g == pytest.approx(math.exp(-x), rel=2.3e-16)
        assert h == pytest.approx(-math.expm1(-x) / x, rel=3e-14)
    assert prony_factors(2.0, 0.0) == (1.0, 1.0)
    assert prony_factors(2.0, np.inf) == (0.0, 0.0)


@pytest.mark.parametrize("reading, instantaneous, long_term",
                         [("overstress", 1.0 + SUM_G, 1.0), ("normalized", 1.0, 1.0 - SUM_G)])
def test_qlv_step_and_hold(reading, instantaneous, long_term):
    """Step strain, then hold: the stress follows the relaxation function exactly (the recursion is
    exact for a constant S_iso): overstress 1 + sum G_i exp(-beta_i t), normalized
    1 - sum G_i (1 - exp(-beta_i t)); instantaneous 1.735x / 1x, long-term (dt = inf) 1x / 0.265x
    of the elastic stress. Isochoric step (J = 1): the elastic stress is all deviatoric."""
    visco, elastic = cord(reading), cord()
    F = isochoric(0.8)
    s_el = call(elastic, F)[0]
    state = visco.new_state(1)
    step = 1e-12  # beta_3 dt = 4e-10: the step is instantaneous to 1e-9
    s0 = call(visco, F, state, dt=step)[0]
    np.testing.assert_allclose(s0, instantaneous * s_el, rtol=1e-9, atol=1e-9 * abs(s_el).max())
    t = step
    for dt in (1e-3, 4e-3, 0.05, 0.3):
        t += dt
        s = call(visco, F, state, dt=dt)[0]
        g = sum(term["G"] * math.exp(-term["beta_per_s"] * t) for term in PRONY)
        expected = (1.0 + g) if reading == "overstress" else (1.0 - SUM_G + g)
        np.testing.assert_allclose(s, expected * s_el, rtol=1e-9, atol=1e-9 * abs(s_el).max())
    s_inf = call(visco, F, state, dt=np.inf)[0]
    np.testing.assert_allclose(s_inf, long_term * s_el, rtol=1e-12, atol=1e-12 * abs(s_el).max())
    assert np.all(state.history[1:] == 0.0)  # the Prony histories (slot 0: previous stress)


def test_dt_inf_relaxes_any_history_and_keeps_bulk():
    """dt = inf from a loaded history gives the long-term stress at once, bulk part included
    (a compressive, volume-changing F)."""
    visco, elastic = cord("normalized"), cord()
    state = visco.new_state(1)
    rng = np.random.default_rng(7)
    for k in range(5):
        call(visco, np.eye(3) + 0.03 * k * rng.normal(size=(3, 3)), state, dt=1e-3)
    F = np.diag([0.7, 1.1, 1.25])
    s_inf = call(visco, F, state, dt=np.inf)[0]
    # long-term normalized: volumetric part p I (p = K (J - 1), Eq. 1) plus (1 - sum G) times the
    # elastic remainder (the push-forward is linear); round-off tolerance
    s_el = call(elastic, F)[0]
    p = elastic.params
    J = np.prod(np.diag(F))
    s_vol = p.K * (J - 1.0) * np.eye(3)
    np.testing.assert_allclose(s_inf, s_vol + (1.0 - SUM_G) * (s_el - s_vol),
                               atol=1e-12 * np.abs(s_el).max())


def _ramp_exact(elastic, rate, t_end, reading):
    """Axial Cauchy stress at t_end of an isochoric ramp l = 1 - rate t, by the hereditary integral
    H_i(t) = S(t) - beta_i int_0^t exp(-beta_i (t - tau)) S(tau) dtau (S(0) = 0, by parts), with
    the elastic isochoric PK2 S from the elastic kernel and adaptive quadrature."""
    def S_axial_pk2(t):
        lam = 1.0 - rate * t
        return call(elastic, isochoric(lam))[0][0, 0] / lam**2  # S = sigma / l^2 (J = 1, axial)

    S_end = S_axial_pk2(t_end)
    total = (1.0 if reading == "overstress" else 1.0 - SUM_G) * S_end
    for term in PRONY:
        beta = term["beta_per_s"]
        integral = quad(lambda tau: math.exp(-beta * (t_end - tau)) * S_axial_pk2(tau), 0.0, t_end,
                        epsabs=0.0, epsrel=1e-13, limit=200)[0]
        total += term["G"] * (S_end - beta * integral)
    lam = 1.0 - rate * t_end
    return total * lam**2


@pytest.mark.parametrize("reading", ["overstress", "normalized"])
def test_prony_recursion_converges_second_order(reading):
    """Isochoric ramp to 30 % compression at 25.44 /s compared with the exact hereditary integral:
    the recursion is exact for S piecewise linear in time, so the error is the O(dt^2) error of
    that interpolation. Observed order must be > 1.9 (measured 1.997-2.000) and the finest error
    (n = 200, measured 2.6e-6 and 5.3e-6 relative) < 1e-5."""
    visco, elastic = cord(reading), cord()
    rate, t_end = 25.44, 0.3 / 25.44
    exact = _ramp_exact(elastic, rate, t_end, reading)
    errors = []
    for n in (25, 50, 100, 200):
        state, dt = visco.new_state(1), t_end / n
        for k in range(1, n + 1):
            sigma = call(visco, isochoric(1.0 - rate * k * dt), state, dt=dt)[0]
        errors.append(abs(sigma[0, 0] - exact) / abs(exact))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 1.9), (errors, orders)
    assert errors[-1] < 1e-5


# ---------------------------------------------------------------- contract


@njit
def _driver(kernel, params, state, Fs, dt, out):
    """A stand-in for the solver: calls the kernel it receives as an argument."""
    c_max = 0.0
    for q in range(Fs.shape[0]):
        sigma, c, _ = kernel(params, state, q, Fs[q], dt)
        out[q] = sigma
        c_max = max(c_max, c)
    return c_max


@pytest.mark.parametrize("name", ["cord_qlv", "pia", "pia_linear"])
def test_kernel_callable_from_njit(name):
    material = cord("overstress") if name == "cord_qlv" else ELASTIC[name]()
    rng = np.random.default_rng(8)
    Fs = np.eye(3) + 0.1 * rng.normal(size=(4, 3, 3))
    out = np.zeros((4, 6))
    c_max = _driver(material.kernel, material.params, material.new_state(4), Fs, 1e-4, out)
    for q in range(4):
        sigma, c, _ = call(material, Fs[q], dt=1e-4)
        np.testing.assert_array_equal(voigt_to_matrix(out[q]), sigma)  # same code, same bits
    assert c_max == max(call(material, F, dt=1e-4)[1] for F in Fs)


@pytest.mark.parametrize("name", ["cord_qlv", "pia", "pia_linear"])
def test_inverted_point_gives_nan(name):
    """det F <= 0 must not give a finite stress (the solver stops on NaN)."""
    material = cord("overstress") if name == "cord_qlv" else ELASTIC[name]()
    for F in (np.diag([-0.5, 1.0, 1.0]), np.diag([0.0, 1.0, 1.0])):
        assert np.all(np.isnan(call(material, F)[0]))


def test_config_materials_build():
    """Every material of config/config.yaml (the paper's values) builds with the declared keys."""
    import yaml
    from pathlib import Path

    config = yaml.safe_load((Path(__file__).parents[1] / "config" / "config.yaml").read_text())
    for part, spec in config["materials"].items():
        material = build(spec, f"materials.{part}")
        assert material.name == spec["model"]
        assert (material.reading is None) == ("viscoelastic" not in spec)


def test_package_docstring_example_runs():
    import doctest

    import cordsim.materials

    assert doctest.testmod(cordsim.materials).failed == 0


def test_material_attributes():
    material = cord("overstress")
    assert material.name == "ogden" and material.reading == "overstress"
    assert material.density == 1040.0
    state = material.new_state(7)
    assert state.history.shape == (4, 6, 7)  # previous stress + 3 Prony terms, 6, points
    assert not state.history.any()
    assert pia_linear().new_state(3) == ()


# ---------------------------------------------------------------- parameters


CORD = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0,
        "bulk_form": "paper", "viscoelastic": {"reading": "overstress", "prony": PRONY}}


MISSING = object()


def _with(path, value):
    """CORD with the entry at ``path`` set to ``value`` (or removed for MISSING)."""
    spec = {**CORD, "viscoelastic": {"reading": "overstress", "prony": [dict(t) for t in PRONY]}}
    *head, last = path
    node = spec
    for k in head:
        node = node[k]
    if value is MISSING:
        del node[last]
    else:
        node[last] = value
    return spec


@pytest.mark.parametrize("path, value, message", [
    (("mu_Pa",), -3, "materials.cord.mu_Pa = -3: must be > 0"),
    (("alpha",), 0.0, "materials.cord.alpha = 0.0: must be in (0, 50]"),
    (("nu",), 0.5, "materials.cord.nu = 0.5: must be in [0, 0.5)"),
    (("nu",), "0.49", "materials.cord.nu = '0.49': must be a number in [0, 0.5)"),
    (("density_kg_m3",), float("nan"), "materials.cord.density_kg_m3 = nan: must be a number > 0"),
    (("bulk_form",), "ls-dyna", "materials.cord.bulk_form = 'ls-dyna': must be one of paper, lsdyna"),
    (("model",), "neo_hookean", "materials.cord.model = 'neo_hookean': must be one of ogden"),
    (("mu_pa",), 209.0, "materials.cord.mu_pa: unknown key"),
    (("alpha",), MISSING, "materials.cord: missing key(s) alpha"),
    (("viscoelastic", "reading"), "qlv", "materials.cord.viscoelastic.reading = 'qlv': must be one of"),
    (("viscoelastic", "reading"), MISSING, "materials.cord.viscoelastic: missing key(s) reading"),
    (("viscoelastic", "prony"), [], "materials.cord.viscoelastic.prony = []: must be a list of 1 to 6"),
    (("viscoelastic", "prony", 1, "G"), 1.2, "materials.cord.viscoelastic.prony[1].G = 1.2: must be in [0, 1]"),
    (("viscoelastic", "prony", 2, "beta_per_s"), 0, "prony[2].beta_per_s = 0: must be > 0"),
    (("viscoelastic", "prony", 2, "G"), 0.7, "sum of G = 1.029: must be < 1"),
])
def test_bad_parameters_raise_with_key_value_range(path, value, message):
    with pytest.raises(ValueError) as info:
        build(_with(path, value), "materials.cord")
    assert message in str(info.value)


def test_linear_elastic_nu_range_and_declarations():
    spec = {"model": "linear_elastic", "E_Pa": 39.3e6, "nu": -1.0, "density_kg_m3": 1130.0}
    with pytest.raises(ValueError, match=r"materials.pia_linear.nu = -1.0: must be in \(-1, 0.5\)"):
        build(spec, "materials.pia_linear")
    assert [p.key for p in PARAMETERS["ogden"]] == ["mu_Pa", "alpha", "nu", "density_kg_m3"]
    assert [p.key for p in PARAMETERS["linear_elastic"]] == ["E_Pa", "nu", "density_kg_m3"]


def test_derived_moduli():
    """mu0 = mu alpha / 2, K = 2 mu0 (1 + nu) / (3 (1 - 2 nu)) (Eq. 1); G = E / (2 (1 + nu)),
    K = E / (3 (1 - 2 nu)) for the linear pia; exact up to round-off."""
    assert cord().params.K == pytest.approx(MODULI["cord"][0], rel=1e-14)
    assert pia().params.K == pytest.approx(MODULI["pia"][0], rel=1e-14)
    assert cord("normalized").params.elastic.K == pytest.approx(MODULI["cord"][0], rel=1e-14)
    K, G = MODULI["pia_linear"]
    assert pia_linear().params.K == pytest.approx(K, rel=1e-14)
    assert pia_linear().params.G == pytest.approx(G, rel=1e-14)
