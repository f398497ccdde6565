"""The exact discriminant of a ray, from its float inputs in rational arithmetic: for the rare lanes whose computed
Δ is too close to 0 for its sign to be certain (near-tangent rays, and products that underflow).

``settled(uncertain, hi, lo, o1, …, r, scale)`` returns (hi, lo) unchanged where ``uncertain`` is False, else the
exact Δ·2**scale as a pair (-1.0 where Δ < 0 rounds to zero, so that a miss stays a miss). Numba: scalars, the
exact arithmetic in object mode; ``settled_arrays``: the same on NumPy arrays, lane by lane where uncertain.
"""

from fractions import Fraction

import numba
import numpy as np

MARGIN = 2.0**-100  # precise's Δ is within MARGIN·(b'² + a|c|) + FLOOR of the exact one (b', a, c: pairs)
FLOOR = 2.0**-1000  # what underflow can cost in range


def discriminant(o1, o2, o3, d1, d2, d3, c1, c2, c3, r, scale):
    """(hi, lo): Δ = (f·d)² − (d·d)(f·f − r²), f = o − c, times 2**scale, exactly, rounded to a pair."""
    f = [Fraction(float(o)) - Fraction(float(c)) for o, c in ((o1, c1), (o2, c2), (o3, c3))]
    d = [Fraction(float(x)) for x in (d1, d2, d3)]
    r = Fraction(float(r))
    b = sum(x * y for x, y in zip(f, d))
    delta = (b * b - sum(x * x for x in d) * (sum(x * x for x in f) - r * r)) * Fraction(2) ** int(scale)
    hi = float(delta)
    if hi == 0 and delta < 0:
        return -1.0, 0.0
    return hi, float(delta - Fraction(hi))


@numba.njit(cache=True, error_model="numpy")
def settled(uncertain, hi, lo, o1, o2, o3, d1, d2, d3, c1, c2, c3, r, scale):
    """(hi, lo), or the exact Δ·2**scale where uncertain (see the module)."""
    if not uncertain:
        return hi, lo
    with numba.objmode(hi="float64", lo="float64"):
        hi, lo = discriminant(o1, o2, o3, d1, d2, d3, c1, c2, c3, r, scale)
    return hi, lo


def settled_arrays(uncertain, hi, lo, o1, o2, o3, d1, d2, d3, c1, c2, c3, r, scale):
    """``settled`` on float64 arrays (scale an integer or an array of them)."""
    lanes = np.flatnonzero(uncertain)
    if not lanes.size:
        return hi, lo
    hi, lo = (np.broadcast_to(np.asarray(x, np.float64), np.shape(uncertain)).copy() for x in (hi, lo))
    inputs = np.broadcast_arrays(o1, o2, o3, d1, d2, d3, c1, c2, c3, r, scale)
    for i in lanes:
        hi[i], lo[i] = discriminant(*(x[i] for x in inputs))
    return hi, lo
