"""Exact ground truth: the ray–sphere roots of the given float inputs, correctly rounded to the output dtype.

Every float is an integer times a power of two, so with one exponent per ray for positions (o, c, r) and one
for the direction d, the half-b quadratic a t² + 2 b t + c has integer coefficients (up to powers of two):
a = d·d, b = (o−c)·d, c = ‖o−c‖² − r², and the discriminant Δ = b² − a c is an exact integer. Its sign decides
hit or miss. The roots (−b ∓ √Δ)/a are taken in the cancellation-free form q = −(b + sign(b)√Δ), t = q/a and
c/q, with √Δ bracketed by ``math.isqrt`` to enough bits that both ends of the bracket round to the same float
(Ziv's strategy; a perfect square Δ gives the exact rational root instead).
"""

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .ulp import float_format, round_rational, ulp_error

_GUARD_BITS = 40


@dataclass(frozen=True)
class ExactRoots:
    """Exact hit/miss and roots of float rays, rounded to ``dtype``; residuals hold exact − rounded (float64)."""

    dtype: np.dtype
    discriminant_sign: np.ndarray  # int8: −1 miss, 0 tangent, +1 two roots
    t_near: np.ndarray  # float64 holding dtype values; NaN where the line misses
    t_far: np.ndarray
    near_residual: np.ndarray
    far_residual: np.ndarray
    near_sign: np.ndarray  # int8: the exact root's sign (−1, 0, +1), also where it rounds to ±0; 0 on a miss
    far_sign: np.ndarray

    @property
    def hit(self):
        """The line meets the sphere: the exact discriminant is ≥ 0."""
        return self.discriminant_sign >= 0

    def first_hit(self):
        """(t, residual, exists): the first exact root ≥ 0 as rounded (inf where none) and exact − rounded, and
        whether it exists (a root past the largest float counts; a negative root that rounds to −0 does not)."""
        near_ok, far_ok = self.hit & (self.near_sign >= 0), self.hit & (self.far_sign >= 0)
        t = np.where(near_ok, self.t_near, np.where(far_ok, self.t_far, np.inf))
        residual = np.where(near_ok, self.near_residual, np.where(far_ok, self.far_residual, 0.0))
        return t, residual, far_ok

    def ulp_error(self, t_near, t_far):
        """The ULP errors (near, far) of computed roots against these exact ones; NaN where not comparable."""
        return (ulp_error(t_near, self.t_near, self.near_residual, self.dtype),
                ulp_error(t_far, self.t_far, self.far_residual, self.dtype))


def _rays(origins, directions, centers, radii):
    """The inputs as float64 arrays of shapes (N, 3) and (N,), the broadcast shape, and the output dtype."""
    arrays = {}
    for name, value, trailing in (("origins", origins, 3), ("directions", directions, 3),
                                  ("centers", centers, 3), ("radii", radii, 0)):
        array = np.asarray(value)
        if array.dtype.kind not in "biuf" or (array.dtype.kind == "f" and array.dtype.itemsize > 8):
            raise TypeError(f"{name}: expected real numbers of at most 64 bits, got dtype {array.dtype}")
        if trailing and (array.ndim == 0 or array.shape[-1] != trailing):
            raise ValueError(f"{name}: expected shape (..., 3), got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name}: expected finite values")
        arrays[name] = array
    dtype = np.result_type(*(a.dtype if a.dtype.kind == "f" else np.float64 for a in arrays.values()))
    if dtype not in (np.float32, np.float64):
        dtype = np.dtype(np.float64)
    try:
        shape = np.broadcast_shapes(arrays["origins"].shape[:-1], arrays["directions"].shape[:-1],
                                    arrays["centers"].shape[:-1], arrays["radii"].shape)
    except ValueError:
        raise ValueError("origins, directions, centers, radii: shapes do not broadcast: "
                         + ", ".join(str(a.shape) for a in arrays.values())) from None
    flat = {name: np.broadcast_to(a.astype(np.float64), shape + ((3,) if name != "radii" else ()))
            .reshape((-1, 3) if name != "radii" else -1) for name, a in arrays.items()}
    if np.any(flat["radii"] <= 0):
        raise ValueError("radii: expected positive values")
    if np.any(np.all(flat["directions"] == 0, axis=1)):
        raise ValueError("directions: expected non-zero vectors")
    return flat, shape, dtype


def _integers(values):
    """Each row of float64 ``values`` as Python integers times one power of two: (rows of ints, exponents)."""
    mantissa, exponent = np.frexp(values)
    m = (mantissa * 2.0**53).astype(np.int64)
    e = (exponent - 53).astype(np.int64)
    e_row = np.where(m != 0, e, np.iinfo(np.int64).max).min(axis=1)
    shift = np.where(m != 0, e - e_row[:, None], 0)
    rows = [[v << s for v, s in zip(mv, sv)] for mv, sv in zip(m.tolist(), shift.tolist())]
    return rows, e_row.tolist()


def _scaled(num, den, exponent):
    """num/den · 2**exponent as an integer ratio with a positive denominator."""
    if den < 0:
        num, den = -num, -den
    return (num << exponent, den) if exponent >= 0 else (num, den << -exponent)


def _rounded(bounds, fmt):
    """The float both ends of a bracket round to (None when they differ) and exact − rounded from its low end."""
    (n_lo, d_lo), (n_hi, d_hi) = bounds
    value = round_rational(n_lo, d_lo, fmt)
    if round_rational(n_hi, d_hi, fmt) != value:
        return None
    if not math.isfinite(value):
        return value, 0.0
    a, b = value.as_integer_ratio()
    return value, (n_lo * b - a * d_lo) / (d_lo * b)


def _roots(b, a, c, discriminant, exponent, fmt):
    """(t_near, near residual, t_far, far residual, near sign, far sign) of a t² + 2 b t + c = 0 scaled by
    2**exponent; Δ ≥ 0."""
    root = math.isqrt(discriminant)
    if root * root == discriminant:
        if b == 0 and root == 0:
            return 0.0, 0.0, 0.0, 0.0, 0, 0  # double root at 0 (then c = 0)
        brackets, k = ((root, root),), 0  # exact: the bracket has zero width
    else:
        k = max(0, fmt.precision + _GUARD_BITS - discriminant.bit_length() // 2)
        brackets = None
    while True:
        if brackets is None:
            low = math.isqrt(discriminant << (2 * k))  # low ≤ √Δ·2**k < low + 1
            ends = (low, low + 1)
        else:
            ends = brackets[0]
        q = [(abs(b) << k) + s for s in ends]  # |q|·2**k at each end; no cancellation
        sign = -1 if b >= 0 else 1  # q = −(b + sign(b)√Δ), with sign(0) = +1
        first = [_scaled(sign * m, a << k, exponent) for m in q]  # q/a
        second = [_scaled(c << k, sign * m, exponent) for m in q]  # c/q
        first_r, second_r = _rounded(first, fmt), _rounded(second, fmt)
        if first_r is not None and second_r is not None:
            break
        k += 64
        brackets = None
    signs = (sign, sign * ((c > 0) - (c < 0)))  # of q/a and of c/q
    (near, near_res), (far, far_res) = (first_r, second_r) if sign < 0 else (second_r, first_r)
    near_sign, far_sign = signs if sign < 0 else signs[::-1]
    return near, near_res, far, far_res, near_sign, far_sign


def exact_roots(origins, directions, centers, radii, *, dtype=None):
    """The exact roots t_near ≤ t_far of ‖o + t d − c‖² = r² for the given floats, correctly rounded to dtype.

    Inputs broadcast like ``roots()``; dtype defaults to the inputs' float type (integers count as float64).
    """
    flat, shape, input_dtype = _rays(origins, directions, centers, radii)
    dtype = np.dtype(input_dtype if dtype is None else dtype)
    fmt = float_format(dtype)
    positions, e_pos = _integers(np.column_stack([flat["origins"], flat["centers"], flat["radii"]]))
    directions_int, e_dir = _integers(flat["directions"])
    n = len(e_pos)
    sign = np.zeros(n, dtype=np.int8)
    out = np.full((4, n), np.nan)
    signs = np.zeros((2, n), dtype=np.int8)
    for i, (p, d, ep, ed) in enumerate(zip(positions, directions_int, e_pos, e_dir)):
        f = (p[0] - p[3], p[1] - p[4], p[2] - p[5])  # o − c, exact
        a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
        b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2]
        c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - p[6] * p[6]
        discriminant = b * b - a * c
        if discriminant < 0:
            sign[i] = -1
            continue
        sign[i] = 1 if discriminant > 0 else 0
        *out[:, i], signs[0, i], signs[1, i] = _roots(b, a, c, discriminant, ep - ed, fmt)
    near, near_res, far, far_res = (row.reshape(shape) for row in out)
    return ExactRoots(dtype, sign.reshape(shape), near, far,
                      np.where(np.isnan(near), np.nan, near_res), np.where(np.isnan(far), np.nan, far_res),
                      signs[0].reshape(shape), signs[1].reshape(shape))


def surface_distance(points, centers, radii):
    """|‖p − c‖ − r| for float points, computed from the exact ‖p − c‖² − r² (float64 result, rows broadcast)."""
    points, centers = np.broadcast_arrays(np.asarray(points, dtype=np.float64), np.asarray(centers, dtype=np.float64))
    radii = np.broadcast_to(np.asarray(radii, dtype=np.float64), points.shape[:-1])
    flat_p, flat_c, flat_r = points.reshape(-1, 3), centers.reshape(-1, 3), radii.ravel()
    out = np.empty(len(flat_r))
    for i, (p, c, r) in enumerate(zip(flat_p.tolist(), flat_c.tolist(), flat_r.tolist())):
        excess = sum((Fraction(pi) - Fraction(ci)) ** 2 for pi, ci in zip(p, c)) - Fraction(r) ** 2
        out[i] = abs(excess) / (math.sqrt(sum((pi - ci) ** 2 for pi, ci in zip(p, c))) + r)
    return out.reshape(radii.shape)
