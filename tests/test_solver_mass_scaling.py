"""Mass scaling: the step held at the target as elements stiffen (dynamic scaling), the nodal
mass equal to the physical mass plus the booked added mass, an energy balance that closes only
with the added mass's kinetic energy booked, and no effect where no element is below target.

The model: a 2 x 2 x 2 box of 1 mm elements of a stiffening Ogden law (alpha = 12.58, the
pia's exponent), symmetry planes x = 0, y = 0, z = 0, the top pressed down at constant velocity
to 45% compression; mass scaled to 10x the natural step. Uniaxial compression stretches the
sides, l^alpha grows, and with it the wave speed, so the step of a mass scaled once at t = 0
falls well below the target."""

from __future__ import annotations

import numpy as np
import pytest

from cordsim.materials import build
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.dynamics import run_dynamic
from cordsim.solver.engine import Engine
from cordsim.solver.model import NodalBC, PartSpec, RunSettings, symmetry

H = 2e-3  # box edge, m
STIFFENING = {"model": "ogden", "mu_Pa": 1000.0, "alpha": 12.58, "nu": 0.45,
              "density_kg_m3": 1000.0}
COMPRESSION = 0.45
DURATION = 0.5  # s: 0.9 /s; quasi-static: the box's lowest period is ~10 ms at 100x the mass


@pytest.fixture(scope="module")
def material():
    return build(STIFFENING)


def _engine(material, target_dt, dynamic):
    mesh = box_mesh((H, H, H), (2, 2, 2))
    s = mesh.node_sets
    speed = COMPRESSION * H / DURATION
    eng = Engine(mesh, {"box": PartSpec(material, "full")}, target_dt=target_dt,
                 dynamic_mass_scaling=dynamic,
                 bcs=[symmetry(s["xmin"], 0), symmetry(s["ymin"], 1), symmetry(s["zmin"], 2),
                      NodalBC(s["zmax"], (2,), "velocity", lambda t: -speed)])
    # start from the homogeneous (nearly isochoric) velocity field: no start-up wave
    rate = speed / H
    eng.v[:] = mesh.nodes * np.array([0.5 * rate, 0.5 * rate, -rate])
    return eng


def _natural_dt(material):
    return _engine(material, None, False).dt_half


def _run(eng):
    settings = RunSettings(end_time=DURATION, output_interval=DURATION / 100)
    return run_dynamic(eng, settings)


def test_dynamic_scaling_holds_the_step_and_books_the_mass(material):
    """Scaled once, the step falls to 0.29x the target by 45% compression (823 cycles);
    re-scaled every cycle it stays within 1% of it (measured: no step below 0.9957x, 464
    cycles; bulk viscosity in the step formula makes the re-scaled step come back slightly
    short). The nodal masses sum to the physical mass plus the added mass (round-off)."""
    target = 10.0 * _natural_dt(material)
    once = _engine(material, target, False)
    ds_once = _run(once)
    assert ds_once.dt.values[-1] < 0.35 * target
    eng = _engine(material, target, True)
    ds = _run(eng)
    assert ds.dt.values[1:].min() >= 0.99 * target
    assert eng.cycles < 0.6 * once.cycles
    assert eng.added_mass > once.added_mass
    assert np.diff(ds.added_mass.values).min() >= 0.0
    total = eng.physical_mass.sum() + eng.added_mass
    np.testing.assert_allclose(eng.mass.sum(), total, rtol=1e-12)


def test_dynamic_scaling_energy_balance_needs_the_booked_work(material):
    """The kinetic energy of mass added to moving nodes is no force's work: the balance error
    (which counts it) stays below 1e-6 of the internal energy (measured 1.5e-8, the unscaled
    run's own 1.7e-8), while the booked work is 1.7e-4 of it, so leaving it out would fail."""
    eng = _engine(material, 10.0 * _natural_dt(material), True)
    ds = _run(eng)
    internal = float(ds.internal_energy.sum("part").values[-1])
    booked = float(ds.mass_scaling_work.values[-1])
    assert np.abs(ds.energy_balance_error.values).max() < 1e-6 * internal
    assert booked > 1e-5 * internal


def test_dynamic_scaling_below_the_natural_step_changes_nothing(material):
    """A target under every element's step adds no mass: bit for bit the unscaled run."""
    target = 0.5 * _natural_dt(material)
    plain = _engine(material, None, False)
    scaled = _engine(material, target, True)
    for _ in range(200):
        plain.cycle()
        scaled.cycle()
    assert scaled.added_mass == 0.0
    np.testing.assert_array_equal(scaled.x, plain.x)
    np.testing.assert_array_equal(scaled.v, plain.v)


def test_dynamic_scaling_without_target_is_refused(material):
    with pytest.raises(ValueError, match="dynamic_mass_scaling = True needs a target_dt"):
        _engine(material, None, True)
