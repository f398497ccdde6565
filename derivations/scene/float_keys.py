"""float64 ↔ int64 and float32 ↔ int32 keys that order as the floats do, so that a min or max over SIMD lanes is
an integer reduction (which LLVM vectorises; a float one it leaves scalar, not knowing that no NaN arises), and
float64 → float32 rounded down or up through them."""

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

LARGEST = 0x7FFFFFFFFFFFFFFF  # above every float's key (+inf's included)
SMALLEST = -0x7FFFFFFFFFFFFFFF - 1  # below every float's key (−inf's included)
LARGEST32 = np.int32(0x7FFFFFFF)  # above every float32's key
FLOAT32_MAX = float(np.finfo(np.float32).max)  # the largest float32, as a float


def _bitcast(source, target, llvm_target):
    """An intrinsic reading a ``source`` value's bits as a ``target`` (types of the same width)."""

    @intrinsic
    def cast(typingctx, x):
        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], llvm_target)

        return target(source), codegen

    return cast


_bits = _bitcast(types.float64, types.int64, ir.IntType(64))
_float = _bitcast(types.int64, types.float64, ir.DoubleType())
_bits32 = _bitcast(types.float32, types.int32, ir.IntType(32))
_float32 = _bitcast(types.int32, types.float32, ir.FloatType())


@numba.njit(inline="always")
def key(x):
    """An int64 that orders as the float64 x does (x not NaN; −0 just below +0)."""
    b = _bits(x)
    return b if b >= 0 else b ^ LARGEST


@numba.njit(inline="always")
def value(k):
    """The float64 whose key is k."""
    return _float(k if k >= 0 else k ^ LARGEST)


@intrinsic
def _flip32(typingctx, x):
    """x ^ 0x7FFFFFFF kept in 32 bits (Numba's own ^ widens an int32 to int64, and with it the SIMD lanes)."""

    def codegen(context, builder, signature, args):
        return builder.xor(args[0], ir.Constant(ir.IntType(32), 0x7FFFFFFF))

    return types.int32(types.int32), codegen


@numba.njit(inline="always")
def key32(x):
    """An int32 that orders as the float32 x does (x not NaN; −0 just below +0)."""
    b = _bits32(x)
    return b if b >= 0 else _flip32(b)


@numba.njit(inline="always")
def value32(k):
    """The float32 whose key is k."""
    return _float32(k if k >= 0 else _flip32(k))


@numba.njit(inline="always")
def down32(x):
    """The largest float32 ≤ the float64 x (x not NaN)."""
    f = np.float32(x)
    return value32(np.int32(key32(f) - np.int32(np.float64(f) > x)))


@numba.njit(inline="always")
def up32(x):
    """The smallest float32 ≥ the float64 x (x not NaN)."""
    f = np.float32(x)
    return value32(np.int32(key32(f) + np.int32(np.float64(f) < x)))
