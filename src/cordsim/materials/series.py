"""Polynomial approximations shared by :mod:`cordsim.materials.vecmath` (float64) and
:mod:`cordsim.materials.vecmath32` (float32): ln 2 and pi to ~1e-60, the Taylor series the
kernels approximate, Chebyshev economisation in exact rational arithmetic (rounded once, to the
working precision) and Estrin's scheme (:func:`poly`), which evaluates a polynomial in jitted
code. Each precision takes the same series to its own degree.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numba.extending import overload

from cordsim.materials.jit import POINT_OPTIONS


def ln2() -> Fraction:
    """ln 2 = 2 atanh(1/3), to about 1e-60."""
    return 2 * sum(Fraction(1, (2 * k + 1) * 3 ** (2 * k + 1)) for k in range(64))


def _atan_inv(n: int) -> Fraction:
    return sum(Fraction((-1) ** k, (2 * k + 1) * n ** (2 * k + 1)) for k in range(48))


def pi() -> Fraction:
    """pi by Machin's formula, to about 1e-60."""
    return 16 * _atan_inv(5) - 4 * _atan_inv(239)


LN2 = ln2()
PI = pi()
_fact = math.factorial

#: Taylor coefficients, lowest first, each taken well past any degree used: expm1(r) = r +
#: r^2 Q(r); 2 atanh(s) = 2 s + s z R(z), z = s^2 (log); asin(s) = s + s z P(z), z = s^2;
#: sin r = r + r z S(z), cos r = 1 - z/2 + z^2 C(z), z = r^2
EXPM1_Q = [Fraction(1, _fact(k)) for k in range(2, 22)]
ATANH_R = [Fraction(2, 2 * j + 1) for j in range(1, 22)]
ASIN_P = [Fraction(_fact(2 * n), 4**n * _fact(n) ** 2 * (2 * n + 1)) for n in range(1, 38)]
SIN_S = [Fraction((-1) ** k, _fact(2 * k + 1)) for k in range(1, 14)]
COS_C = [Fraction((-1) ** k, _fact(2 * k)) for k in range(2, 15)]


def _rounded(v: Fraction, dtype) -> float:
    """``v`` rounded to ``dtype``: a Python float for float64, a NumPy scalar otherwise."""
    return float(v) if dtype is np.float64 else dtype(float(v))


def split(v: Fraction, bits: int, dtype=np.float64) -> tuple[float, float]:
    """(hi, lo): hi is ``v`` rounded to ``bits`` significant bits, so that hi * n is exact
    for |n| < 2**(p - bits) (p: 53 for float64, 24 for float32); lo = v - hi rounded to
    ``dtype``."""
    e = math.frexp(float(v))[1]
    hi = Fraction(round(v * 2 ** (bits - e)), 2 ** (bits - e))
    return _rounded(hi, dtype), _rounded(v - hi, dtype)


def bits(v: float, dtype=np.float64) -> int:
    """The integer whose bits are those of ``v`` in ``dtype`` (int64 for float64, int32 for
    float32)."""
    itype = np.int64 if dtype is np.float64 else np.int32
    return int(np.array(v, dtype=dtype).view(itype))


def _polymul(p: list, q: list) -> list:
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def _compose_linear(c: list, a0: Fraction, a1: Fraction) -> list:
    """Coefficients of p(a0 + a1 u), given those of p."""
    out = [Fraction(0)]
    for ck in reversed(c):
        out = _polymul(out, [a0, a1])
        out[0] += ck
    return out


def economise(c: list, lo: float, hi: float, deg: int, dtype=np.float64) -> tuple:
    """Chebyshev economisation, exact in rationals: expand the polynomial with coefficients
    ``c`` (a Taylor series taken well past the needed degree) in Chebyshev polynomials on
    [lo, hi], drop the terms above ``deg`` (a near-minimax approximation whose extra error is
    at most the sum of the dropped coefficients) and return the monomial coefficients,
    rounded to ``dtype`` (NumPy scalars for float32, so jitted code keeps them single), lowest
    first."""
    lo_, hi_ = Fraction(lo), Fraction(hi)
    mid, half = (lo_ + hi_) / 2, (hi_ - lo_) / 2
    pu = _compose_linear(c, mid, half)
    n = len(pu) - 1
    cheb_t = [[Fraction(1)], [Fraction(0), Fraction(1)]]
    for k in range(2, n + 1):
        t = [Fraction(0)] + [2 * v for v in cheb_t[k - 1]]
        for i, v in enumerate(cheb_t[k - 2]):
            t[i] -= v
        cheb_t.append(t)
    cheb = [Fraction(0)] * (n + 1)
    rem = list(pu)
    for k in range(n, -1, -1):
        cheb[k] = rem[k] / cheb_t[k][k]
        for i, v in enumerate(cheb_t[k]):
            rem[i] -= cheb[k] * v
    q = [Fraction(0)] * (deg + 1)
    for k in range(deg + 1):
        for i, v in enumerate(cheb_t[k]):
            q[i] += cheb[k] * v
    return tuple(_rounded(v, dtype) for v in _compose_linear(q, -mid / half, 1 / half))


def poly(c, pw):
    """c[0] + c[1] u + c[2] u^2 + ... for a tuple ``c`` of constants, by Estrin's scheme, given
    pw = (u, u^2, u^4, ...). For jitted code: it is resolved while compiling into straight-line
    code (a vectorised caller's loop stays vectorised) whose dependency chain is about
    2 log2(len(c)) deep instead of Horner's len(c). exp/expm1, log and acos use it, in both
    precisions: the laws' vector loops are bound by their dependency chains
    (docs/performance.md, item 14)."""
    raise TypeError("poly is resolved while compiling")


@overload(poly, jit_options=POINT_OPTIONS)
def _poly_impl(c, pw):
    n = len(c)
    if n == 1:
        return lambda c, pw: c[0]
    k = (n - 1).bit_length() - 1  # split at m = 2**k: m < n <= 2 m
    m = 1 << k
    return lambda c, pw: poly(c[:m], pw) + pw[k] * poly(c[m:], pw)
