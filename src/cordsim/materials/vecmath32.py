"""The float32 twins of :mod:`cordsim.materials.vecmath`: ``exp``, ``expm1``, ``log``,
``log1p``, ``acos`` and ``cos_sin`` with the same names, contracts and algorithms (Cody-Waite
range reduction, then a polynomial economised from the same Taylor series,
:mod:`cordsim.materials.series`), in float32 arithmetic with int32 bit reinterpretation: the
float32 law kernels (:mod:`cordsim.precision`) call these, and a vectorised loop then runs 8
lanes per AVX2 register instead of 4, with polynomials of about half the degree.

Every constant is a NumPy float32 scalar and every integer an int32, so Numba types the whole
body in single precision (a Python float would promote it to float64). Measured against
NumPy's float64 functions rounded to float32 (tests/test_vecmath32.py), in ulps of float32:
exp <= 2 for |x| <= 87, expm1 and log1p <= 3, log <= 2 (subnormal inputs included), acos
absolute error <= 4 ulp of pi/2 on [-1, 1], cos_sin absolute error <= 2 ulp of 1 for |x| <= 4.
``erf`` has no twin (the damage law, its only user, runs in float64 only).
"""

from __future__ import annotations

import numpy as np

from cordsim.materials import series
from cordsim.materials.floatbits import as_float32, as_int
from cordsim.materials.jit import point

__all__ = ["exp", "expm1", "log", "log1p", "acos", "cos_sin"]

_f = np.float32
_i = np.int32
_poly = series.poly


def _economise(c, lo, hi, deg):
    """series.economise to float32, without its zero top coefficient (degree ``deg`` exactly)."""
    return series.economise(c, lo, hi, deg, np.float32)[:deg + 1]



#: 1.5 * 2**23: x + SHIFT rounds x to an integer held in the low mantissa bits
_SHIFT = _f(12582912.0)
_SHIFT_BITS = _i(series.bits(12582912.0, np.float32))
_TWO25 = _f(33554432.0)
_FLT_MIN = _f(np.finfo(np.float32).tiny)
_INF = _f(np.inf)
_NAN = _f(np.nan)
_ZERO, _HALF, _ONE, _TWO = _f(0.0), _f(0.5), _f(1.0), _f(2.0)

_INVLN2 = _f(float(1 / series.LN2))
_LN2_HI, _LN2_LO = series.split(series.LN2, 16, np.float32)  # n * hi exact for |n| < 256
_TWO_OVER_PI = _f(float(2 / series.PI))
_PIO2_HI_CW, _PIO2_LO_CW = series.split(series.PI / 2, 12, np.float32)  # exact for |n| < 4096
_PIO2_HI = _f(float(series.PI / 2))
_PIO2_LO = _f(float(series.PI / 2) - float(_PIO2_HI))
_PI_HI, _PI_LO = _TWO * _PIO2_HI, _TWO * _PIO2_LO
#: bits of 1.0 minus bits of sqrt(1/2): adding it moves the exponent break to sqrt(1/2)
_SQRTH_OFFSET = _i(series.bits(1.0, np.float32) - series.bits(0.70710677, np.float32))

# expm1(r) = r + r^2 Q(r), |r| <= ln2/2 (+ rounding); degree 5: |dQ| < 1e-9
_EXPM1_Q = _economise(series.EXPM1_Q, -0.35, 0.35, 5)
# log(1+f) = 2s + s z R(z), s = f/(2+f), z = s^2 <= 0.02944; degree 3: |dR| < 1e-8
_LOG_R = _economise(series.ATANH_R, 0.0, 0.02944 * (1 + 1e-6), 3)
# asin(s) = s + s z P(z), z = s^2 <= 1/4; degree 6: |dP| < 1e-8
_ASIN_P = _economise(series.ASIN_P, 0.0, 0.25, 6)
# sin r = r + r z S(z), cos r = 1 - z/2 + z^2 C(z), z = r^2 <= (pi/4)^2 (+ rounding); degree 3
_SIN_S = _economise(series.SIN_S, 0.0, 0.6169, 3)
_COS_C = _economise(series.COS_C, 0.0, 0.6169, 3)


@point
def _expm1_tail(r):
    """w = expm1(r) - r = r (r Q(r)) for |r| <= 0.35 (degree 7 in all)."""
    r2 = r * r
    r4 = r2 * r2
    return r * (r * _poly(_EXPM1_Q, (r, r2, r4)))


@point
def _reduce_ln2(x):
    """(n, r): x = n ln2 + r with n = round(x / ln2) as an int32, |r| <= 0.35 (x already
    clamped to a few hundred)."""
    kd = x * _INVLN2 + _SHIFT
    n = kd - _SHIFT
    ni = as_int(kd) - _SHIFT_BITS
    return ni, (x - n * _LN2_HI) - n * _LN2_LO


@point
def _pow2(n):
    """2.0**n for integer n in [-126, 127]."""
    return as_float32((n + _i(127)) << _i(23))


@point
def _split_sqrt2(x):
    """(k, m) with x = 2**k m, m in [sqrt(1/2), sqrt(2)), for positive normal x; k as float."""
    ix = as_int(x)
    e = ((ix + _SQRTH_OFFSET) >> _i(23)) & _i(0xFF)
    m = as_float32(ix - ((e - _i(127)) << _i(23)))
    return _f(_i(e - _i(127))), m


@point
def _log_kernel(f, k, c):
    """k ln2 + log(1 + f) + c for f in [sqrt(1/2) - 1, sqrt(2) - 1], small correction c
    (:func:`cordsim.materials.vecmath._log_kernel`'s form)."""
    s = f / (_TWO + f)
    z = s * s
    rr = z * _poly(_LOG_R, (z, z * z))
    hfsq = _HALF * f * f
    return k * _LN2_HI + (f - (hfsq - (s * (hfsq + rr) + (k * _LN2_LO + c))))


@point
def exp(x):
    """e**x: overflows to +inf above 88.72, underflows gradually below -87.3 (two power-of-two
    factors), 0 below -103.97; NaN gives NaN."""
    xc = _f(89.0) if x > _f(89.0) else x
    xc = _f(-104.0) if xc < _f(-104.0) else xc
    xc = xc if xc == xc else _ZERO
    ni, r = _reduce_ln2(xc)
    p = _ONE + (r + _expm1_tail(r))
    n1 = ni >> _i(1)
    res = (p * _pow2(n1)) * _pow2(ni - n1)
    return x if x != x else res


@point
def expm1(x):
    """e**x - 1, without cancellation: ((s - 1) + s r) + s w for n <= 24 (s = 2**n), ((r + w -
    2**-n) + 1) s above; x to round-off for tiny |x|, -1 below -17.4, +inf above 88.72; NaN
    gives NaN, expm1(-0.0) = -0.0."""
    xc = _f(89.0) if x > _f(89.0) else x
    xc = _f(-18.0) if xc < _f(-18.0) else xc
    xc = xc if xc == xc else _ZERO
    ni, r = _reduce_ln2(xc)
    w = _expm1_tail(r)
    s = _pow2(ni if ni < _i(24) else _i(24))
    moderate = ((s - _ONE) + s * r) + s * w
    nb = ni if ni > _i(25) else _i(25)
    n1 = nb >> _i(1)
    t = _pow2(-(nb if nb < _i(100) else _i(100)))
    large = (((r + w) - t) + _ONE) * _pow2(n1) * _pow2(nb - n1)
    res = moderate if ni <= _i(24) else large
    return x if (x == _ZERO) | (x != x) else res


@point
def log(x):
    """Natural logarithm (subnormal x prescaled by 2**25). log(0) = -inf, log(x < 0) = NaN,
    log(inf) = inf, NaN gives NaN."""
    tiny = x < _FLT_MIN
    xs = x * _TWO25 if tiny else x
    k, m = _split_sqrt2(xs)
    k = k - _f(25.0) if tiny else k
    res = _log_kernel(m - _ONE, k, _ZERO)
    res = res if x < _INF else x
    res = -_INF if x == _ZERO else res
    return _NAN if x < _ZERO else res


@point
def log1p(x):
    """log(1 + x), x to round-off for tiny |x|. log1p(-1) = -inf, log1p(x < -1) = NaN,
    log1p(inf) = inf, NaN gives NaN, -0.0 gives -0.0."""
    u = _ONE + x
    c = (_ONE - (u - x)) if u > _TWO else (x - (u - _ONE))
    k, m = _split_sqrt2(u)
    k0 = k == _ZERO
    f = x if k0 else m - _ONE
    corr = _ZERO if k0 else c / u
    res = _log_kernel(f, k, corr)
    res = res if x < _INF else x
    res = -_INF if x == _f(-1.0) else res
    res = _NAN if x < _f(-1.0) else res
    return x if x == _ZERO else res


@point
def acos(x):
    """Arc cosine on [-1, 1] (the half-angle form above |x| = 1/2); |x| > 1 or NaN gives NaN
    (callers clamp)."""
    ax = abs(x)
    small = ax <= _HALF
    z = x * x if small else _HALF - _HALF * ax
    s = x if small else np.sqrt(z)
    z2 = z * z
    p = _poly(_ASIN_P, (z, z2, z2 * z2))
    a = s + s * (z * p)
    pos = x > _ZERO
    base_hi = _PIO2_HI if small else (_ZERO if pos else _PI_HI)
    base_lo = _PIO2_LO if small else (_ZERO if pos else _PI_LO)
    mult = _ONE if small else (_f(-2.0) if pos else _TWO)
    res = base_hi - (mult * a - base_lo)
    return _NAN if ax > _ONE else res


@point
def cos_sin(x):
    """(cos x, sin x) for |x| <= 4 (the contract; the reduction stays accurate to |x| ~ 1e3);
    sin(-0.0) = -0.0, inf or NaN gives NaN."""
    kd = x * _TWO_OVER_PI + _SHIFT
    n = kd - _SHIFT
    q = as_int(kd) & _i(3)
    r = (x - n * _PIO2_HI_CW) - n * _PIO2_LO_CW
    z = r * r
    cs_, cc_ = _SIN_S, _COS_C
    sp = cs_[0] + z * (cs_[1] + z * (cs_[2] + z * cs_[3]))
    cp = cc_[0] + z * (cc_[1] + z * (cc_[2] + z * cc_[3]))
    sn = r + r * (z * sp)
    cs = _ONE - (_HALF * z - z * (z * cp))
    swap = (q & _i(1)) != _i(0)
    c0 = sn if swap else cs
    s0 = cs if swap else sn
    cosv = -c0 if ((q + _i(1)) & _i(2)) != _i(0) else c0
    sinv = -s0 if (q & _i(2)) != _i(0) else s0
    sinv = x if x == _ZERO else sinv
    return cosv, sinv
