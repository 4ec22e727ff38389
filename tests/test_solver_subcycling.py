"""Subcycling (``Engine(subcycle=N)``): the partition, exact rigid motion, second-order
convergence to the unsubcycled solution, and an energy balance that closes at macro times.

The model: a 2 x 2 x 5 column of hexes (1 mm; the fourth layer 0.9 mm), fixed at z = 0
(symmetry planes x = 0, y = 0, z = 0), whose top layer is a 0.1 mm skin 100x stiffer, so the
skin's step is 1/90 of the column's (10x thinner, 10x the wave speed: the pia on the cord,
exaggerated). It starts in its first axial mode,
v_z = v0 sin(pi z / 2 L), and vibrates freely."""

from __future__ import annotations

import numpy as np
import pytest

from cordsim.materials import build
from cordsim.scenarios.impact_settings import ImpactSettings
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.dynamics import run_dynamic
from cordsim.solver.engine import Engine
from cordsim.solver.full_block import S
from cordsim.solver.model import NodalBC, PartSpec, RunSettings, symmetry

CORE = {"model": "ogden", "mu_Pa": 1000.0, "alpha": 4.0, "nu": 0.45, "density_kg_m3": 1000.0}
SKIN = {**CORE, "mu_Pa": 100_000.0}
LEVELS = np.array([0.0, 1.0, 2.0, 3.0, 3.9, 4.0]) * 1e-3  # z of the node layers, m
V0 = 0.05  # m/s, peak of the initial mode
DURATION = 5e-3  # s: 0.7 of the mode's period (~7 ms: top displacement peaks at 1.7 ms)


def _column(levels=LEVELS):
    mesh = box_mesh((2e-3, 2e-3, levels[-1]), (2, 2, 5))
    mesh.nodes[:, 2] = levels[np.rint(mesh.nodes[:, 2] / (levels[-1] / 5)).astype(int)]
    mesh.part = (mesh.nodes[mesh.hexes, 2].mean(axis=1) > levels[4]).astype(np.int8)
    mesh.part_names = ("core", "skin")
    return mesh


def _engine(subcycle, dt_safety=0.9, viscosity=True, core=None, bcs=None, levels=LEVELS,
            v0=V0):
    mesh = _column(levels)
    s = mesh.node_sets
    q = {} if viscosity else {"bulk_q1": 0.0, "bulk_q2": 0.0}
    if bcs is None:
        bcs = [symmetry(s["xmin"], 0), symmetry(s["ymin"], 1), symmetry(s["zmin"], 2)]
    eng = Engine(mesh, {"core": PartSpec(core or build(CORE), "full"),
                        "skin": PartSpec(build(SKIN), "full")},
                 bcs=bcs, dt_safety=dt_safety, subcycle=subcycle, **q)
    eng.v[:, 2] = v0 * np.sin(0.5 * np.pi * mesh.nodes[:, 2] / levels[-1])
    return eng, mesh


def _top_history(subcycle, dt_safety, viscosity=True, duration=DURATION / 2):
    """Mean z displacement of the top face on a common time grid (linear interpolation)."""
    eng, mesh = _engine(subcycle, dt_safety, viscosity)
    top = mesh.node_sets["zmax"]
    t, u = [0.0], [0.0]
    while eng.t < duration:
        eng.cycle()
        t.append(eng.t)
        u.append(float(np.mean(eng.x[top, 2] - mesh.nodes[top, 2])))
    return np.interp(np.linspace(0.0, 0.98 * duration, 400), t, u)


def test_partition_and_state_order(cord):
    """Small nodes: the skin's two layers; every-cycle elements: the skin and the core layer
    under it; the rest once per macro step. The material state follows its element."""
    eng, mesh = _engine(4, core=cord)  # the Table 1 cord: a QLV history to reorder
    core = eng.parts[0]
    history = core.state[0]  # (1 + terms, 6, points)
    history[...] = np.arange(history.shape[-1])  # each point's value is its original index
    original = core.elems.copy()
    clock = eng.subcycling
    clock.partition()  # what the first subcycled cycle does
    z = mesh.nodes[:, 2]
    assert np.array_equal(np.flatnonzero(clock.small_node), np.flatnonzero(z >= LEVELS[4] - 1e-9))
    zc = mesh.nodes[mesh.hexes, 2].mean(axis=1)
    assert np.array_equal(np.sort(clock.fast_elems), np.flatnonzero(zc > LEVELS[3]))
    assert core.n_fast == 4 and eng.parts[1].n_fast == 4
    assert np.array_equal(np.sort(core.elems), original)
    # the state of Gauss point g of the element at position i is at 8 S (i // S) + S g + i % S
    # (blocks of S elements, Gauss-point major); after the reordering it holds what the point
    # of the same g held at the element's old position j
    def point(i, g):
        return 8 * S * (i // S) + S * g + i % S

    moved_from = np.searchsorted(original, core.elems)
    slots = np.arange(core.elems.size)
    for g in range(8):
        assert np.array_equal(history[1, 3, point(slots, g)], point(moved_from, g))


def test_moving_bc_nodes_are_small():
    """Nodes whose velocity is prescribed are kicked every cycle, whatever their elements."""
    mesh = _column()
    s = mesh.node_sets
    pull = NodalBC(s["zmin"], (2,), "velocity", lambda t: -0.01)
    eng, _ = _engine(4, bcs=[symmetry(s["xmin"], 0), symmetry(s["ymin"], 1), pull])
    eng.cycle()
    assert eng.subcycling.small_node[s["zmin"]].all()


def test_a_restarted_clock_opens_a_macro_step():
    """A clock restarted mid-macro-step (t = 0, cycles = 0: what dynamic relaxation's hand-over
    does) opens a new macro step at once; a stale one, closing at the relaxation's pseudo-time,
    once froze the cord's inside for the whole impact."""
    eng, _ = _engine(4)
    eng.cycle()
    eng.cycle()
    assert not eng.synchronized
    eng.t, eng.cycles = 0.0, 0
    eng.cycle()
    assert eng.synchronized


def test_uniform_translation_is_exact():
    """A free column moving as a rigid body: no strain, so every node stays on x = X + v t
    although the large nodes are kicked only every fourth cycle. Round-off only: positions
    to 1e-12 of the size; velocities to 1e-10 m/s (a 1e-16 position error is a strain of ~4e-15
    in the 0.1 mm skin, whose ~47 m/s wave turns it into ~2e-13 m/s per cycle; measured
    5.6e-12 after 200 cycles)."""
    eng, mesh = _engine(4, bcs=[])
    v = np.array([0.3, -0.2, 0.1])
    eng.v[:] = v
    for _ in range(200):
        eng.cycle()
    assert np.abs(eng.x - (mesh.nodes + v * eng.t)).max() < 1e-12 * np.abs(mesh.nodes).max()
    assert np.abs(eng.v - v).max() < 1e-10


def test_converges_at_second_order_to_the_unsubcycled_solution():
    """Without bulk viscosity (whose half-step lag makes any run first order), halving the
    step twice over 0.36 periods: the subcycled top displacement converges at observed order 2
    (measured 1.83; asserted 1.6-2.4), and its difference from the unsubcycled run, 5.6e-5 of
    the amplitude at dt_safety = 0.9, shrinks 16.0x (second order: 16; asserted >= 12)."""
    safeties = (0.9, 0.45, 0.225)
    sub = [_top_history(4, s, viscosity=False) for s in safeties]
    plain = [_top_history(1, s, viscosity=False) for s in safeties]
    amplitude = np.abs(plain[-1]).max()
    d1 = np.abs(sub[0] - sub[1]).max() / amplitude
    d2 = np.abs(sub[1] - sub[2]).max() / amplitude
    assert 1.6 <= np.log2(d1 / d2) <= 2.4
    gap = [np.abs(a - b).max() / amplitude for a, b in zip(sub, plain)]
    assert gap[2] * 12.0 <= gap[0]


def test_energy_balance_closes_at_macro_times():
    """With bulk viscosity: the balance error at every history row (written at macro times
    only) stays below 1e-3 of the largest energy (measured 2.5e-4 at N = 4 over 20 ms; the
    unsubcycled run 1.9e-5), and the core's inner elements run once per four cycles."""
    eng, _ = _engine(4)
    macro = []
    eng_cycle = eng.cycle

    def counted():
        dt = eng_cycle()
        macro.append(eng.synchronized)
        return dt

    eng.cycle = counted
    ds = run_dynamic(eng, RunSettings(end_time=4 * DURATION, output_interval=DURATION / 50))
    emax = max(float(ds.kinetic_energy.max()), float(ds.internal_energy.sum("part").max()))
    assert np.abs(ds.energy_balance_error).max() <= 1e-3 * emax
    assert ds.sizes["time"] > 150
    # a macro step is N cycles, or N + 1 where the skin's step fell by more than the 1% slack
    # (measured: 2,725 macro steps in 11,025 cycles, 1.1% fewer than 11,025 / 4)
    assert 0.97 * len(macro) / 4.0 <= sum(macro) <= len(macro) / 4.0 + 1


#: the column with a thin bottom layer: 0.0415 mm, whose step (0.0415 mm / c) is 4.15 x the skin's
#: (0.1 mm / 10 c), so at N = 4 it is a large element that binds the macro step once it is
#: compressed by ~4%; the initial mode at FAST_V0 compresses it by up to 25%
THIN_BOTTOM = np.array([0.0, 0.0415, 1.0, 2.0, 3.9, 4.0]) * 1e-3
FAST_V0 = 0.8  # m/s


def _run(subcycle, duration=DURATION):
    """The thin-bottom column to ``duration``: the top face's mean z displacement at the macro
    times, the cycles and the engine."""
    eng, mesh = _engine(subcycle, levels=THIN_BOTTOM, v0=FAST_V0)
    top = mesh.node_sets["zmax"]
    t, u = [0.0], [0.0]
    while eng.t < duration:
        eng.cycle()
        if eng.synchronized:
            t.append(eng.t)
            u.append(float(np.mean(eng.x[top, 2] - mesh.nodes[top, 2])))
    return np.interp(np.linspace(0.0, 0.98 * duration, 400), t, u), eng


def test_a_compressed_large_element_is_promoted_not_obeyed():
    """Compressed, the thin bottom layer would hold the macro step below four of the skin's
    steps; instead its nodes become small at a macro time (one promotion) and the run keeps the
    skin's step: cycles within 1% of the unsubcycled run's (measured +0.3%; without the
    promotion +5.6%, the small step falling with the layer's), the top displacement within
    1e-3 of the unsubcycled run's amplitude (measured 2.5e-4, as without the promotion)."""
    plain, ref = _run(1)
    sub, eng = _run(4)
    clock = eng.subcycling
    assert clock.promotions == 1
    z = eng.X[:, 2]
    assert np.array_equal(np.flatnonzero(clock.small_node), np.flatnonzero(
        (z <= THIN_BOTTOM[1] + 1e-9) | (z >= THIN_BOTTOM[4] - 1e-9)))
    assert abs(eng.cycles / ref.cycles - 1.0) < 0.01
    assert np.abs(sub - plain).max() <= 1e-3 * np.abs(plain).max()


def test_the_energy_balance_closes_across_a_promotion():
    """A promoted node's kick at its promotion spans half the closed macro step and half its
    next small step: the balance error of the thin-bottom run stays below 2e-4 of the largest
    energy (measured 1.43e-4; kicking the promoted nodes as small ones at once, with half the
    last small step instead of half the macro step, gives 3.2e-4)."""
    eng, _ = _engine(4, levels=THIN_BOTTOM, v0=FAST_V0)
    ds = run_dynamic(eng, RunSettings(end_time=4 * DURATION, output_interval=DURATION / 50))
    assert eng.subcycling.promotions == 1
    emax = max(float(ds.kinetic_energy.max()), float(ds.internal_energy.sum("part").max()))
    assert np.abs(ds.energy_balance_error).max() <= 2e-4 * emax


@pytest.mark.parametrize("kwargs, key", [({"subcycle": 0}, "subcycle"),
                                         ({"subcycle": 2.5}, "subcycle"),
                                         ({"subcycle": 2, "target_dt": 1e-6,
                                           "dynamic_mass_scaling": True}, "subcycle")])
def test_bad_subcycle_is_refused(kwargs, key):
    mesh = _column()
    with pytest.raises(ValueError, match=key):
        Engine(mesh, {"core": PartSpec(build(CORE), "full"), "skin": PartSpec(build(SKIN), "full")},
               **kwargs)


def test_bad_impact_subcycle_is_refused():
    with pytest.raises(ValueError, match="subcycle"):
        ImpactSettings(subcycle=0)
