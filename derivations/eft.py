"""Error-free transformations and double-double arithmetic, for the precise path of the robust kernels.

A double-double is a pair (hi, lo) of float64 with hi = fl(hi + lo): about 106 bits. TwoSum (Knuth) and
TwoProduct (an FMA on Numba; Dekker/Veltkamp splitting on NumPy, which has no FMA) return a rounded result
and its exact error. ``NUMPY`` holds elementwise array versions; eft_numba.py the same names as
scalar Numba functions (inlined into the generated loops): dd, dd_add, dd_sub, dd_neg, dd_mul, dd_sq, dd_div,
dd_sqrt, dd_round, two_diff.
"""

import numpy as np

SPLITTER = 134217729.0  # 2**27 + 1: Veltkamp's split of a float64 into two 26-bit halves


def _numpy():
    """Elementwise double-double arithmetic on float64 arrays (Dekker's TwoProduct: no FMA in NumPy)."""

    def two_sum(a, b):
        s = a + b
        bb = s - a
        return s, (a - (s - bb)) + (b - bb)

    def fast_two_sum(a, b):
        s = a + b
        return s, b - (s - a)

    def split(a):
        t = SPLITTER * a
        hi = t - (t - a)
        return hi, a - hi

    def two_prod(a, b):
        p = a * b
        ah, al = split(a)
        bh, bl = split(b)
        return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl

    return _dd_ops(two_sum, fast_two_sum, two_prod, np.sqrt, lambda cond, x, y: np.where(cond, x, y))


def _dd_ops(two_sum, fast_two_sum, two_prod, sqrt, select):
    """The double-double operations built from the three error-free transformations."""

    def dd(x):
        return x, x * 0.0

    def dd_add(x, y):
        s, e = two_sum(x[0], y[0])
        t, f = two_sum(x[1], y[1])
        s, e = fast_two_sum(s, e + t)
        return fast_two_sum(s, e + f)

    def dd_neg(x):
        return -x[0], -x[1]

    def dd_sub(x, y):
        return dd_add(x, dd_neg(y))

    def dd_mul(x, y):
        p, e = two_prod(x[0], y[0])
        return fast_two_sum(p, e + (x[0] * y[1] + x[1] * y[0]))

    def dd_sq(x):
        return dd_mul(x, x)

    def dd_div(x, y):
        q1 = x[0] / y[0]
        p = dd_mul(y, dd(q1))
        rest = dd_sub(x, p)
        return fast_two_sum(q1, rest[0] / y[0])

    def dd_sqrt(x):
        root = sqrt(select(x[0] > 0.0, x[0], 1.0))
        p, e = two_prod(root, root)
        correction = ((x[0] - p) - e + x[1]) / (2.0 * root)
        hi, lo = fast_two_sum(root, correction)
        return select(x[0] > 0.0, hi, x[0] * 0.0), select(x[0] > 0.0, lo, x[0] * 0.0)

    def dd_round(x):
        return x[0] + x[1]

    def two_diff(a, b):
        return two_sum(a, -b)

    return {"dd": dd, "dd_add": dd_add, "dd_sub": dd_sub, "dd_neg": dd_neg, "dd_mul": dd_mul, "dd_sq": dd_sq,
            "dd_div": dd_div, "dd_sqrt": dd_sqrt, "dd_round": dd_round, "two_diff": two_diff}


NUMPY = _numpy()
