"""The compliant support (cordsim.solver.rigid.MountedBody) against the Kelvin-Voigt solution, and
its use as the gap study's outside effect ``compliant_support`` (cordsim.gap.effects)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cordsim.gap import effects
from cordsim.scenarios.impact_settings import ImpactSettings
from cordsim.solver.rigid import MountedBody, Plane

K, TAU, F = 2.0e4, 1.0e-3, -15.0  # N/m, s, N (the cord pushes the support down)


def _loaded(dt: float, steps: int) -> tuple[MountedBody, np.ndarray]:
    body = MountedBody(Plane((0.0, 1.0, 0.0)), (0.0, -2e-3, 0.0), K, TAU)
    u = np.empty(steps)
    for n in range(steps):
        body.pending_force = np.array([0.0, F, 0.0])
        body.advance(dt)
        u[n] = body.displacement
    return body, u


def test_a_step_load_relaxes_the_mount_to_f_over_k_with_its_time_constant():
    """Under a constant load the mount follows u = F/k (1 - exp(-t / tau)): backward Euler at
    dt = tau / 100 within 0.5% of F/k everywhere (its first-order error is ~dt / (2 e tau) =
    0.2% at t = tau); after 20 tau the spring holds F^2 / 2k and the dashpot has dissipated
    the same (the load's work F^2 / k splits in halves), within 2%; the body sits at its base
    plus u along the axis, and its velocity is the step's mean."""
    dt = TAU / 100
    body, u = _loaded(dt, 2000)
    t = dt * np.arange(1, 2001)
    exact = F / K * (1.0 - np.exp(-t / TAU))
    assert np.max(np.abs(u - exact)) < 0.005 * abs(F / K)
    assert body.spring_energy == pytest.approx(0.5 * F * F / K, rel=1e-6)
    assert body.dissipated == pytest.approx(0.5 * F * F / K, rel=0.02)
    assert body.position[1] == pytest.approx(-2e-3 + u[-1], abs=1e-15)
    assert body.velocity[1] == pytest.approx((u[-1] - u[-2]) / dt, rel=1e-9)
    assert body.force[1] == F


def test_the_mount_is_stable_for_steps_longer_than_its_time_constant():
    """dt = 10 tau: no oscillation or growth, the displacement rises monotonically to F/k."""
    _, u = _loaded(10 * TAU, 30)
    assert np.all(np.diff(u) <= 0.0) and u[-1] == pytest.approx(F / K, rel=1e-9)


def test_bad_mount_values_name_the_key():
    with pytest.raises(ValueError, match=r"relaxation = 0 is out of range"):
        MountedBody(Plane((0.0, 1.0, 0.0)), (0.0, 0.0, 0.0), K, 0)
    with pytest.raises(ValueError, match=r"support_compliance_mm_per_N = 2.0 is out of range"):
        ImpactSettings(support_compliance=2e-3)


def test_compliant_support_is_an_outside_effect_on_the_support_not_a_material():
    """It leaves the materials as they are and sets the impact's support (SI); its values are
    checked against data/gap/effects.csv like every effect's."""
    assert "compliant_support" in effects.OUTSIDE and "compliant_support" not in effects.CANDIDATES
    mats = {"cord": {"model": "linear_elastic", "E_Pa": 1e4, "nu": 0.3, "density_kg_m3": 1e3}}
    hidden = {"compliant_support": {"compliance_mm_per_N": 0.02, "relaxation_ms": 1.5}}
    assert effects.apply(mats, hidden) == mats
    got = effects.support_settings(hidden)
    assert got["support_compliance"] == pytest.approx(2e-5)
    assert got["support_relaxation"] == pytest.approx(1.5e-3)
    assert effects.support_settings({}) == {}
    off = {p.name: p.off for p in effects.OUTSIDE["compliant_support"].parameters}
    assert effects.support_settings({"compliant_support": off})["support_compliance"] == 0.0
    with pytest.raises(ValueError, match=r"compliance_mm_per_N = 0.5 \(mm/N\) must be in "
                                         r"\[0.005, 0.05\]"):
        effects.support_settings({"compliant_support": {"compliance_mm_per_N": 0.5,
                                                        "relaxation_ms": 1.0}})
    assert math.isclose(ImpactSettings(**got).support_compliance, 2e-5)
