"""Vectorisable replacements for libm in the per-point law code: ``exp``, ``expm1``, ``log``,
``log1p``, ``acos``, ``cos_sin`` and ``erf`` written in plain float64 arithmetic (+ - * and
division, ``math.sqrt``, comparisons folded into selects, and float/int bit reinterpretation for
2**n and the exponent/mantissa split), so that LLVM can inline them into a loop over a block of
integration points and turn that loop into SSE2/AVX2/AVX-512 code; ``math.exp`` and friends
compile to scalar libm calls, which keep such loops scalar (Numba's SVML path is not available
here). Each function is a Cody-Waite range reduction followed by a polynomial whose coefficients
are derived at import in exact rational arithmetic (Taylor series economised on the reduced
interval by Chebyshev truncation, then rounded to float64; erf's second branch interpolates a
function without a handy series, in 80-digit decimal arithmetic). Measured against NumPy's and
Python's libm (tests/test_vecmath.py): exp <= 2 ulp for |x| <= 708 (gradual underflow below),
expm1 and log1p <= 3 ulp, log <= 2 ulp (subnormal inputs included), acos absolute error
<= 2e-16*pi on [-1, 1], cos_sin absolute error <= 2 ulp of 1 for |x| <= 4, erf <= 2 ulp; the
measured maxima are 1 ulp (0.5 ulp of 1 for cos_sin; 2 ulp for erf below 1). ``point`` compiles
with the NumPy error model, so ``/`` is a bare IEEE division (the Python model's zero test and
raise alone would keep a loop scalar). Without fast-math LLVM does not contract to FMA, so the
vectorised and the scalar code give identical bits.
"""

from __future__ import annotations

import itertools
import math
from decimal import Decimal, localcontext
from fractions import Fraction

from cordsim.materials import series
from cordsim.materials.floatbits import as_float64, as_int
from cordsim.materials.jit import point

__all__ = ["exp", "expm1", "log", "log1p", "acos", "cos_sin", "erf"]


# --------------------------------------------------------------------------------------------
# constants, derived once at import in exact rational arithmetic (cordsim.materials.series)


def _chebyshev_fit(f, lo: Fraction, hi: Fraction, deg: int) -> tuple[float, ...]:
    """Coefficients a_0 .. a_deg, in powers of u = (x - mid) / half, of the Chebyshev
    interpolant of ``f`` on [lo, hi] at the deg + 1 Chebyshev-Gauss points (for :func:`_poly`).
    ``f`` takes and returns Decimals; the sums run in 80-digit decimal arithmetic (node cosines
    by their Taylor series) and are rounded to float64 at the end. For an analytic ``f`` the
    interpolant's error is about the first dropped coefficient."""
    n = deg + 1
    with localcontext() as ctx:
        ctx.prec = 80
        pi = Decimal(_PI.numerator) / Decimal(_PI.denominator)
        cos = []  # cos(pi m / (2 n)), m = 0 .. 4n - 1: every cos(j theta_k) below
        for m in range(4 * n):
            a = pi * m / (2 * n)
            a = a - 2 * pi if m > 2 * n else a  # |a| <= pi
            term, total, k = Decimal(1), Decimal(0), 0
            while abs(term) > Decimal(10) ** -82:
                total += term
                term = -term * a * a / ((2 * k + 1) * (2 * k + 2))
                k += 1
            cos.append(total)
        lo_, hi_ = Decimal(lo.numerator) / lo.denominator, Decimal(hi.numerator) / hi.denominator
        mid, half = (lo_ + hi_) / 2, (hi_ - lo_) / 2
        values = [f(mid + half * cos[2 * k + 1]) for k in range(n)]
        coef = [sum(values[k] * cos[(j * (2 * k + 1)) % (4 * n)] for k in range(n)) * 2 / n
                for j in range(n)]
        coef[0] /= 2
        mono = [coef[0]] + [Decimal(0)] * deg  # sum_j coef_j T_j(u) in powers of u
        t_prev, t = [1], [0, 1]  # integer coefficients of T_0, T_1
        for j in range(1, n):
            for i, v in enumerate(t):
                mono[i] += coef[j] * v
            t_prev, t = t, [a - b for a, b in
                            itertools.zip_longest([0, *(2 * v for v in t)], t_prev, fillvalue=0)]
    return tuple(float(c) for c in mono)


def _erf_decimal(x: Decimal) -> Decimal:
    """erf(x) by its Taylor series, in the caller's decimal context (x <= 6: the largest term,
    ~e^36, costs 16 of the 80 digits; erfc(6) ~ 2e-17 another 17)."""
    x2, term, total, k = x * x, x, Decimal(0), 0
    while k < 4 or abs(term) > Decimal(10) ** -78:
        total += term / (2 * k + 1)
        k += 1
        term = -term * x2 / k
    pi = Decimal(_PI.numerator) / Decimal(_PI.denominator)
    return 2 * total / pi.sqrt()


_LN2 = series.LN2
_PI = series.PI
_fact = math.factorial
_split, _bits, _economise, _poly = series.split, series.bits, series.economise, series.poly

#: 1.5 * 2**52: x + SHIFT rounds x to an integer held in the low mantissa bits
_SHIFT = 6755399441055744.0
_SHIFT_BITS = _bits(_SHIFT)
_TWO52 = 4503599627370496.0
_TWO52_BITS = _bits(_TWO52)
_TWO54 = 18014398509481984.0
_DBL_MIN = 2.2250738585072014e-308
_INF = math.inf
_NAN = math.nan

_INVLN2 = float(1 / _LN2)
_TWO_OVER_SQRT_PI = 2 * Fraction(  # to ~1e-60
    math.isqrt(10**120 * _PI.denominator // _PI.numerator), 10**60)
_LN2_HI, _LN2_LO = _split(_LN2, 42)  # n * _LN2_HI exact for |n| < 2048
_TWO_OVER_PI = float(2 / _PI)
_PIO2_HI_CW, _PIO2_LO_CW = _split(_PI / 2, 33)  # n * hi exact for |n| < 2**20
_PIO2_HI = float(_PI / 2)
_PIO2_LO = float(_PI / 2 - Fraction(_PIO2_HI))
_PI_HI = 2.0 * _PIO2_HI
_PI_LO = 2.0 * _PIO2_LO
#: bits of 1.0 minus bits of sqrt(1/2): adding it moves the exponent break to sqrt(1/2)
_SQRTH_OFFSET = _bits(1.0) - _bits(math.sqrt(0.5))

# expm1(r) = r + r^2 Q(r), |r| <= ln2/2 (+ rounding); degree 10: |dQ| < 2e-18
_EXPM1_Q = _economise(series.EXPM1_Q, -0.35, 0.35, 10)
# log(1+f) = 2 atanh(s) = 2s + s z R(z), s = f/(2+f), z = s^2 <= 0.02944; degree 6: |dR| < 4e-16
# (weighted by z: < 1e-17 absolute in the 2 atanh(s)/s - 2 term)
_LOG_R = _economise(series.ATANH_R, 0.0, 0.02944 * (1 + 1e-6), 6)
# asin(s) = s + s z P(z), z = s^2 <= 1/4; degree 12: |dP| < 1.5e-17
_ASIN_P = _economise(series.ASIN_P, 0.0, 0.25, 12)
# sin r = r + r z S(z), cos r = 1 - z/2 + z^2 C(z), z = r^2 <= (pi/4)^2 (+ rounding); degree 5
_SIN_S = _economise(series.SIN_S, 0.0, 0.6169, 5)
_COS_C = _economise(series.COS_C, 0.0, 0.6169, 5)
# erf(x) = x P(x^2) for |x| < 1: P on z = x^2 in [0, 1], degree 12 (|dP| < 1e-19)
_ERF_SMALL = _economise([_TWO_OVER_SQRT_PI * Fraction((-1) ** n, _fact(n) * (2 * n + 1))
                         for n in range(30)], 0.0, 1.0, 12)
# erfc(x) = exp(-x^2) g(x) for 1 <= x <= 6, g(x) = exp(x^2) erfc(x) (an entire function,
# 0.43 .. 0.093 here) on [1, 6], degree 29 (|c_30| ~ 1e-18: < 1e-17 of erf after exp(-x^2))
_ERFC_SCALED = _chebyshev_fit(lambda x: (x * x).exp() * (1 - _erf_decimal(x)), Fraction(1),
                              Fraction(6), 29)


# --------------------------------------------------------------------------------------------
# kernels


@point
def _expm1_tail(r):
    """w = expm1(r) - r = r (r Q(r)) for |r| <= 0.35 (degree-12 polynomial in all), Q by
    Estrin's scheme (:func:`_poly`)."""
    r2 = r * r
    r4 = r2 * r2
    q = _poly(_EXPM1_Q, (r, r2, r4, r4 * r4))
    return r * (r * q)


@point
def _reduce_ln2(x):
    """(n, r): x = n ln2 + r with n = round(x / ln2) as an int64, |r| <= 0.35 (x already
    clamped to a few thousand). n comes from the shifter trick, no float-to-int conversion."""
    kd = x * _INVLN2 + _SHIFT
    n = kd - _SHIFT
    ni = as_int(kd) - _SHIFT_BITS
    r = (x - n * _LN2_HI) - n * _LN2_LO
    return ni, r


@point
def _pow2(n):
    """2.0**n for integer n in [-1022, 1023]."""
    return as_float64((n + 1023) << 52)


@point
def _split_sqrt2(x):
    """(k, m) with x = 2**k m, m in [sqrt(1/2), sqrt(2)), for positive normal x; k as float."""
    ix = as_int(x)
    e = ((ix + _SQRTH_OFFSET) >> 52) & 0x7FF
    m = as_float64(ix - ((e - 1023) << 52))
    k = (as_float64(e + _TWO52_BITS) - _TWO52) - 1023.0
    return k, m


@point
def _log_kernel(f, k, c):
    """k ln2 + log(1 + f) + c for f in [sqrt(1/2) - 1, sqrt(2) - 1], small correction c.
    log(1+f) = f - (f^2/2 - s (f^2/2 + z R(z))) with s = f/(2+f), z = s^2: the leading f is
    exact, so the error is well under 1 ulp also where log(1+f) ~ f."""
    s = f / (2.0 + f)
    z = s * s
    z2 = z * z
    rr = z * _poly(_LOG_R, (z, z2, z2 * z2))
    hfsq = 0.5 * f * f
    return k * _LN2_HI + (f - (hfsq - (s * (hfsq + rr) + (k * _LN2_LO + c))))


# --------------------------------------------------------------------------------------------
# public functions


@point
def exp(x):
    """e**x. x = n ln2 + r (Cody-Waite, |r| <= ln2/2), e**r = 1 + expm1(r) (degree-12
    polynomial), scaled by 2**n as two power-of-two factors so that the result overflows
    to +inf above 709.78 and underflows gradually (one final rounding into the subnormals)
    below -708.4, reaching 0.0 below -745.13. Relative error <= 2 ulp (measured ~1) for
    |x| <= 708; NaN gives NaN."""
    xc = 710.0 if x > 710.0 else x
    xc = -746.0 if xc < -746.0 else xc
    xc = xc if xc == xc else 0.0
    ni, r = _reduce_ln2(xc)
    p = 1.0 + (r + _expm1_tail(r))
    n1 = (((ni + 2048) & 0xFFF) >> 1) - 1024  # floor(n/2) without a signed 64-bit shift
    res = (p * _pow2(n1)) * _pow2(ni - n1)
    return x if x != x else res


@point
def expm1(x):
    """e**x - 1. Same reduction as :func:`exp`; with expm1(r) = r + w (polynomial w) and
    s = 2**n the result is ((s - 1) + s r) + s w for n <= 53 (s - 1 and s r are exact, so
    there is no cancellation error) and ((r + w - 2**-n) + 1) s above. Relative error
    <= 3 ulp (measured ~1) over the whole range: x itself to round-off for tiny |x|
    (subnormals included), -1 below -38, +inf above 709.78; NaN gives NaN, expm1(-0.0) = -0.0."""
    xc = 710.0 if x > 710.0 else x
    xc = -40.0 if xc < -40.0 else xc
    xc = xc if xc == xc else 0.0
    ni, r = _reduce_ln2(xc)
    w = _expm1_tail(r)
    s = _pow2(ni if ni < 53 else 53)
    moderate = ((s - 1.0) + s * r) + s * w
    nb = ni if ni > 54 else 54
    t = _pow2(-(nb if nb < 100 else 100))
    n1 = (nb & 0x7FF) >> 1
    large = (((r + w) - t) + 1.0) * _pow2(n1) * _pow2(nb - n1)
    res = moderate if ni <= 53 else large
    return x if (x == 0.0) | (x != x) else res


@point
def log(x):
    """Natural logarithm. x = 2**k m with m in [sqrt(1/2), sqrt(2)) taken from the bits
    (subnormal x prescaled by 2**54), then log(m) = 2 atanh(s), s = (m-1)/(m+1), by an
    odd polynomial of degree 15 in s. Relative error <= 2 ulp (measured ~1), also near x = 1
    where log ~ x - 1. log(0) = -inf, log(x < 0) = NaN, log(inf) = inf, NaN gives NaN."""
    tiny = x < _DBL_MIN
    xs = x * _TWO54 if tiny else x
    k, m = _split_sqrt2(xs)
    k = k - 54.0 if tiny else k
    res = _log_kernel(m - 1.0, k, 0.0)
    res = res if x < _INF else x
    res = -_INF if x == 0.0 else res
    return _NAN if x < 0.0 else res


@point
def log1p(x):
    """log(1 + x). u = 1 + x is split as in :func:`log`; where u's exponent is 0 the
    polynomial takes f = x itself (exact), elsewhere f = m - 1 plus the rounding error of
    1 + x divided by u. Relative error <= 3 ulp (measured ~1), x to round-off for tiny |x|.
    log1p(-1) = -inf, log1p(x < -1) = NaN, log1p(inf) = inf, NaN gives NaN, -0.0 gives -0.0."""
    u = 1.0 + x
    c = (1.0 - (u - x)) if u > 2.0 else (x - (u - 1.0))
    k, m = _split_sqrt2(u)
    k0 = k == 0.0
    f = x if k0 else m - 1.0
    corr = 0.0 if k0 else c / u
    res = _log_kernel(f, k, corr)
    res = res if x < _INF else x
    res = -_INF if x == -1.0 else res
    res = _NAN if x < -1.0 else res
    return x if x == 0.0 else res


@point
def acos(x):
    """Arc cosine on [-1, 1]. |x| <= 1/2: pi/2 - asin(x); |x| > 1/2: the half-angle form
    acos(|x|) = 2 asin(sqrt((1 - |x|)/2)) (exact argument, so accurate to a few ulp of the
    result near x = 1) and pi minus that for x < 0; asin(s) = s + s z P(z), z = s^2 <= 1/4,
    degree-12 P (degree 27 in s). Absolute error <= 2e-16*pi (measured: 1 ulp of the
    result); acos(1) = 0, acos(-1) = pi, |x| > 1 or NaN gives NaN (callers clamp)."""
    ax = abs(x)
    small = ax <= 0.5
    z = x * x if small else 0.5 - 0.5 * ax
    s = x if small else math.sqrt(z)
    z2 = z * z
    z4 = z2 * z2
    p = _poly(_ASIN_P, (z, z2, z4, z4 * z4))
    a = s + s * (z * p)
    pos = x > 0.0
    base_hi = _PIO2_HI if small else (0.0 if pos else _PI_HI)
    base_lo = _PIO2_LO if small else (0.0 if pos else _PI_LO)
    mult = 1.0 if small else (-2.0 if pos else 2.0)
    res = base_hi - (mult * a - base_lo)
    return _NAN if ax > 1.0 else res


@point
def cos_sin(x):
    """(cos x, sin x) for |x| <= 4 (the contract). x = n pi/2 + r (Cody-Waite with a
    two-part pi/2 whose high part has 33 bits, |r| <= pi/4), degree-13 odd polynomial for
    sin r and degree-14 even one for cos r, quadrant n mod 4 applied by selects. Absolute
    error <= 2 ulp of 1 (measured 0.5). The reduction stays as accurate up to |x| = 1e6
    (tested; n * hi is exact for |n| < 2**20); there is no large-argument reduction beyond.
    sin(-0.0) = -0.0, inf or NaN gives NaN."""
    kd = x * _TWO_OVER_PI + _SHIFT
    n = kd - _SHIFT
    q = as_int(kd) & 3
    r = (x - n * _PIO2_HI_CW) - n * _PIO2_LO_CW
    z = r * r
    cs_ = _SIN_S
    cc_ = _COS_C
    sp = cs_[0] + z * (cs_[1] + z * (cs_[2] + z * (cs_[3] + z * (cs_[4] + z * cs_[5]))))
    cp = cc_[0] + z * (cc_[1] + z * (cc_[2] + z * (cc_[3] + z * (cc_[4] + z * cc_[5]))))
    sn = r + r * (z * sp)
    cs = 1.0 - (0.5 * z - z * (z * cp))
    swap = (q & 1) != 0
    c0 = sn if swap else cs
    s0 = cs if swap else sn
    cosv = -c0 if ((q + 1) & 2) != 0 else c0
    sinv = -s0 if (q & 2) != 0 else s0
    sinv = x if x == 0.0 else sinv
    return cosv, sinv


@point
def erf(x):
    """Error function. |x| < 1: x P(x^2), P the Taylor series economised to degree 12 on
    [0, 1]; 1 <= |x| <= 6: 1 - exp(-x^2) g(|x|), g = exp(x^2) erfc (an entire function) by its
    degree-29 Chebyshev interpolant on [1, 6] in powers of u = 0.4 |x| - 1.4 (the product is at
    most erfc(1) = 0.157, so its few-ulp error is a fraction of an ulp of the result); |x| > 6
    is clamped to 6, which gives +-1 exactly (erfc(6) < 2.2e-17 rounds away). Both branches are
    computed and one is selected. Relative error <= 2 ulp (tests/test_vecmath.py); erf(-x) = -erf(x),
    erf(-0.0) = -0.0, NaN gives NaN."""
    ax = abs(x)
    z = x * x
    c = _ERF_SMALL  # Horner here: Estrin's order loses up to 2 ulp more on this series
    p = c[0] + z * (c[1] + z * (c[2] + z * (c[3] + z * (c[4] + z * (c[5] + z * (
        c[6] + z * (c[7] + z * (c[8] + z * (c[9] + z * (c[10] + z * (c[11] + z * c[12])))))))))))
    small = x * p
    xb = 1.0 if ax < 1.0 else (6.0 if ax > 6.0 else ax)
    u = 0.4 * xb - 1.4
    u2 = u * u
    u4 = u2 * u2
    u8 = u4 * u4
    big = 1.0 - exp(-(xb * xb)) * _poly(_ERFC_SCALED, (u, u2, u4, u8, u8 * u8))
    res = small if ax < 1.0 else (big if x > 0.0 else -big)
    return x if x != x else res
