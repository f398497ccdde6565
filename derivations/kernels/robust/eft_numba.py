"""The error-free transformations of eft.py as scalar Numba functions (inlined into the generated loops), TwoProduct
by a hardware FMA; cached on disk."""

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
