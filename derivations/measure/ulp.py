"""Floating-point formats and distances in units in the last place (ULP) of an output dtype."""

import math
from typing import NamedTuple

import numpy as np


class Format(NamedTuple):
    """A binary floating-point format: precision in bits and the normal exponent range."""

    name: str
    precision: int
    emin: int
    emax: int


FORMATS = {
    "float32": Format("float32", 24, -126, 127),
    "float64": Format("float64", 53, -1022, 1023),
}


def float_format(dtype):
    """The Format of ``float32`` or ``float64`` (a NumPy dtype or its name)."""
    name = np.dtype(dtype).name
    if name not in FORMATS:
        raise TypeError(f"dtype: expected float32 or float64, got {name}")
    return FORMATS[name]


def round_rational(num, den, fmt):
    """The rational num/den rounded to nearest, ties to even, in ``fmt``, as a Python float (inf past the range)."""
    if den <= 0:
        raise ValueError(f"den: expected a positive integer, got {den}")
    if num == 0:
        return 0.0
    sign = -1.0 if num < 0 else 1.0
    num = abs(num)
    e = num.bit_length() - den.bit_length()
    if (num << max(0, -e)) < (den << max(0, e)):
        e -= 1  # now 2**e <= num/den < 2**(e+1)
    if e > fmt.emax:
        return sign * math.inf
    q = max(e, fmt.emin) - (fmt.precision - 1)  # exponent of the last place
    top, bottom = (num, den << q) if q >= 0 else (num << -q, den)
    m, rem = divmod(top, bottom)
    if 2 * rem > bottom or (2 * rem == bottom and m & 1):
        m += 1
    if q + m.bit_length() - 1 > fmt.emax:
        return sign * math.inf
    return sign * math.ldexp(m, q)


def ulp(exact, residual, dtype):
    """ULP of the exact value ``exact + residual`` (exact already rounded to dtype) in dtype, as float64."""
    fmt = float_format(dtype)
    exact = np.asarray(exact, dtype=np.float64)
    residual = np.asarray(residual, dtype=np.float64)
    magnitude = np.abs(exact)
    _, e = np.frexp(magnitude)  # magnitude = m * 2**e, m in [0.5, 1)
    power_of_two = magnitude == np.ldexp(0.5, e)
    below = power_of_two & (np.sign(residual) == -np.sign(exact)) & (residual != 0)
    e = np.where(magnitude == 0, fmt.emin, e - 1 - below)  # floor(log2 |exact value|); 0 has the smallest ulp
    return np.ldexp(1.0, np.maximum(e, fmt.emin) - (fmt.precision - 1))


def ulp_error(computed, exact, residual, dtype):
    """|computed − (exact + residual)| in ULPs of the exact value in dtype; NaN where either side is not finite."""
    computed = np.asarray(computed, dtype=np.float64)
    exact = np.asarray(exact, dtype=np.float64)
    with np.errstate(invalid="ignore", over="ignore"):
        error = np.abs((computed - exact) - residual) / ulp(exact, residual, dtype)
    return np.where(np.isfinite(computed) & np.isfinite(exact), error, np.nan)


def is_normal(values, dtype):
    """Whether each value is a finite, non-zero, normal number of dtype (where ULP bounds are promised)."""
    values = np.abs(np.asarray(values, dtype=np.float64))
    info = np.finfo(dtype)
    return np.isfinite(values) & (values >= info.tiny) & (values <= info.max)
