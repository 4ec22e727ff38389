"""The float32 twins of the kernel modules (cordsim.precision): single precision throughout the
compiled element and law code, the same records as float64, the law against its float64 self,
and clear errors. The element-level verification in float32 (patch test, rigid rotation, energy,
thread invariance) sits beside the float64 tests it repeats, in test_solver_elements.py and
test_solver_dynamics.py."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from cordsim import precision
from cordsim.bench import CORD
from cordsim.materials import build, single_precision, viscoelastic
from cordsim.solver.model import PartSpec

EPS32 = float(np.finfo(np.float32).eps)


def test_a_twin_keeps_the_records_of_its_original(cord):
    """Parameter and state classes are the originals (the laws dispatch on them), the floats
    are float32, the kernels come from the twin module."""
    single = single_precision(cord)
    assert type(single.params) is viscoelastic.QLVParams
    assert precision.twin("cordsim.materials.viscoelastic").QLVParams is viscoelastic.QLVParams
    assert all(isinstance(v, np.float32) for v in (*single.params.G, single.params.elastic.K))
    assert single.kernel.py_func.__module__ == "cordsim.materials.ogden[float32]"
    assert single.new_state(4).history.dtype == np.float32


def _random_gradients(n: int, spread: float, seed: int = 7) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.eye(3) + spread * rng.standard_normal((n, 3, 3))


def test_the_float32_law_matches_its_float64_self(cord):
    """Stress, sound speed and energy of the QLV Ogden cord at 200 random deformation gradients
    with stretches within about +-30%, in float32 against float64: relative to the largest stress
    component, within 1e3 eps32 (1.2e-4): the inputs F are rounded to eps32, and the stress is a
    difference of terms up to K (J - 1) ~ 400 times the deviatoric stress (nu = 0.499), so
    round-off of J is amplified by that ratio; measured 1.7e-5."""
    single = single_precision(cord)
    worst = 0.0
    for F in _random_gradients(200, 0.1):
        if np.linalg.det(F) <= 0.2:
            continue
        s64, c64, w64 = cord.kernel(cord.params, cord.new_state(1), 0, F, 1e-4)
        s32, c32, w32 = single.kernel(single.params, single.new_state(1), 0,
                                      F.astype(np.float32), np.float32(1e-4))
        scale = np.abs(s64).max()
        worst = max(worst, np.abs(np.subtract(s32, s64)).max() / scale)
        assert c32 == pytest.approx(c64, rel=1e3 * EPS32)
        assert w32 == pytest.approx(w64, rel=1e3 * EPS32, abs=1e-3 * EPS32 * scale)
    assert worst <= 1e3 * EPS32


_SINGLE_PROBE = """
import re, sys, numpy as np
from cordsim import precision
from cordsim.materials import build
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.engine import Engine
from cordsim.solver.model import PartSpec
spec = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0,
        "viscoelastic": {"reading": "overstress", "prony": [{"G": 0.3, "beta_per_s": 10.0}]}}
mesh = box_mesh((2e-3, 2e-3, 2e-3), (2, 2, 2))
for formulation in ("full", "reduced"):
    Engine(mesh, {"box": PartSpec(build(spec), formulation, precision="float32")}).cycle()
DOUBLE = re.compile(r"(fpext|f(add|sub|mul|div) (fast )?double|x double>)")
stages = {"cordsim.solver.full_block": ("to_modes", "gauss_point", "element_sums", "f_bar",
                                        "element_response", "nodal_forces"),
          "cordsim.solver.reduced_block": ("kinematics", "hourglass", "response",
                                           "nodal_forces")}
from cordsim.materials.dispatch import _block_loop
loops = [(_block_loop, sig) for sig in _block_loop.signatures]
for module, names in stages.items():
    twin = precision.twin(module)
    loops += [(getattr(twin, n), sig) for n in names for sig in getattr(twin, n).signatures]
for f, sig in loops:
    ir = f.inspect_llvm(sig)
    print(f.py_func.__qualname__, " x float>" in ir, bool(DOUBLE.search(ir)))
"""


def test_the_float32_element_and_law_loops_are_single_and_vectorised(tmp_path):
    """Compiled in a fresh process with an empty disk cache (cached code cannot be inspected):
    every vectorised stage of both float32 element kernels and the law's block loop holds
    float32 vector code and no float64 arithmetic (a float64 constant or argument would promote
    the loop body, and with it the vector width would halve)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", _SINGLE_PROBE], capture_output=True, text=True,
                         env=env, timeout=900, check=True).stdout.split("\n")
    rows = [line.rsplit(" ", 2) for line in out if line.strip()]
    assert len(rows) >= 11
    assert [r[0] for r in rows if r[1] != "True" or r[2] != "False"] == []


def test_twin_functions_have_disk_cache_entries_of_their_own():
    """The twin's functions keep their source file (so the cache is stamped by the real
    source) under names of their own (so float64 and float32 entries never share an index)."""
    fb32 = precision.twin("cordsim.solver.full_block")
    from cordsim.solver import full_block
    assert fb32.gauss_point.py_func.__code__.co_filename == full_block.__file__
    assert fb32.gauss_point.py_func.__qualname__ == "float32.gauss_point"
    assert fb32.REAL is np.float32 and fb32.RELATIVE and not full_block.RELATIVE
    assert fb32.GAUSS_XI.dtype == np.float32


@pytest.mark.parametrize("key, value", [("precision", "float16"), ("precision", "double")])
def test_a_bad_precision_names_its_key_and_the_allowed(elastic, key, value):
    with pytest.raises(ValueError, match=f"{key} = '{value}'; allowed: float64, float32"):
        PartSpec(elastic, "full", precision=value)


def test_a_module_without_a_twin_is_refused():
    with pytest.raises(ValueError, match="has no float32 twin"):
        precision.twin("cordsim.solver.engine")


def test_effect_variants_are_refused_in_float32():
    """The gap study's effect variants run in float64 only: a float32 part with one is refused
    by name, before anything compiles."""
    damaged = build({**CORD, "damage": {"softening": 0.3, "energy_scale_Pa": 100.0,
                                             "beta": 0.1}})
    with pytest.raises(ValueError, match="material 'ogden\\+damage' carries effect variants"):
        single_precision(damaged)
