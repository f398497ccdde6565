"""The double-double arithmetic of eft.py as scalar Numba functions, TwoProduct by a hardware FMA; cached on disk."""

import math

import numba
from numba import types
from numba.extending import intrinsic

jit = numba.njit(inline="always", cache=True, error_model="numpy")


@intrinsic
def fma(typingctx, x, y, z):
    """x·y + z with one rounding (LLVM's fma), for TwoProduct."""
    if isinstance(x, types.Float) and x == y == z:
        return x(x, y, z), lambda context, builder, sig, args: builder.fma(*args)
    return None


@jit
def two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


@jit
def fast_two_sum(a, b):
    s = a + b
    return s, b - (s - a)


@jit
def two_prod(a, b):
    p = a * b
    return p, fma(a, b, -p)


@jit
def two_diff(a, b):
    return two_sum(a, -b)


@jit
def dd(x):
    return x, 0.0


@jit
def dd_add(x, y):
    s, e = two_sum(x[0], y[0])
    t, f = two_sum(x[1], y[1])
    s, e = fast_two_sum(s, e + t)
    return fast_two_sum(s, e + f)


@jit
def dd_neg(x):
    return -x[0], -x[1]


@jit
def dd_sub(x, y):
    return dd_add(x, (-y[0], -y[1]))


@jit
def dd_mul(x, y):
    p, e = two_prod(x[0], y[0])
    return fast_two_sum(p, e + (x[0] * y[1] + x[1] * y[0]))


@jit
def dd_sq(x):
    return dd_mul(x, x)


@jit
def dd_div(x, y):
    q1 = x[0] / y[0]
    rest = dd_sub(x, dd_mul(y, (q1, 0.0)))
    return fast_two_sum(q1, rest[0] / y[0])


@jit
def dd_sqrt(x):
    if not x[0] > 0.0:
        return (math.sqrt(x[0]) if x[0] < 0.0 else 0.0), 0.0
    root = math.sqrt(x[0])
    p, e = two_prod(root, root)
    return fast_two_sum(root, ((x[0] - p) - e + x[1]) / (2.0 * root))


@jit
def dd_round(x):
    return x[0] + x[1]
