"""Gap statistics on synthetic cases with known answers: the AR(1) likelihood against the dense
multivariate normal, the criterion picking the true model, correlated residuals not over-counted,
and identifiability flagging a parameter that does not move the output."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import multivariate_normal

from cordsim.gap import stats


def ar1_series(n, phi, sigma, rng):
    e = rng.normal(0.0, sigma, n)
    r = np.empty(n)
    r[0] = e[0] / np.sqrt(1 - phi**2)
    for k in range(1, n):
        r[k] = phi * r[k - 1] + e[k]
    return r


def test_ar1_loglik_equals_dense_gaussian():
    """Exact likelihood: the Prais-Winsten form equals the N(0, s^2/(1-phi^2) phi^|i-j|)
    density to round-off (1e-10 relative on a ~-100 log-density)."""
    rng = np.random.default_rng(1)
    n, phi, sigma = 60, 0.7, 0.3
    r = ar1_series(n, phi, sigma, rng)
    lag = np.abs(np.subtract.outer(np.arange(n), np.arange(n)))
    cov = sigma**2 / (1 - phi**2) * phi**lag
    ref = multivariate_normal(np.zeros(n), cov).logpdf(r)
    assert stats.ar1_loglik(r, phi, sigma) == pytest.approx(ref, rel=1e-10)


def test_ar1_coefficient_and_effective_size():
    """phi estimated within 0.03 of 0.9 on 20,000 samples (sd of the estimate ~ sqrt((1 - phi^2)
    / n) = 0.003, plus its O(1/n) bias); n_eff = n (1 - phi)/(1 + phi) = n / 19."""
    rng = np.random.default_rng(2)
    r = ar1_series(20000, 0.9, 1.0, rng)
    phi = stats.ar1_coefficient(r)
    assert phi == pytest.approx(0.9, abs=0.03)
    assert stats.effective_sample_size(1900, 0.9) == pytest.approx(100.0)
    assert stats.ar1_coefficient(np.array([1.0, -1.0, 1.0, -1.0])) == 0.0  # no credit
    with pytest.raises(ValueError, match="at least 3"):
        stats.ar1_coefficient(np.zeros(2))


def _fit_poly(x, y, deg):
    coef = np.polyfit(x, y, deg)
    return y - np.polyval(coef, x)


def test_criterion_picks_the_true_model():
    """Data from a quadratic plus AR(1) noise: of degrees 0..4, the smallest criterion is the
    quadratic in at least 18 of 20 seeds (BIC is consistent; the spread is the check's)."""
    x = np.linspace(0.0, 1.0, 400)
    wins = 0
    for seed in range(20):
        rng = np.random.default_rng(seed)
        y = 1.0 + 2.0 * x - 3.0 * x**2 + ar1_series(x.size, 0.5, 0.05, rng)
        scores = []
        for deg in range(5):
            fit = stats.profile_loglik([_fit_poly(x, y, deg)])
            scores.append(stats.bic(fit.loglik, deg + 1, fit.n_eff))
        wins += int(np.argmin(scores) == 2)
    assert wins >= 18


def test_correlated_residuals_are_not_over_counted():
    """Data = a line + strongly correlated noise (phi = 0.95): an iid criterion (phi forced to
    0, n samples) adds spurious terms far more often than the AR(1) one. Measured over these 40
    seeds: iid 37, AR(1) 12 (BIC is only asymptotically consistent and n_eff here is ~13);
    the bounds leave a margin of a few seeds either way."""
    x = np.linspace(0.0, 1.0, 500)
    iid_over, ar_over = 0, 0
    for seed in range(40):
        rng = np.random.default_rng(100 + seed)
        y = 0.5 + x + ar1_series(x.size, 0.95, 0.02, rng)
        iid, ar = [], []
        for deg in range(4):
            r = _fit_poly(x, y, deg)
            s = np.sqrt(np.mean(r * r))
            iid.append(stats.bic(stats.ar1_loglik(r, 0.0, s), deg + 1, r.size))
            fit = stats.profile_loglik([r])
            ar.append(stats.bic(fit.loglik, deg + 1, fit.n_eff))
        iid_over += int(np.argmin(iid) > 1)
        ar_over += int(np.argmin(ar) > 1)
    assert iid_over >= 30 and ar_over <= 15, (iid_over, ar_over)


def test_identifiability_flags_a_parameter_that_does_not_move_the_output():
    """y = a x + 0 * b: a identifiable (se = s / |x| / range, tiny), b not (zero sensitivity)."""
    x = np.linspace(0.0, 1.0, 50)
    data = 2.0 * x

    def residual(theta):
        return (theta[0] * x + 0.0 * theta[1] - data) / 0.01

    ident = stats.identifiability(residual, np.array([2.0, 0.5]), ("a", "b"), (4.0, 1.0))
    assert ident.identifiable == (True, False)
    # se(a) = s / sqrt(sum x^2) = 0.01 / 4.12 (whitened unit variance: 1 / |x / 0.01|)
    assert ident.std_error[0] == pytest.approx(0.01 / np.sqrt(np.sum(x**2)), rel=1e-6)
    assert ident.std_error[1] == np.inf


def test_noise_sd_from_third_differences():
    """A smooth curve + N(0, 0.01): the estimate within 10% (MAD of 2,000 samples: ~3% sd)."""
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 1.0, 2000)
    y = np.sin(3 * t) + rng.normal(0.0, 0.01, t.size)
    assert stats.noise_sd(y) == pytest.approx(0.01, rel=0.1)
