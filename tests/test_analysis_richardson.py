"""Celik et al. (2008) GCI procedure: manufactured power laws, Celik's Table 1, oscillation."""

import numpy as np
import pytest

from cordsim.analysis import gci, grid_size, observed_order


@pytest.mark.parametrize(
    "h, p, phi0, c",
    [
        ((0.2e-3, 0.4e-3, 0.8e-3), 2.0, 5.1e-3, 900.0),  # the impact study's grids, r = 2
        ((1.0, 1.3, 2.1), 1.7, 3.0, -0.2),  # non-constant ratio: the iteration matters
        ((1.0, 1.5, 2.0), 0.8, -2.0, 0.05),
    ],
)
def test_manufactured_power_law_recovers_order_and_limit(h, p, phi0, c):
    phi = tuple(phi0 + c * np.asarray(h) ** p)
    res = gci(h, phi)
    # the fixed point is iterated to 1e-12 relative; the data are exact to double rounding
    assert res.p == pytest.approx(p, rel=1e-9)
    assert res.phi_ext21 == pytest.approx(phi0, rel=1e-9)
    assert res.e_ext21 == pytest.approx(abs((phi0 - phi[0]) / phi0), rel=1e-6)
    assert not res.oscillatory


def test_asymptotic_ratio_of_an_exact_power_law_is_phi1_over_phi2():
    # with one ratio r: GCI32 / (r^p GCI21) = (e_a32 / e_a21) / r^p = phi1 / phi2 (by hand)
    h = (0.2, 0.4, 0.8)
    phi = tuple(10.0 + 0.5 * np.asarray(h) ** 2)
    res = gci(h, phi)
    assert res.asymptotic_ratio == pytest.approx(phi[0] / phi[1], rel=1e-12)


def test_celik_table_1_first_column():
    # Celik et al. (2008) Table 1, phi = dimensionless reattachment length: N = 18000, 8000, 4500
    # cells in 2-D, so r21 = 1.5, r32 = 1.333; published p = 1.53, phi_ext = 6.1685,
    # e_a = 1.5%, e_ext = 1.7%, GCI_fine = 2.2% (tolerances: the table's printed digits)
    h = tuple(grid_size(n, 1.0, dim=2) for n in (18000, 8000, 4500))
    res = gci(h, (6.063, 5.972, 5.863))
    assert res.r21 == pytest.approx(1.5, rel=1e-12)
    assert res.r32 == pytest.approx(4 / 3, rel=1e-12)
    assert res.p == pytest.approx(1.53, abs=0.005)
    assert res.phi_ext21 == pytest.approx(6.1685, abs=0.00005)
    assert res.e_a21 == pytest.approx(0.015, abs=0.0005)
    assert res.e_ext21 == pytest.approx(0.017, abs=0.0005)
    assert res.gci_fine21 == pytest.approx(0.022, abs=0.0005)


def test_oscillatory_convergence_is_flagged():
    res = gci((1.0, 1.5, 2.0), (6.0042, 5.9624, 6.0909))
    assert res.oscillatory
    assert res.p > 0


def test_iteration_is_needed_for_non_constant_ratio():
    h, phi = (1.0, 1.3, 2.1), tuple(3.0 - 0.2 * np.asarray((1.0, 1.3, 2.1)) ** 1.7)
    p, iterations = observed_order(h, phi)
    first_guess = abs(np.log(abs((phi[2] - phi[1]) / (phi[1] - phi[0])))) / np.log(1.3)
    assert iterations > 1 and abs(first_guess - p) > 0.1


@pytest.mark.parametrize(
    "h, phi, match",
    [
        ((0.4, 0.2, 0.8), (1.0, 2.0, 3.0), "h1 < h2 < h3"),
        ((0.2, 0.4, 0.8), (1.0, 1.0, 3.0), "identical"),
        ((0.2, 0.4), (1.0, 2.0), "exactly 3"),
        ((0.2, 0.4, 0.8), (1.0, np.nan, 3.0), r"phi\[1\]"),
    ],
)
def test_bad_input_is_named(h, phi, match):
    with pytest.raises(ValueError, match=match):
        gci(h, phi)


def test_divergent_order_iteration_raises():
    """An oscillatory triplet seen in the smoke study (refinement ratios 1.13 and 1.31): the
    fixed-point iteration runs off to infinity; it must say so, not return p = inf."""
    with pytest.raises(ValueError, match="diverged"):
        observed_order((0.8611, 0.9729, 1.2708), (0.626617, 0.642416, 0.632570))
