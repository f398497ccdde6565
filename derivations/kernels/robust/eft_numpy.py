"""Error-free transformations on float64 NumPy arrays, for the robust kernels' NumPy backend.

TwoSum (Knuth) and FastTwoSum (Dekker, |a| ≥ |b|) return a rounded sum and its exact error; TwoProduct
returns a rounded product and its exact error by Veltkamp's splitting (NumPy has no FMA). eft_numba.py has
the same names as scalar Numba functions, TwoProduct by a hardware FMA.
"""

SPLITTER = 134217729.0  # 2**27 + 1: Veltkamp's split of a float64 into two 26-bit halves


def two_sum(a, b):
    """(s, e) with s = fl(a + b) and a + b = s + e exactly."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def fast_two_sum(a, b):
    """(s, e) with s = fl(a + b) and a + b = s + e exactly, when |a| ≥ |b| (or a is 0)."""
    s = a + b
    return s, b - (s - a)


def _split(a):
    t = SPLITTER * a
    hi = t - (t - a)
    return hi, a - hi


def two_prod(a, b):
    """(p, e) with p = fl(a·b) and a·b = p + e exactly (no overflow in the splitting)."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


NUMPY = {"two_sum": two_sum, "fast_two_sum": fast_two_sum, "two_prod": two_prod}
