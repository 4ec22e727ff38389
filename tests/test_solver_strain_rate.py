"""Sampled ("maximum mean") strain rate (cordsim.solver.strain_rate) on hand cases: a homogeneous
constant-rate stretch gives the exact rate, a rigid rotation none, a fast oscillation ~0; and the
dynamic stage records it from a prescribed motion."""

from __future__ import annotations

import numpy as np
import pytest

from cordsim.solver import hex8
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.dynamics import run_dynamic
from cordsim.solver.engine import Engine
from cordsim.solver.model import NodalBC, PartSpec, RunSettings
from cordsim.solver.strain_rate import SampledStrainRate, hencky_strain, mean_deformation_gradient

#: a distorted (non-affine) 2 x 2 x 2 box, so the mean gradient is exercised off a cube
MESH = box_mesh((2e-3, 3e-3, 4e-3), (2, 2, 2))
NODES = MESH.nodes + 1e-4 * np.sin(7e2 * MESH.nodes[:, [1, 2, 0]])
B = hex8.reference_geometry(NODES, MESH.hexes, hex8.DN_GAUSS, hex8.N_GAUSS,
                            hex8.HOURGLASS_BASE)[1]


def _rotation(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ np.array(
        [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _run(motion, interval: float, times: np.ndarray) -> SampledStrainRate:
    """Sample ``motion(t) -> F`` (affine x = F X) at the irregular ``times``."""
    sampler = SampledStrainRate(MESH.hexes, B, interval, 0.0, NODES @ motion(0.0).T)
    for t in times:
        sampler.sample(t, NODES @ motion(t).T)
    return sampler


def test_mean_gradient_and_hencky_strain_of_an_affine_motion():
    """x = F X: every element's mean gradient is F (B integrates exactly on any hex), and ln U
    of F = R diag(l) has eigenvalues ln l (1e-12: round-off)."""
    F = _rotation(0.4) @ np.diag([1.3, 0.8, 1.1])
    Fe = mean_deformation_gradient(NODES @ F.T, MESH.hexes, B)
    np.testing.assert_allclose(Fe, np.broadcast_to(F, Fe.shape), atol=1e-12)
    E = hencky_strain(Fe)
    np.testing.assert_allclose(np.linalg.eigvalsh(E), np.log([[0.8, 1.1, 1.3]] * 8), atol=1e-12)
    with pytest.raises(ValueError, match="element 0: F\\^T F is not positive definite"):
        hencky_strain(np.zeros((1, 3, 3)))


def test_constant_rate_stretch_gives_the_exact_rate_and_rotation_none():
    """Isochoric uniaxial stretch at constant logarithmic rate r = 120 /s (the true strain rate)
    with a superposed rigid rotation: every interval's increment is r dt deviatoric along the
    stretch axis, so the sampled rate is r to round-off (1e-9) though the sampling times fall
    late (cycles of 0.37 of the interval, the real interval used); a pure rotation gives 0."""
    r, interval = 120.0, 1e-4
    times = np.arange(1, 60) * 0.37 * interval

    def stretch(t):
        lam = np.exp(r * t)
        return _rotation(300.0 * t) @ np.diag([lam**-0.5, lam**-0.5, lam])

    sampler = _run(stretch, interval, times)
    assert sampler.samples == int(times[-1] / interval)  # one per elapsed interval
    np.testing.assert_allclose(sampler.max_rate, r, rtol=1e-9)
    still = _run(lambda t: _rotation(300.0 * t), interval, times)
    assert still.max_rate.max() < 1e-9 * r


def test_fast_oscillation_gives_almost_no_mean_rate():
    """Simple shear gamma = a sin(2 pi t / T), a = 1e-3, sampled every 10.37 T: the instantaneous
    effective rate peaks at 2 pi a / (sqrt(3) T) but a sampling interval can see at most the
    strain range 2 a / sqrt(3) over its length, T / (pi 10.37) = 3% of the peak (1% slack for the
    O(a^2) non-linearity of ln U and the late samples)."""
    a, period = 1e-3, 1e-5
    interval = 10.37 * period
    times = np.arange(1, 4000) * 0.013 * period

    def shear(t):
        F = np.eye(3)
        F[0, 1] = a * np.sin(2.0 * np.pi * t / period)
        return F

    sampler = _run(shear, interval, times)
    peak = 2.0 * np.pi * a / (np.sqrt(3.0) * period)
    bound = 2.0 * a / np.sqrt(3.0) / interval
    assert sampler.max_rate.max() <= 1.01 * bound
    assert sampler.max_rate.max() < 0.04 * peak
    assert sampler.max_rate.min() > 0.1 * bound  # it does see the oscillation's aliased part


def test_sampler_rejects_a_bad_interval():
    with pytest.raises(ValueError, match=r"strain_rate_interval = 0.0 is out of range"):
        SampledStrainRate(MESH.hexes, B, 0.0, 0.0, NODES)


def test_dynamic_stage_records_the_sampled_rate(elastic):
    """Every node driven on x = diag(l^-1/2, l^-1/2, l) X, l = exp(r t), r = 50 /s, through
    displacement conditions (the motion is exact at every t_{n+1}): the dataset's
    max_sampled_strain_rate is r for every element (1e-6: the displacement BC reproduces the
    motion to round-off of the positions, ~1e-16 m against 5e-4 m of stretch per interval),
    while the instantaneous rate of the kernels sees the same smooth motion (5%: centre rate
    from the half-step velocities, an O(r dt) difference)."""
    mesh = box_mesh((1e-3, 1e-3, 2e-3), (1, 1, 2))
    r = 50.0
    X = mesh.nodes

    def comp(k, power):
        return lambda t: (np.exp(power * r * t) - 1.0) * X[:, [k]]

    bcs = [NodalBC(np.arange(len(X)), (k,), "displacement", comp(k, p))
           for k, p in ((0, -0.5), (1, -0.5), (2, 1.0))]
    eng = Engine(mesh, {"box": PartSpec(elastic, "full")}, bcs=bcs)
    ds = run_dynamic(eng, RunSettings(end_time=2e-3, output_interval=1e-4, progress=False,
                                      energy_tolerance=1.0), strain_rate_interval=2e-4)
    var = ds["max_sampled_strain_rate"]
    np.testing.assert_allclose(var.values, r, rtol=1e-6)
    assert var.attrs["sampling_interval_s"] == 2e-4 and var.attrs["samples"] == 10
    assert "200 us" in var.attrs["long_name"]
    np.testing.assert_allclose(ds["max_effective_strain_rate"].values, r, rtol=0.05)
    assert "max_sampled_strain_rate" not in run_dynamic(
        eng, RunSettings(end_time=2.2e-3, output_interval=1e-4, progress=False,
                         energy_tolerance=1.0))
