"""Accuracy, special values and loop vectorisation of cordsim.materials.vecmath, against NumPy.

Errors are in ulps of NumPy's result (np.spacing), which is itself within about half an ulp of
the true value, so a bound of 2 ulp here leaves ~1.5 ulp for the function under test.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest
from numba import njit

from cordsim.materials import vecmath as vm

N = 200_000
DBL_MAX = np.finfo(np.float64).max
TINY = 5e-324  # smallest subnormal
ULP1 = np.spacing(1.0)


def _loop(f):
    """The vectorisation-shaped caller: one compiled loop over an array."""

    @njit
    def loop(a, out):
        for i in range(a.shape[0]):
            out[i] = f(a[i])

    return loop


_LOOPS = {name: _loop(getattr(vm, name))
          for name in ("exp", "expm1", "log", "log1p", "acos", "erf")}


def _loop_pair(f):
    """The same for a function of two results (cos_sin)."""

    @njit
    def loop(a, c, s):
        for i in range(a.shape[0]):
            c[i], s[i] = f(a[i])

    return loop


_loop_cos_sin = _loop_pair(vm.cos_sin)


def _apply(name, x, loops=_LOOPS, dtype=np.float64):
    """``loops[name]`` over ``x`` as a contiguous ``dtype`` array."""
    x = np.ascontiguousarray(x, dtype=dtype)
    out = np.empty_like(x)
    loops[name](x, out)
    return out


def _cos_sin(x):
    x = np.ascontiguousarray(x, dtype=np.float64)
    c, s = np.empty_like(x), np.empty_like(x)
    _loop_cos_sin(x, c, s)
    return c, s


def _max_ulps(got, ref):
    assert np.all(np.isfinite(ref))
    return float(np.max(np.abs(got - ref) / np.spacing(np.abs(ref))))


def _signed_logspace(rng, lo, hi, n=N):
    return rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(lo, hi, n)


@pytest.fixture
def rng():
    return np.random.default_rng(20240611)


def _same(a, b):
    """Equal including NaN and the sign of zero."""
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


# --------------------------------------------------------------------------------------------
# exp


def test_exp_accuracy(rng):
    ln2 = math.log(2.0)
    x = np.concatenate([
        rng.uniform(-708.0, 708.0, N),
        rng.uniform(-1.0, 1.0, N),
        _signed_logspace(rng, -300, 0),
        # reduction boundaries (x near (k + 1/2) ln 2) and exact multiples of ln 2
        (np.arange(-1020, 1020) + 0.5) * ln2 + rng.uniform(-1e-12, 1e-12, 2040),
        np.arange(-1020, 1020) * ln2,
    ])
    x = x[np.abs(x) <= 708.0]
    assert _max_ulps(_apply("exp", x), np.exp(x)) <= 2.0


def test_exp_gradual_underflow(rng):
    """Subnormal results are within one subnormal spacing of libm's."""
    x = rng.uniform(-745.2, -708.4, N)
    ref = np.exp(x)
    got = _apply("exp", x)
    assert np.max(np.abs(got - ref)) <= TINY


@pytest.mark.parametrize("x, expected", [
    (0.0, 1.0), (-0.0, 1.0), (math.inf, math.inf), (-math.inf, 0.0), (math.nan, math.nan),
    (1e-300, 1.0), (-1e-300, 1.0), (TINY, 1.0),
    (709.782712893384, 1.7976931348622732e308),  # largest x with a finite result
    (709.7827128933841, math.inf), (710.0, math.inf), (1e300, math.inf),
    (-745.1332191019411, TINY), (-745.14, 0.0), (-746.0, 0.0), (-1e300, 0.0),
])
def test_exp_special(x, expected):
    assert _same(vm.exp(x), expected)


# --------------------------------------------------------------------------------------------
# expm1


def test_expm1_accuracy(rng):
    x = np.concatenate([
        rng.uniform(-50.0, 709.7, N),
        rng.uniform(-2.0, 2.0, N),
        _signed_logspace(rng, -8, 0.5),
        np.arange(-60, 1020) * math.log(2.0),
    ])
    assert _max_ulps(_apply("expm1", x), np.expm1(x)) <= 3.0


@pytest.mark.parametrize("name, reference", [("expm1", np.expm1), ("log1p", np.log1p)])
def test_tiny_argument_returns_x(rng, name, reference):
    x = _signed_logspace(rng, -300, -8)
    assert _max_ulps(_apply(name, x), reference(x)) <= 3.0
    x = _signed_logspace(rng, -300, -17, 10_000)  # x^2/2 below half an ulp of x
    assert np.array_equal(_apply(name, x), x)
    sub = rng.uniform(-1e-308, 1e-308, 1000)  # subnormals and near
    assert np.array_equal(_apply(name, sub), sub)


def test_expm1_large_negative():
    x = np.linspace(-1000.0, -38.0, 5001)
    assert np.array_equal(_apply("expm1", x), np.full_like(x, -1.0))


@pytest.mark.parametrize("x, expected", [
    (0.0, 0.0), (-0.0, -0.0), (math.inf, math.inf), (-math.inf, -1.0), (math.nan, math.nan),
    (709.7827128933841, math.inf), (710.0, math.inf), (-1e300, -1.0),
])
def test_expm1_special(x, expected):
    assert _same(vm.expm1(x), expected)


# --------------------------------------------------------------------------------------------
# log


def test_log_accuracy(rng):
    x = np.concatenate([
        10.0 ** rng.uniform(-307.5, 308.2, N),
        rng.uniform(0.5, 2.0, N),
        np.sqrt(0.5) * (1.0 + rng.uniform(-1e-9, 1e-9, 1000)),  # reduction boundary
        np.sqrt(2.0) * (1.0 + rng.uniform(-1e-9, 1e-9, 1000)),
        2.0 ** np.arange(-1022, 1024, dtype=np.float64),
        [DBL_MAX, 2.2250738585072014e-308],
    ])
    assert _max_ulps(_apply("log", x), np.log(x)) <= 2.0


def test_log_near_one(rng):
    """Where log(x) ~ x - 1 the error is still <= 2 ulp of the (small) result."""
    x = np.concatenate([
        1.0 + _signed_logspace(rng, -15.6, -1),
        1.0 + np.arange(-2000, 2001) * ULP1 / 2,
    ])
    x = x[x != 1.0]
    assert _max_ulps(_apply("log", x), np.log(x)) <= 2.0


def test_log_subnormal(rng):
    x = np.concatenate([10.0 ** rng.uniform(-323.3, -307.7, N // 4), [TINY, 2 * TINY]])
    assert _max_ulps(_apply("log", x), np.log(x)) <= 2.0


@pytest.mark.parametrize("x, expected", [
    (0.0, -math.inf), (-0.0, -math.inf), (-TINY, math.nan), (-1.0, math.nan),
    (-math.inf, math.nan), (math.inf, math.inf), (math.nan, math.nan), (1.0, 0.0),
])
def test_log_special(x, expected):
    assert _same(vm.log(x), expected)


# --------------------------------------------------------------------------------------------
# log1p


def test_log1p_accuracy(rng):
    x = np.concatenate([
        rng.uniform(-1.0, 3.0, N),
        -1.0 + 10.0 ** rng.uniform(-16, -0.3, N // 4),  # near -1
        10.0 ** rng.uniform(0, 308, N // 4),
        np.sqrt(0.5) - 1.0 + rng.uniform(-1e-9, 1e-9, 1000),  # reduction boundaries
        np.sqrt(2.0) - 1.0 + rng.uniform(-1e-9, 1e-9, 1000),
        [DBL_MAX, 2.0 ** 53, 2.0 ** 53 + 2.0, -1.0 + ULP1 / 2],
    ])
    x = x[x > -1.0]
    assert _max_ulps(_apply("log1p", x), np.log1p(x)) <= 3.0


@pytest.mark.parametrize("x, expected", [
    (0.0, 0.0), (-0.0, -0.0), (-1.0, -math.inf), (-1.5, math.nan), (-math.inf, math.nan),
    (math.inf, math.inf), (math.nan, math.nan),
])
def test_log1p_special(x, expected):
    assert _same(vm.log1p(x), expected)


# --------------------------------------------------------------------------------------------
# acos


def test_acos_accuracy(rng):
    x = np.concatenate([
        rng.uniform(-1.0, 1.0, N),
        1.0 - 10.0 ** rng.uniform(-16, -0.3, N // 4),
        -1.0 + 10.0 ** rng.uniform(-16, -0.3, N // 4),
        0.5 + np.arange(-100, 101) * ULP1,  # branch switch at |x| = 1/2
        -0.5 + np.arange(-100, 101) * ULP1,
        1.0 - np.arange(0, 200) * ULP1 / 2,
        -1.0 + np.arange(0, 200) * ULP1 / 2,
        [0.0, -0.0, 1.0, -1.0],
    ])
    got, ref = _apply("acos", x), np.arccos(x)
    assert np.max(np.abs(got - ref)) <= 2e-16 * np.pi
    # the half-angle form keeps the small results near x = 1 accurate relative to themselves
    near1 = (x > 0.5) & (x < 1.0)
    assert _max_ulps(got[near1], ref[near1]) <= 2.0


@pytest.mark.parametrize("x, expected", [
    (1.0, 0.0), (-1.0, math.pi), (0.0, math.pi / 2), (-0.0, math.pi / 2),
    (1.0 + ULP1, math.nan), (-1.0 - ULP1, math.nan), (2.0, math.nan), (math.inf, math.nan),
    (math.nan, math.nan),
])
def test_acos_special(x, expected):
    assert _same(vm.acos(x), expected)


# --------------------------------------------------------------------------------------------
# cos_sin


@pytest.mark.parametrize("span", [4.0, 1e6])
def test_cos_sin_accuracy(rng, span):
    """Contract |x| <= 4; the two-part pi/2 reduction also holds to |x| <= 1e6."""
    x = np.concatenate([
        rng.uniform(-span, span, N),
        np.arange(-2, 3) * np.pi / 2,
        # quadrant boundaries, where the reduced argument is +-pi/4
        np.arange(-2.5, 2.6) * np.pi / 2 + rng.uniform(-1e-12, 1e-12, 6),
        _signed_logspace(rng, -300, -1, 1000),
    ])
    x = x[np.abs(x) <= span]
    c, s = _cos_sin(x)
    assert np.max(np.abs(c - np.cos(x))) <= 2 * ULP1
    assert np.max(np.abs(s - np.sin(x))) <= 2 * ULP1


def test_cos_sin_special():
    assert vm.cos_sin(0.0) == (1.0, 0.0)
    c, s = vm.cos_sin(-0.0)
    assert c == 1.0 and _same(s, -0.0)
    assert vm.cos_sin(1e-300) == (1.0, 1e-300)
    for bad in (math.nan, math.inf, -math.inf):
        assert all(math.isnan(v) for v in vm.cos_sin(bad))


# --------------------------------------------------------------------------------------------
# erf


def test_erf_accuracy(rng):
    """Against libm's erf (itself < 1 ulp): both branches, the switch at 1 and the clamp at 6,
    and tiny arguments."""
    x = np.concatenate([
        rng.uniform(-7.0, 7.0, N),
        rng.uniform(-1.5, 1.5, N),
        _signed_logspace(rng, -300, 0.8),
        np.linspace(1.0 - 1e-6, 1.0 + 1e-6, 2001),
        np.linspace(5.9, 6.1, 2001),
    ])
    ref = np.array([math.erf(v) for v in x])
    assert _max_ulps(_apply("erf", x), ref) <= 2.0


def test_erf_is_odd(rng):
    x = rng.uniform(0.0, 7.0, 10_000)
    assert np.array_equal(_apply("erf", -x), -_apply("erf", x))


@pytest.mark.parametrize("x, expected", [
    (0.0, 0.0), (-0.0, -0.0), (math.inf, 1.0), (-math.inf, -1.0), (math.nan, math.nan),
    (6.0, 1.0), (30.0, 1.0), (-30.0, -1.0), (1e-300, 2.0 / math.sqrt(math.pi) * 1e-300),
])
def test_erf_special(x, expected):
    assert _same(vm.erf(x), expected)


# --------------------------------------------------------------------------------------------
# compiled form


@pytest.mark.parametrize("name", ["exp", "expm1", "log", "log1p", "acos", "cos_sin", "erf"])
def test_loop_vectorises(name):
    """A loop over an array that calls the function compiles to vector code (SSE2 on any
    x86-64 gives <2 x double>; AVX2/AVX-512 wider): nothing in it is a libm call, a branch
    that LLVM cannot turn into a select, or a raise."""
    loop = _loop_cos_sin if name == "cos_sin" else _LOOPS[name]
    a = np.linspace(0.1, 0.9, 64)
    if name == "cos_sin":
        loop(a, np.empty_like(a), np.empty_like(a))
    else:
        loop(a, np.empty_like(a))
    llvm_ir = loop.inspect_llvm(loop.signatures[0])
    assert " x double>" in llvm_ir


@pytest.mark.parametrize("name", ["exp", "expm1", "log", "log1p", "acos", "cos_sin", "erf"])
def test_scalar_call_matches_loop(name, rng):
    """The vectorised loop and the scalar function give the same bits (no FMA contraction)."""
    x = {"acos": rng.uniform(-1.0, 1.0, 500), "log": 10.0 ** rng.uniform(-300, 300, 500),
         "log1p": rng.uniform(-0.9, 5.0, 500), "cos_sin": rng.uniform(-4.0, 4.0, 500),
         "erf": rng.uniform(-7.0, 7.0, 500),
         }.get(name, rng.uniform(-30.0, 30.0, 500))
    f = getattr(vm, name)
    scalar = np.array([f(v) for v in x])
    looped = np.stack(_cos_sin(x), axis=1) if name == "cos_sin" else _apply(name, x)
    assert np.array_equal(looped, scalar)


_CACHE_PROBE = (
    "import numpy as np\n"
    "from cordsim.materials import {module} as v\n"
    "f = [getattr(v, name) for name in v.__all__]\n"
    "print([g({arg}) for g in f])\n"
    "print(min(sum(g.stats.cache_hits.values()) for g in f))\n"
)


@pytest.mark.parametrize("module, arg", [("vecmath", "0.5"), ("vecmath32", "np.float32(0.5)")])
def test_cache_reload_in_fresh_process(tmp_path, module, arg):
    """``point`` caches to disk; the bitcast intrinsics (float64 and float32) must survive a
    reload: in a private cache directory (the project one is keyed on the package source, which
    may change between the two runs) the first fresh process compiles and saves, the second
    loads every function from the cache and gets the same values."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    probe = _CACHE_PROBE.format(module=module, arg=arg)
    runs = [subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                           env=env, timeout=600, check=True).stdout.split("\n")
            for _ in range(2)]
    assert runs[0][0] == runs[1][0]
    assert int(runs[0][1]) == 0 and int(runs[1][1]) >= 1
