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


def split(a):
    """(hi, lo) with a = hi + lo exactly, each of 26 bits (Veltkamp; no overflow in SPLITTER·a)."""
    t = SPLITTER * a
    hi = t - (t - a)
    return hi, a - hi


def two_prod(a, b):
    """(p, e) with p = fl(a·b) and a·b = p + e exactly (no overflow in the splitting)."""
    return two_prod_split(a, *split(a), b, *split(b))


def two_prod_split(a, ah, al, b, bh, bl):
    """two_prod(a, b) from the splits of a and b (a program splits each operand once)."""
    p = a * b
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def two_square(a, ah, al):
    """two_prod(a, a) from a's split: a·a = p + e exactly, 2·ah·al one product fewer (Dekker's squaring)."""
    p = a * a
    return p, ((ah * ah - p) + 2.0 * ah * al) + al * al


NUMPY = {"two_sum": two_sum, "fast_two_sum": fast_two_sum, "two_prod": two_prod, "split": split,
         "two_prod_split": two_prod_split, "two_square": two_square}
