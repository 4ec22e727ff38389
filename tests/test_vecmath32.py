"""Accuracy, special values and loop vectorisation of cordsim.materials.vecmath32 (float32),
against NumPy's float64 functions.

Errors are in ulps of float32 at the float64 reference (np.spacing of its float32 rounding):
the reference is exact to float32's eyes, so a bound of 2 ulp is the function's own error. The
disk-cache reload is tested beside the float64 functions' (test_vecmath.py).
"""

from __future__ import annotations

import math
from functools import partial
import numpy as np
import pytest

from cordsim.materials import vecmath32 as vm
from test_vecmath import _apply as apply_loop
from test_vecmath import _loop, _loop_pair, _same, _signed_logspace

N = 200_000
F32 = np.float32
TINY32 = float(np.finfo(np.float32).smallest_subnormal)
ULP1 = float(np.spacing(F32(1.0)))
NAMES = ("exp", "expm1", "log", "log1p", "acos")


_LOOPS = {name: _loop(getattr(vm, name)) for name in NAMES}


_loop_cos_sin = _loop_pair(vm.cos_sin)
_apply = partial(apply_loop, loops=_LOOPS, dtype=np.float32)


def _max_ulps(got, x, reference):
    """Largest error of ``got`` against ``reference`` (a float64 function) at the float32
    inputs ``x``, in float32 ulps of the reference."""
    ref = reference(np.asarray(x, dtype=np.float32).astype(np.float64))
    assert np.all(np.isfinite(ref))
    spacing = np.spacing(np.abs(ref).astype(np.float32)).astype(np.float64)
    return float(np.max(np.abs(got.astype(np.float64) - ref) / spacing))


@pytest.fixture
def rng():
    return np.random.default_rng(20261225)


def test_exp_accuracy(rng):
    ln2 = math.log(2.0)
    x = np.concatenate([rng.uniform(-87.0, 88.7, N), rng.uniform(-1.0, 1.0, N),
                        _signed_logspace(rng, -30, 0),
                        (np.arange(-125, 127) + 0.5) * ln2, np.arange(-125, 127) * ln2])
    x = x[(x > -87.0) & (x < 88.7)].astype(np.float32)
    assert _max_ulps(_apply("exp", x), x, np.exp) <= 2.0


def test_exp_gradual_underflow(rng):
    """Subnormal results are within one subnormal spacing of the rounded reference."""
    x = rng.uniform(-103.9, -87.4, N).astype(np.float32)
    ref = np.exp(x.astype(np.float64))
    assert np.max(np.abs(_apply("exp", x) - ref)) <= TINY32


@pytest.mark.parametrize("x, expected", [
    (0.0, 1.0), (-0.0, 1.0), (math.inf, math.inf), (-math.inf, 0.0), (math.nan, math.nan),
    (1e-30, 1.0), (TINY32, 1.0), (88.8, math.inf), (100.0, math.inf), (-104.0, 0.0),
    (-1e30, 0.0),
])
def test_exp_special(x, expected):
    assert _same(vm.exp(F32(x)), expected)


def test_expm1_accuracy(rng):
    x = np.concatenate([rng.uniform(-20.0, 88.7, N), rng.uniform(-2.0, 2.0, N),
                        _signed_logspace(rng, -8, 0.5), np.arange(-26, 127) * math.log(2.0)])
    x = x[x < 88.7].astype(np.float32)
    assert _max_ulps(_apply("expm1", x), x, np.expm1) <= 3.0


@pytest.mark.parametrize("name, reference", [("expm1", np.expm1), ("log1p", np.log1p)])
def test_tiny_argument_returns_x(rng, name, reference):
    x = _signed_logspace(rng, -44, -8, 1000).astype(np.float32)
    assert np.array_equal(_apply(name, x), x)


@pytest.mark.parametrize("x, expected", [
    (0.0, 0.0), (-0.0, -0.0), (math.inf, math.inf), (-math.inf, -1.0), (math.nan, math.nan),
    (-20.0, -1.0), (88.8, math.inf),
])
def test_expm1_special(x, expected):
    assert _same(vm.expm1(F32(x)), expected)


def test_log_accuracy(rng):
    x = np.concatenate([10.0 ** rng.uniform(-37.5, 38.5, N), rng.uniform(0.5, 2.0, N),
                        1.0 + _signed_logspace(rng, -7, -1)]).astype(np.float32)
    assert _max_ulps(_apply("log", x), x, np.log) <= 2.0


def test_log_subnormal(rng):
    x = (10.0 ** rng.uniform(-44.8, -38.0, 1000)).astype(np.float32)
    x = x[x > 0]
    assert _max_ulps(_apply("log", x), x, np.log) <= 2.0


@pytest.mark.parametrize("x, expected", [
    (1.0, 0.0), (0.0, -math.inf), (-0.0, -math.inf), (-1.0, math.nan), (math.inf, math.inf),
    (math.nan, math.nan),
])
def test_log_special(x, expected):
    assert _same(vm.log(F32(x)), expected)


def test_log1p_accuracy(rng):
    x = np.concatenate([rng.uniform(-0.999, 10.0, N), _signed_logspace(rng, -7, -1),
                        10.0 ** rng.uniform(0, 38, N)]).astype(np.float32)
    assert _max_ulps(_apply("log1p", x), x, np.log1p) <= 3.0


@pytest.mark.parametrize("x, expected", [
    (0.0, 0.0), (-0.0, -0.0), (-1.0, -math.inf), (-2.0, math.nan), (math.inf, math.inf),
    (math.nan, math.nan),
])
def test_log1p_special(x, expected):
    assert _same(vm.log1p(F32(x)), expected)


def test_acos_accuracy(rng):
    """Absolute error: a few ulp of pi/2 over [-1, 1], and relative accuracy near x = 1 where
    acos is small (the half-angle form's exact argument)."""
    x = np.concatenate([rng.uniform(-1.0, 1.0, N), 1.0 - 10.0 ** rng.uniform(-7, -1, N)])
    x = x.astype(np.float32)
    got = _apply("acos", x)
    err = np.abs(got.astype(np.float64) - np.arccos(x.astype(np.float64)))
    assert np.max(err) <= 4 * float(np.spacing(F32(np.pi / 2)))
    near = x > 0.9
    assert _max_ulps(got[near], x[near], np.arccos) <= 3.0


@pytest.mark.parametrize("x, expected", [
    (1.0, 0.0), (-1.0, float(F32(np.pi))), (0.0, float(F32(np.pi / 2))), (1.5, math.nan),
    (math.nan, math.nan),
])
def test_acos_special(x, expected):
    assert _same(vm.acos(F32(x)), expected)


def test_cos_sin_accuracy(rng):
    x = np.concatenate([rng.uniform(-4.0, 4.0, N), np.arange(-2, 3) * np.pi / 4]).astype(F32)
    c, s = np.empty_like(x), np.empty_like(x)
    _loop_cos_sin(x, c, s)
    x64 = x.astype(np.float64)
    err = max(np.max(np.abs(c - np.cos(x64))), np.max(np.abs(s - np.sin(x64))))
    assert err <= 2 * ULP1


def test_cos_sin_special():
    assert _same(vm.cos_sin(F32(-0.0))[1], -0.0)
    assert all(math.isnan(v) for v in vm.cos_sin(F32(math.inf)))


@pytest.mark.parametrize("name", [*NAMES, "cos_sin"])
def test_loop_vectorises_in_single_precision(name):
    """A loop over a float32 array compiles to float32 vector code and stays single throughout:
    no float64 value (a float64 constant would promote the body) and no libm call."""
    loop = _loop_cos_sin if name == "cos_sin" else _LOOPS[name]
    a = np.linspace(0.1, 0.9, 64).astype(np.float32)
    if name == "cos_sin":
        loop(a, np.empty_like(a), np.empty_like(a))
    else:
        loop(a, np.empty_like(a))
    llvm_ir = loop.inspect_llvm(loop.signatures[0])
    assert " x float>" in llvm_ir and "double" not in llvm_ir


@pytest.mark.parametrize("name", [*NAMES, "cos_sin"])
def test_scalar_call_matches_loop(name, rng):
    """The vectorised loop and the scalar function give the same bits (no FMA contraction)."""
    x = {"acos": rng.uniform(-1.0, 1.0, 500), "log": 10.0 ** rng.uniform(-37, 37, 500),
         "log1p": rng.uniform(-0.9, 5.0, 500), "cos_sin": rng.uniform(-4.0, 4.0, 500),
         }.get(name, rng.uniform(-30.0, 30.0, 500)).astype(np.float32)
    f = getattr(vm, name)
    scalar = np.array([f(v) for v in x], dtype=np.float32)
    if name == "cos_sin":
        c, s = np.empty_like(x), np.empty_like(x)
        _loop_cos_sin(x, c, s)
        looped = np.stack([c, s], axis=1)
    else:
        looped = _apply(name, x)
    assert np.array_equal(looped, scalar)
