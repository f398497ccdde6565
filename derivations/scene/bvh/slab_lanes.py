"""The slab test of one ray against all WIDE boxes of a node in float32, the WIDE lanes in one register, as LLVM IR.

``entered_lanes`` loads the node's six plane rows (bvh/build.py's layout: bounds[node] is (6, WIDE) float32) as
vectors, takes t = plane·(1/d) − o·(1/d) per lane by multiply-adds, the largest entry e and least exit l, widens
them to e(1 − SLACK_LANES) − widen and l(1 + SLACK_LANES) + LEAVE_WIDENING·widen and compares: one bit per slot the
ray may enter within [lo, best] (lo ≥ 0), and each slot's widened entry written out. LLVM's loop vectoriser does
not turn a loop over a node's slots into this (its stores and bit packing keep it scalar), so the step is written
as vector IR, which Numba inlines where it is called. docs/design.md proves the widening: with origin, 1/d and
planes within ELIGIBLE, no product overflows and a box the ray enters in exact arithmetic is never reported missed.
"""

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.core.errors import TypingError
from numba.extending import intrinsic

from ..float_keys import up32
from .build import WIDE

SLACK_LANES = 2.0**-21  # relative widening of t: the roundings of 1/d and of the plane's t (4·2⁻²⁴) and its own
OFFSET_ERROR = 2.0**-23  # absolute error of a plane's t from o·(1/d)'s rounding, times |o·(1/d)|
TINY_LANES = 2.0**-120  # absolute widening: what an underflowed product can lose
LEAVE_WIDENING = 3.0  # the exit is widened by this many times the absolute widening (docs/design.md)
ELIGIBLE = 2.0**-64, 2.0**64, 2.0**62  # |1/d| per axis within the first two, |o| and every plane at most the third

_LANES = ir.VectorType(ir.FloatType(), WIDE)
_INDEX = ir.IntType(64)


@intrinsic
def entered_lanes(typingctx, bounds, node, near, inverse_d, offset, lo, best, widen, entries):
    """(mask, with bit s for each slot s of ``node`` the ray may enter within [lo, best] (lo ≥ 0); entries[s] a
    lower bound of its entry t there, for every slot): near the rows of the planes it enters by per axis (0 or 3, 1
    or 4, 2 or 5), inverse_d and offset its float32 1/d and o·(1/d) per axis, widen the absolute widening. Empty
    slots' bits are not masked off."""
    for name, array, ndim in (("bounds", bounds, 3), ("entries", entries, 1)):
        if not (isinstance(array, types.Array) and array.dtype == types.float32 and array.ndim == ndim
                and array.layout == "C"):
            raise TypingError(f"entered_lanes: {name} must be a C-contiguous float32 array of {ndim} dimensions, "
                              f"got {array}")
    signature = types.int64(bounds, node, near, inverse_d, offset, lo, best, widen, entries)

    def codegen(context, builder, signature_, args):
        types_ = signature_.args
        planes = context.make_array(types_[0])(context, builder, args[0]).data
        out = context.make_array(types_[8])(context, builder, args[8]).data
        node_ = context.cast(builder, args[1], types_[1], types.int64)
        rows = [context.cast(builder, v, t, types.int64)
                for v, t in zip(cgutils.unpack_tuple(builder, args[2]), types_[2])]

        def splat(value, type_):
            value = context.cast(builder, value, type_, types.float32)
            vector = builder.insert_element(ir.Constant(_LANES, ir.Undefined), value, ir.Constant(ir.IntType(32), 0))
            return builder.shuffle_vector(vector, ir.Constant(_LANES, ir.Undefined),
                                          ir.Constant(ir.VectorType(ir.IntType(32), WIDE), [0] * WIDE))

        inv = [splat(v, t) for v, t in zip(cgutils.unpack_tuple(builder, args[3]), types_[3])]
        off = [builder.fneg(splat(v, t)) for v, t in zip(cgutils.unpack_tuple(builder, args[4]), types_[4])]
        fmuladd = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_LANES, [_LANES] * 3),
                                                 f"llvm.fmuladd.v{WIDE}f32")
        first = builder.mul(node_, ir.Constant(_INDEX, 6 * WIDE))

        def plane_t(row, axis):
            at = builder.gep(planes, [builder.add(first, builder.mul(row, ir.Constant(_INDEX, WIDE)))])
            plane = builder.load(builder.bitcast(at, _LANES.as_pointer()), align=4)
            return builder.call(fmuladd, [plane, inv[axis], off[axis]])

        def pick(comparison, x, y):
            return builder.select(builder.fcmp_ordered(comparison, x, y), x, y)

        def constant(x):
            return ir.Constant(_LANES, [x] * WIDE)

        absolute = splat(args[7], types_[7])
        enter = pick(">", pick(">", plane_t(rows[0], 0), plane_t(rows[1], 1)), plane_t(rows[2], 2))
        leave = pick("<", pick("<", *(plane_t(builder.sub(ir.Constant(_INDEX, 2 * axis + 3), rows[axis]), axis)
                                      for axis in (0, 1))), plane_t(builder.sub(ir.Constant(_INDEX, 7), rows[2]), 2))
        enter = builder.call(fmuladd, [enter, constant(1.0 - SLACK_LANES), builder.fneg(absolute)])
        leave = builder.call(fmuladd, [leave, constant(1.0 + SLACK_LANES),
                                       builder.fmul(absolute, constant(LEAVE_WIDENING))])
        enter = pick(">", enter, splat(args[5], types_[5]))
        leave = pick("<", leave, splat(args[6], types_[6]))
        builder.store(enter, builder.bitcast(out, _LANES.as_pointer()), align=4)
        inside = builder.bitcast(builder.fcmp_ordered("<=", enter, leave), ir.IntType(WIDE))
        return builder.zext(inside, _INDEX)

    return signature, codegen


@numba.njit(inline="always")
def takes_lanes(single, inverse_single):
    """Whether a ray's float32 origin and 1/d are within ELIGIBLE (the tree's planes must be too)."""
    fits = True
    for k in range(3):
        fits &= (ELIGIBLE[0] <= abs(inverse_single[k]) <= ELIGIBLE[1]) & (abs(single[k]) <= ELIGIBLE[2])
    return fits


@numba.njit(inline="always")
def lane_widening(origin, single, inverse_single, offset):
    """The absolute widening ``entered_lanes`` takes for a ray from ``origin`` (float64), given its float32 origin,
    1/d and o·(1/d) per axis: the largest over axes of what the origin's rounding to float32 and o·(1/d)'s rounding
    move a plane's t by, plus TINY_LANES, rounded up to float32."""
    moved = 0.0
    for k in range(3):
        moved = max(moved, abs(origin[k] - np.float64(single[k])) * abs(np.float64(inverse_single[k]))
                    + OFFSET_ERROR * abs(np.float64(offset[k])))
    return up32((moved + TINY_LANES) * (1.0 + 2.0**-20))
