"""Element-level verification: patch tests, rigid rotation, inverted element, thread invariance
(the float32 element and law arithmetic of cordsim.precision beside float64)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numba
import numpy as np
import pytest
from numba import njit

from cordsim.precision import PRECISIONS
from cordsim.solver import hex8
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.engine import Engine
from cordsim.solver.errors import SimulationError
from cordsim.solver.model import NodalBC, PartSpec
from cordsim.solver.relax import relax

H = np.array([[1e-3, 2e-3, 0.0], [0.0, -1e-3, 3e-3], [1e-3, 0.0, 2e-3]])  # linear field grad


def distorted_cube():
    """2x2x2 cube of 10 mm with its one interior node moved off-centre (distorted elements)."""
    mesh = box_mesh((1e-2, 1e-2, 1e-2), (2, 2, 2))
    inner = np.flatnonzero(np.all(np.abs(mesh.nodes - 5e-3) < 1e-9, axis=1))
    mesh.nodes[inner] += np.array([1.3e-3, -0.8e-3, 0.6e-3])
    return mesh, inner


@pytest.mark.parametrize("formulation", ["full", "reduced"])
def test_patch_linear_field_exact(elastic, formulation):
    """Boundary nodes follow u = H X; after relaxation the interior node does too (exact for a
    linear field on a distorted mesh). Tolerance 1e-7 of |u|: the relaxation stops at a residual
    of 1e-10 of the force norm, which bounds the position error far below that."""
    mesh, inner = distorted_cube()
    boundary = np.setdiff1d(np.arange(len(mesh.nodes)), inner)
    bcs = [NodalBC(boundary[i:i + 1], (c,), "displacement",
                   (lambda t, u=float((mesh.nodes[boundary[i]] @ H.T)[c]): u))
           for i in range(boundary.size) for c in range(3)]
    eng = Engine(mesh, {"box": PartSpec(elastic, formulation)}, bcs=bcs)
    relax(eng, hold_time=1e-12, tolerance=1e-10)
    exact = mesh.nodes[inner] + mesh.nodes[inner] @ H.T
    u_scale = np.abs(mesh.nodes @ H.T).max()
    assert np.abs(eng.x[inner] - exact).max() < 1e-7 * u_scale


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("formulation", ["full", "reduced"])
def test_patch_equilibrium_of_the_exact_linear_field(elastic, formulation, precision):
    """Every node at u = H X: the interior node, shared by all 8 distorted elements, is in
    equilibrium. Its force residual, relative to the largest element force, stays within 20 eps /
    |H| (eps: the working precision's; F is held to eps, so a strain |H| = 3e-3 to eps / |H|
    relative; measured 4.6 (float64) and 1.9 (float32) of that)."""
    mesh, inner = distorted_cube()
    eng = Engine(mesh, {"box": PartSpec(elastic, formulation, precision=precision)})
    eng.x = mesh.nodes + mesh.nodes @ H.T
    eng.element_pass(1e-6, 0.0)
    eps = float(np.finfo(precision).eps)
    residual = np.abs(eng.f_int[inner]).max() / np.abs(eng.out.force).max()
    assert residual < 20 * eps / np.abs(H).max()


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("formulation", ["full", "reduced"])
def test_rigid_rotation_gives_no_stress(elastic, formulation, precision):
    """A 90 degree rotation about an oblique axis: the forces stay below those of a strain of
    20 eps (20 eps / 1% of the forces a 1% strain gives, E * 1% * face area; measured 2.3
    (float64) and 1.5 (float32) eps) and the stored energy vanishes to round-off."""
    mesh, _ = distorted_cube()
    eng = Engine(mesh, {"box": PartSpec(elastic, formulation, precision=precision)})
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + K + K @ K  # Rodrigues at 90 degrees: sin = 1, 1 - cos = 1
    eng.x = mesh.nodes @ R.T + 0.01
    eng.element_pass(1e-6, 0.0)
    f_ref = 1e6 * 0.01 * (5e-3) ** 2
    eps = float(np.finfo(precision).eps)
    assert np.abs(eng.f_int).max() < 20 * eps / 0.01 * f_ref
    assert np.abs(eng.out.stored).max() < 1e-12 * 1e6 * 1e-6


@pytest.mark.parametrize("formulation", ["full", "reduced"])
def test_inverted_element_raises_with_its_id(elastic, formulation):
    """Pushing the outer top edge of element 1 below its bottom face (mean dF_zz/dZ < 0, so
    the 1-point element inverts too; a single-corner inversion is seen by `full` only) raises
    naming element 1 of part 'box'."""
    mesh = box_mesh((2e-3, 1e-3, 1e-3), (2, 1, 1))
    eng = Engine(mesh, {"box": PartSpec(elastic, formulation)})
    eng.x[mesh.hexes[1, [5, 6]], 2] = -1.5e-3
    with pytest.raises(SimulationError) as info:
        eng.element_pass(1e-6, 0.0)
    assert info.value.element == 1 and info.value.part == "box"
    assert "element 1" in str(info.value) and "inverted" in str(info.value)


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_non_finite_node_coordinate_names_the_node(elastic, value):
    """The first bad node and its first element, the same on every repeat."""
    mesh = box_mesh((2e-3, 1e-3, 1e-3), (2, 1, 1))
    node = int(mesh.hexes[1, 6])
    mesh.nodes[node, 1] = value
    messages = set()
    for _ in range(3):
        with pytest.raises(SimulationError) as info:
            Engine(mesh, {"box": PartSpec(elastic, "full")})
        messages.add(str(info.value))
    first_user = int(np.flatnonzero((mesh.hexes == node).any(axis=1))[0])
    x, _, z = mesh.nodes[node].tolist()
    assert messages == {f"non-finite reference coordinate at node {node} ({x!r}, {value!r}, "
                        f"{z!r}) m, first used by element {first_user} (part 'box') at t = 0 s"}


def test_bad_formulation_rejected(elastic):
    with pytest.raises(ValueError, match="formulation = 'bogus'"):
        PartSpec(elastic, "bogus")


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("formulation", ["full", "reduced"])
def test_bitwise_identical_for_1_and_2_threads(elastic, formulation, precision):
    """Same input, same bits, in each precision: a short dynamic run on 1 and on 2 threads
    (threads used from 1 element per thread, so the 128 elements really are split)."""
    results = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        mesh = box_mesh((4e-3, 4e-3, 8e-3), (4, 4, 8))
        eng = Engine(mesh, {"box": PartSpec(elastic, formulation, precision=precision)},
                     bcs=[NodalBC(mesh.node_sets["zmin"], (0, 1, 2)),
                          NodalBC(mesh.node_sets["zmax"], (0,), "velocity", lambda t: 0.5)],
                     min_elements_per_thread=1)
        for _ in range(50):
            eng.cycle()
        results.append((eng.x.copy(), eng.out.work.copy(), eng.out.rate_max.copy()))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    for a, b in zip(*results):
        assert np.array_equal(a, b)


def test_material_state_follows_its_element_through_the_blocks(cord):
    """The QLV state of each point stays with its element however the part's element list is
    ordered and sliced (the block layout of cordsim.solver.full_block.point_index): 150 elements
    (two whole blocks of 64 and a partial one) run 20 cycles in mesh order, in reverse order and
    cut into slices that start inside blocks; forces, steps, work and every point's history
    agree bit for bit, element by element (each element's arithmetic is its own)."""
    from cordsim.solver.elements import point_rows

    def run(reverse, cuts):
        mesh = box_mesh((5e-3, 3e-3, 1e-2), (5, 3, 10))
        eng = Engine(mesh, {"box": PartSpec(cord, "full")},
                     bcs=[NodalBC(mesh.node_sets["zmin"], (0, 1, 2)),
                          NodalBC(mesh.node_sets["zmax"], (0, 2), "velocity",
                                  lambda t: -0.5)])
        part = eng.parts[0]
        if reverse:
            part.elems = part.elems[::-1].copy()  # the state is still zero: nothing to move

        def by_slices(fast, dt_mat, dt_prev):  # the engine's element pass, cut at ``cuts``
            if fast:
                for a, b in zip(cuts[:-1], cuts[1:]):
                    eng._part_slice(part, a, b, dt_mat, dt_prev)

        eng._run_elements = by_slices
        for _ in range(20):
            eng.cycle()
        history = part.state[0]
        points = point_rows("full", np.arange(part.elems.size))
        by_element = np.empty((part.elems.size, *history.shape[:-1], 8))
        by_element[part.elems] = np.moveaxis(history[..., points], -2, 0)
        return [eng.out.force, eng.out.dt, eng.out.work, by_element]

    plain = run(False, [0, 150])
    assert np.abs(plain[3]).max() > 0.0  # the histories really moved
    for reverse, cuts in ((True, [0, 150]), (False, [0, 37, 64, 101, 150]),
                          (True, [0, 5, 130, 150])):
        for a, b in zip(plain, run(reverse, cuts)):
            assert np.array_equal(a, b)


class _PressureParams(NamedTuple):
    p0: float


@njit
def _pressure_kernel(p, state, q, F, dt):
    """Test double: Cauchy stress -p0 I whatever F (not a material law; checks the element)."""
    return (-p.p0, -p.p0, -p.p0, 0.0, 0.0, 0.0), 1.0, 0.0


@dataclass(frozen=True)
class _PressureMaterial:
    name: str = "pressure"
    density: float = 1000.0
    params: _PressureParams = _PressureParams(1e3)
    kernel: object = _pressure_kernel
    wave_speed0: float = 1.0

    def new_state(self, n):
        return ()


def _volume(xe):
    """Trilinear hex volume by 2x2x2 Gauss (exact: det J is at most quadratic per direction)."""
    return sum(np.linalg.det(xe.T @ hex8.DN_GAUSS[g]) for g in range(8))


@pytest.mark.parametrize("formulation", ["full", "reduced"])
def test_pressure_force_equals_mean_dilatation_force(formulation):
    """With an element-constant pressure p the nodal force is -p dV/dx_a, the mean-dilatation
    (B-bar) force, on a distorted, deformed element; dV/dx by central differences of the exact
    volume (step 1e-7 of the size: truncation ~1e-14, round-off ~1e-9 relative). For `reduced`
    the 1-point volume gradient equals dV/dx only for a parallelepiped, so it is checked there
    on the undistorted cube. Tolerance 1e-6 relative."""
    mesh = box_mesh((1e-3, 1e-3, 1e-3), (1, 1, 1))
    rng = np.random.default_rng(3)
    if formulation == "full":
        mesh.nodes += rng.uniform(-1.5e-4, 1.5e-4, mesh.nodes.shape)
    eng = Engine(mesh, {"box": PartSpec(_PressureMaterial(), formulation)})
    eng.x = mesh.nodes @ np.array([[1.1, 0.2, 0.0], [0.0, 0.9, 0.1], [0.05, 0.0, 1.0]]).T
    if formulation == "full":
        eng.x += rng.uniform(-1e-4, 1e-4, eng.x.shape)
    eng.element_pass(1e-6, 0.0)
    xe = eng.x[mesh.hexes[0]]
    h = 1e-10
    dV = np.zeros((8, 3))
    for a in range(8):
        for i in range(3):
            xp, xm = xe.copy(), xe.copy()
            xp[a, i] += h
            xm[a, i] -= h
            dV[a, i] = (_volume(xp) - _volume(xm)) / (2 * h)
    expected = -1e3 * dV
    got = eng.f_int[mesh.hexes[0]]
    assert np.abs(got - expected).max() < 1e-6 * np.abs(expected).max()


def test_max_dt_bounds_the_step_and_is_validated(elastic):
    """``max_dt`` caps the step the engine takes (initial and every cycle) and leaves it alone
    where the stable step is smaller; a non-positive bound is refused with its name."""
    mesh = box_mesh((1e-3, 1e-3, 1e-3), (1, 1, 1))
    stable = Engine(mesh, {"box": PartSpec(elastic, "full")}).dt_half
    capped = Engine(mesh, {"box": PartSpec(elastic, "full")}, max_dt=0.25 * stable)
    assert capped.dt_half == 0.25 * stable
    capped.cycle()
    assert capped.dt_half == 0.25 * stable
    loose = Engine(mesh, {"box": PartSpec(elastic, "full")}, max_dt=4.0 * stable)
    assert loose.dt_half == stable
    with pytest.raises(ValueError, match="max_dt"):
        Engine(mesh, {"box": PartSpec(elastic, "full")}, max_dt=0.0)


def test_laws_outside_the_package_stay_out_of_the_disk_cache():
    """A parameter type defined outside cordsim (this test module's) runs through the uncached
    element kernels: in the cached ones' index it would make the cache unreadable for every
    process that cannot import its module (it broke the CI smoke run once)."""
    from cordsim.solver import elements

    mesh = box_mesh((1e-3, 1e-3, 1e-3), (1, 1, 1))
    for formulation in ("full", "reduced"):
        Engine(mesh, {"box": PartSpec(_PressureMaterial(), formulation)}).element_pass(1e-6, 0.0)
    from cordsim.materials import dispatch

    for cached, uncached in ((elements.full_cycle, elements.full_cycle_uncached),
                             (elements.reduced_cycle, elements.reduced_cycle_uncached),
                             (dispatch._block_loop, dispatch._block_loop_uncached)):
        assert not any("_PressureParams" in str(sig) for sig in cached.signatures)
        assert any("_PressureParams" in str(sig) for sig in uncached.signatures)
