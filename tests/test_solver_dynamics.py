"""Dynamic verification: wave speed, energy conservation, bending vs beam theory, symmetry."""

from __future__ import annotations

import numpy as np
import pytest

from cordsim.precision import PRECISIONS
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.dynamics import run_dynamic
from cordsim.solver.engine import Engine
from cordsim.solver.model import NodalBC, PartSpec, RunSettings, symmetry


@pytest.mark.parametrize("precision", PRECISIONS)
def test_dilatational_wave_arrival(elastic, precision):
    """Uniaxial-strain bar (lateral motion fixed) pulled at one end at v0: behind the front the
    mid-length node moves as u = v0 (t - t_arrival), t_arrival = (L/2) / c with
    c = sqrt((K + 4/3 G)/rho). The arrival is the intercept of a line fitted to u(t) between
    the front's passage and the return of the free-end reflection, so the discrete front's
    ringing averages out. Tension, so bulk viscosity is off. Tolerance 1%: the fitted mean
    speed of an 80-element chain at Courant number 0.9 (measured 0.3%), in either precision."""
    L = 40e-3
    mesh = box_mesh((1e-3, 1e-3, L), (1, 1, 80))
    v0 = -0.01
    eng = Engine(mesh, {"box": PartSpec(elastic, "full", precision=precision)},
                 bcs=[NodalBC(np.arange(len(mesh.nodes)), (0, 1)),
                      NodalBC(mesh.node_sets["zmin"], (2,), "velocity", lambda t: v0)])
    p = elastic.params
    c = np.sqrt((p.K + 4.0 / 3.0 * p.G) / elastic.density)
    mid = np.flatnonzero(np.isclose(mesh.nodes[:, 2], L / 2))
    t, u = [], []
    while eng.t < 1.4 * L / c:
        eng.cycle()
        if eng.t > 0.7 * L / c:
            t.append(eng.t)
            u.append((eng.x[mid, 2] - mesh.nodes[mid, 2]).mean())
    slope, intercept = np.polyfit(t, u, 1)
    assert slope == pytest.approx(v0, rel=0.01)
    assert -intercept / slope == pytest.approx(0.5 * L / c, rel=0.01)


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("formulation", ["full", "reduced"])
def test_energy_conserved_in_elastic_vibration(elastic, formulation, precision):
    """Cantilever released with a bending velocity field, no bulk viscosity: kinetic + internal
    (+ hourglass) stays within 1% of its initial value over about one period (~10 ms, first
    bending mode of the 2 x 2 x 10 mm beam: f = 0.56 sqrt(EI / rho A L^4) = 102 Hz), with the
    element and law arithmetic in either precision."""
    mesh = box_mesh((2e-3, 2e-3, 10e-3), (2, 2, 10))
    eng = Engine(mesh, {"box": PartSpec(elastic, formulation, precision=precision)},
                 bulk_q1=0.0, bulk_q2=0.0,
                 bcs=[NodalBC(mesh.node_sets["zmin"], (0, 1, 2))])
    eng.v[:, 0] = 0.05 * (mesh.nodes[:, 2] / 10e-3) ** 2
    ds = run_dynamic(eng, RunSettings(end_time=12e-3, output_interval=5e-5))
    total = (ds.kinetic_energy + ds.internal_energy.sum("part") + ds.hourglass_energy).values
    assert ds.kinetic_energy.min() < 0.2 * ds.kinetic_energy[0]  # it really oscillated
    assert np.abs(total - total[0]).max() < 0.01 * total[0]
    assert np.abs(ds.energy_balance_error).max() < 0.01 * total[0]


def _first_bending_period(elastic, formulation):
    """Period of the first bending mode of a clamped 2 x 2 x 20 mm cantilever (4 x 4 x 20
    elements): release with the Euler-Bernoulli first-mode velocity shape, take the tip
    displacement's zero crossings (0 at t = 0, T/2, T)."""
    mesh = box_mesh((2e-3, 2e-3, 20e-3), (4, 4, 20))
    eng = Engine(mesh, {"box": PartSpec(elastic, formulation)}, bulk_q1=0.0, bulk_q2=0.0,
                 bcs=[NodalBC(mesh.node_sets["zmin"], (0, 1, 2))])
    k = 1.875 * mesh.nodes[:, 2] / 20e-3
    eng.v[:, 0] = 0.005 * (np.cosh(k) - np.cos(k) - 0.7341 * (np.sinh(k) - np.sin(k)))
    tip = mesh.node_sets["zmax"]
    eng.cycle()
    crossings, last = [0.0], eng.x[tip, 0].mean() - mesh.nodes[tip, 0].mean()
    while len(crossings) < 3:
        eng.cycle()
        now = eng.x[tip, 0].mean() - mesh.nodes[tip, 0].mean()
        if np.sign(now) != np.sign(last):
            crossings.append(eng.t - eng.dt_half * now / (now - last))
        last = now
    return crossings[2] - crossings[0]


@pytest.mark.slow
def test_bending_full_reduced_and_beam_theory(elastic):
    """First bending period vs Euler-Bernoulli, T1 = 2 pi / 1.875^2 sqrt(rho A L^4 / (EI)).
    Shear and rotary inertia lengthen an L/h = 10 beam's period by ~1.5%. The fully integrated
    trilinear hex is too stiff in bending (parasitic shear, like LS-DYNA's ELFORM 2): measured
    T_full = 0.966 T_beam; the 1-point element with kappa = 0.1 hourglass springs is slightly
    soft: T_reduced = 1.026 T_beam. They bracket the beam: each within 5% of it, within 7% of
    each other (these bounds catch a wrong mass, modulus or hourglass scaling, which move the
    period by tens of %)."""
    E, rho, b, L = 1e6, 1000.0, 2e-3, 20e-3
    I, A = b**4 / 12, b * b
    T_beam = 2 * np.pi / 1.875**2 * np.sqrt(rho * A * L**4 / (E * I))
    T_full = _first_bending_period(elastic, "full")
    T_red = _first_bending_period(elastic, "reduced")
    print("periods / beam theory:", T_full / T_beam, T_red / T_beam)
    assert T_full == pytest.approx(T_beam, rel=0.05)
    assert T_red == pytest.approx(T_beam, rel=0.05)
    assert T_red == pytest.approx(T_full, rel=0.07)
    assert T_full < T_beam * 1.015 < T_red  # bracket the Timoshenko value


def test_quarter_model_equals_full_model(elastic):
    """A block on a support, pressed on a central top patch: the quarter model (symmetry planes
    x = 0, z = 0) gives the nodal displacements of the full model's quarter to 1e-9 of the
    maximum displacement (round-off only: the two runs are the same equations)."""
    def build(full):
        origin = (-4e-3 if full else 0.0, 0.0, -4e-3 if full else 0.0)
        n = (8 if full else 4, 4, 8 if full else 4)
        mesh = box_mesh((8e-3 if full else 4e-3, 4e-3, 8e-3 if full else 4e-3), n, origin)
        X = mesh.nodes
        patch = np.flatnonzero(np.isclose(X[:, 1], 4e-3) & (np.abs(X[:, 0]) <= 2e-3 + 1e-9)
                               & (np.abs(X[:, 2]) <= 2e-3 + 1e-9))
        bcs = [NodalBC(mesh.node_sets["ymin"], (1,)),
               NodalBC(patch, (1,), "velocity", lambda t: -0.2)]
        if not full:
            bcs += [symmetry(mesh.node_sets["xmin"], 0), symmetry(mesh.node_sets["zmin"], 2)]
        eng = Engine(mesh, {"box": PartSpec(elastic, "full")}, bcs=bcs)
        ds = run_dynamic(eng, RunSettings(end_time=2e-3, output_interval=1e-3,
                                          field_times=(2e-3,)))
        return X, ds.displacement.values[-1]
    Xf, uf = build(True)
    Xq, uq = build(False)
    key = {tuple(np.round(p * 1e6).astype(int)): i for i, p in enumerate(Xf)}
    idx = np.array([key[tuple(np.round(p * 1e6).astype(int))] for p in Xq])
    assert np.abs(uq - uf[idx]).max() < 1e-9 * np.abs(uf).max()
    assert np.abs(uf).max() > 1e-4  # the block was really pressed


def test_block_bounces_on_rigid_plane_with_energy_balance(elastic):
    """Contact interface in the time loop: a 4 mm elastic cube dropped at 0.5 m/s onto a fixed
    rigid plane (frictionless) bounces back. Checks: the contact pair's force enters the
    histories, the cube leaves upwards, and the energy balance (contact work counted as external
    work on the nodes) closes within 2% of the initial kinetic energy (penalty contact with
    leapfrog conserves energy to O(dt^2); bulk viscosity dissipation stays inside internal)."""
    from cordsim.solver.contact import ContactPair
    from cordsim.solver.rigid import Plane, PrescribedBody

    mesh = box_mesh((4e-3, 4e-3, 4e-3), (2, 2, 2), origin=(0.0, 1e-5, 0.0))
    support = PrescribedBody(Plane((0.0, 1.0, 0.0)), (0.0, 0.0, 0.0), lambda t: np.zeros(3))
    pair = ContactPair(support, mesh.node_sets["ymin"], friction=0.0)
    eng = Engine(mesh, {"box": PartSpec(elastic, "full")}, contacts=[pair], bodies=[support])
    eng.v[:, 1] = -0.5
    ke0 = 0.5 * eng.mass.sum() * 0.25
    ds = run_dynamic(eng, RunSettings(end_time=1e-3, output_interval=1e-5))
    assert ds.contact_force.sel(component="y").min() < -1e-3  # plane pushed down by the cube
    assert eng.v[:, 1].mean() > 0.3  # bounced: most of the 0.5 m/s comes back
    assert np.abs(ds.energy_balance_error).max() < 0.02 * ke0
