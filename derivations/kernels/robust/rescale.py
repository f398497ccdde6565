"""Exact power-of-two rescaling for rays at the ends of float64's range, as Numba scalars and NumPy arrays.

Scaling o − c and r by 2ᵏ and d by 2ʲ is exact in binary floating point and scales every root t by 2ᵏ⁻ʲ, so
a ray whose products would overflow or underflow is solved at unit scale and its roots scaled back. ``rescale``
returns f = o − c as exact pairs and r scaled so that the largest of |f_k|, r lies in [0.5, 1), d scaled so that
its largest |d_k| does, the shift (a root of the scaled ray times 2**shift is a root of the given one) and the
scale of the discriminant.
``unscale`` applies the shift to a pair hi + lo with one rounding, also where the result is subnormal.
Parts of the inputs below 2⁻¹⁰⁷⁴ after scaling (more than 2¹⁰⁷⁴ times smaller than the ray's largest) are lost;
no other bit is.
"""

import math

import numba
import numpy as np

from .eft_numba import two_sum
from .eft_numpy import two_sum as two_sum_arrays

jit = numba.njit(inline="always", cache=True, error_model="numpy")
QUARTER_FROM = 2.0**1021  # from here o − c could overflow: positions are first scaled by 1/4
TINY = 2.0**-1022  # the smallest normal float64
SUBNORMAL_ULP = 1074  # 2⁻¹⁰⁷⁴: the spacing of the subnormals


@jit
def rescale(o1, o2, o3, d1, d2, d3, c1, c2, c3, r):
    """(f1_hi, f1_lo, f2_hi, f2_lo, f3_hi, f3_lo, d1, d2, d3, r, shift, scale) of the scaled ray (see the module);
    its Δ is the given ray's times 2**scale."""
    big = max(abs(o1), abs(o2), abs(o3), abs(c1), abs(c2), abs(c3), r)
    p = -2 if big >= QUARTER_FROM else 0
    f1_hi, f1_lo = two_sum(math.ldexp(o1, p), -math.ldexp(c1, p))
    f2_hi, f2_lo = two_sum(math.ldexp(o2, p), -math.ldexp(c2, p))
    f3_hi, f3_lo = two_sum(math.ldexp(o3, p), -math.ldexp(c3, p))
    r = math.ldexp(r, p)
    k = math.frexp(max(abs(f1_hi), abs(f2_hi), abs(f3_hi), r))[1]
    j = math.frexp(max(abs(d1), abs(d2), abs(d3)))[1]
    return (math.ldexp(f1_hi, -k), math.ldexp(f1_lo, -k), math.ldexp(f2_hi, -k), math.ldexp(f2_lo, -k),
            math.ldexp(f3_hi, -k), math.ldexp(f3_lo, -k), math.ldexp(d1, -j), math.ldexp(d2, -j),
            math.ldexp(d3, -j), math.ldexp(r, -k), k - j - p, 2 * (p - k - j))


@jit
def unscale(hi, lo, shift):
    """fl(2**shift · (hi + lo)), rounded once: ±inf past the range, correctly rounded among the subnormals."""
    t = math.ldexp(hi + lo, shift)
    if not abs(t) < TINY:  # normal, ±inf or NaN: hi + lo was rounded once and the scaling is exact
        return t
    whole = math.ldexp(hi, SUBNORMAL_ULP + shift)  # in units of 2⁻¹⁰⁷⁴: below 2⁵², exact
    part = math.ldexp(lo, SUBNORMAL_ULP + shift)
    n = np.rint(whole)  # ties to even; a tie of hi alone is broken by the sign of lo
    rest = whole - n
    if rest == 0.5 and part > 0:
        n += 1.0
    elif rest == -0.5 and part < 0:
        n -= 1.0
    return math.ldexp(n, -SUBNORMAL_ULP)


def rescale_arrays(o1, o2, o3, d1, d2, d3, c1, c2, c3, r):
    """``rescale`` on float64 arrays (one ray per element)."""
    with np.errstate(over="ignore", under="ignore"):
        return _rescale_arrays(o1, o2, o3, d1, d2, d3, c1, c2, c3, r)


def _rescale_arrays(o1, o2, o3, d1, d2, d3, c1, c2, c3, r):
    big = np.maximum.reduce([np.abs(x) for x in (o1, o2, o3, c1, c2, c3)] + [r])
    p = np.where(big >= QUARTER_FROM, -2, 0)
    f = [two_sum_arrays(np.ldexp(o, p), -np.ldexp(c, p)) for o, c in ((o1, c1), (o2, c2), (o3, c3))]
    r = np.ldexp(r, p)
    k = np.frexp(np.maximum.reduce([np.abs(hi) for hi, _ in f] + [r]))[1]
    j = np.frexp(np.maximum.reduce([np.abs(d1), np.abs(d2), np.abs(d3)]))[1]
    return (*(np.ldexp(x, -k) for pair in f for x in pair), *(np.ldexp(x, -j) for x in (d1, d2, d3)),
            np.ldexp(r, -k), k - j - p, 2 * (p - k - j))


def unscale_arrays(hi, lo, shift):
    """``unscale`` on float64 arrays."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        t = np.ldexp(hi + lo, shift)
        whole, part = np.ldexp(hi, SUBNORMAL_ULP + shift), np.ldexp(lo, SUBNORMAL_ULP + shift)
        n = np.rint(whole)
        rest = whole - n
        n = n + ((rest == 0.5) & (part > 0)) - ((rest == -0.5) & (part < 0))
        return np.where(np.abs(t) < TINY, np.ldexp(n, -SUBNORMAL_ULP), t)
