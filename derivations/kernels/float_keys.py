"""float64 ↔ int64 keys that order as the floats do, so that a min or max over SIMD lanes is an integer reduction
(which LLVM vectorises; a float one it leaves scalar, not knowing that no NaN arises)."""

import numba
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

LARGEST = 0x7FFFFFFFFFFFFFFF  # above every float's key (+inf's included)
SMALLEST = -0x7FFFFFFFFFFFFFFF - 1  # below every float's key (−inf's included)


@intrinsic
def _bits(typingctx, x):
    """The bits of a float64 as an int64."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _float(typingctx, x):
    """The float64 with an int64's bits."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@numba.njit(inline="always")
def key(x):
    """An int64 that orders as the float64 x does (x not NaN; −0 just below +0)."""
    b = _bits(x)
    return b if b >= 0 else b ^ LARGEST


@numba.njit(inline="always")
def value(k):
    """The float64 whose key is k."""
    return _float(k if k >= 0 else k ^ LARGEST)
