"""The slab tests of one ray against all WIDE boxes of a node in float32, the WIDE lanes in one register, as LLVM
IR.

``entered_lanes`` loads the node's six plane rows (bvh/build.py's layout: bounds[node] is (6, WIDE) float32) as
vectors, takes t = plane·(1/d) − o·(1/d) per lane by multiply-adds, the largest entry e and least exit l, widens
them to e(1 − SLACK_LANES) − widen and l(1 + SLACK_LANES) + LEAVE_WIDENING·widen and compares: one bit per slot the
ray may enter within [lo, best] (lo ≥ 0), and each slot's widened entry written out. LLVM's loop vectoriser does
not turn a loop over a node's slots into this (its stores and bit packing keep it scalar), so the step is written
as vector IR, which Numba inlines where they are called. docs/design.md proves the widening: with
origin, 1/d and planes within ELIGIBLE, no product overflows and a box the ray enters in exact arithmetic is never
reported missed.
"""

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.core.errors import TypingError
from numba.extending import intrinsic

from .build import WIDE

SLACK_LANES = 2.0**-21  # relative widening of t: the roundings of 1/d and of the plane's t (4·2⁻²⁴) and its own
OFFSET_ERROR = 2.0**-23  # absolute error of a plane's t from o·(1/d)'s rounding, times |o·(1/d)|
TINY_LANES = 2.0**-120  # absolute widening: what an underflowed product can lose
LEAVE_WIDENING = 3.0  # the exit is widened by this many times the absolute widening (docs/design.md)
ELIGIBLE = 2.0**-64, 2.0**64, 2.0**62  # |1/d| per axis within the first two, |o| and every plane at most the third

_LANES = ir.VectorType(ir.FloatType(), WIDE)
_INDEX = ir.IntType(64)


def checked(step, name, array, ndim, dtype=types.float32):
    """Raises a TypingError, naming the ``step`` and the argument, unless ``array`` is a C-contiguous array of
    ``dtype`` and ``ndim`` dimensions: what a step's IR reads through its data pointer."""
    if not (isinstance(array, types.Array) and array.dtype == dtype and array.ndim == ndim and array.layout == "C"):
        raise TypingError(f"{step}: {name} must be a C-contiguous {dtype} array of {ndim} dimensions, got {array}")


def _step(context, builder, types_, args, plane_t):
    """The node step's IR on a node's plane rows: args (bounds, node, near, ..., lo, best, widen, entries) as
    ``entered_lanes`` takes them, plane_t(plane vector, axis) a plane's t per lane; returns the mask and writes each
    slot's widened entry."""
    planes = context.make_array(types_[0])(context, builder, args[0]).data
    out = context.make_array(types_[-1])(context, builder, args[-1]).data
    node_ = context.cast(builder, args[1], types_[1], types.int64)
    rows = [context.cast(builder, v, t, types.int64) for v, t in zip(cgutils.unpack_tuple(builder, args[2]), types_[2])]
    first = builder.mul(node_, ir.Constant(_INDEX, 6 * WIDE))

    def plane(row):
        at = builder.gep(planes, [builder.add(first, builder.mul(row, ir.Constant(_INDEX, WIDE)))])
        return builder.load(builder.bitcast(at, _LANES.as_pointer()), align=4)

    lo, best, widen = (_splat(context, builder, v, t) for v, t in zip(args[-4:-1], types_[-4:-1]))
    far_rows = [builder.sub(ir.Constant(_INDEX, 2 * axis + 3), rows[axis]) for axis in range(3)]
    enter = pick(builder, ">", pick(builder, ">", plane_t(plane(rows[0]), 0), plane_t(plane(rows[1]), 1)),
                  plane_t(plane(rows[2]), 2))
    leave = pick(builder, "<", pick(builder, "<", plane_t(plane(far_rows[0]), 0), plane_t(plane(far_rows[1]), 1)),
                  plane_t(plane(far_rows[2]), 2))
    enter = builder.call(_fmuladd(builder), [enter, _constant(1.0 - SLACK_LANES), builder.fneg(widen)])
    leave = builder.call(_fmuladd(builder), [leave, _constant(1.0 + SLACK_LANES),
                                             builder.fmul(widen, _constant(LEAVE_WIDENING))])
    enter, leave = pick(builder, ">", enter, lo), pick(builder, "<", leave, best)
    builder.store(enter, builder.bitcast(out, _LANES.as_pointer()), align=4)
    inside = builder.bitcast(builder.fcmp_ordered("<=", enter, leave), ir.IntType(WIDE))
    return builder.zext(inside, _INDEX)


def _splat(context, builder, value, type_):
    """A float32 vector of WIDE copies of ``value``."""
    value = context.cast(builder, value, type_, types.float32)
    vector = builder.insert_element(ir.Constant(_LANES, ir.Undefined), value, ir.Constant(ir.IntType(32), 0))
    return builder.shuffle_vector(vector, ir.Constant(_LANES, ir.Undefined),
                                  ir.Constant(ir.VectorType(ir.IntType(32), WIDE), [0] * WIDE))


def _splats(context, builder, value, type_):
    """One ``_splat`` per element of the 3-tuple ``value``."""
    return [_splat(context, builder, v, t) for v, t in zip(cgutils.unpack_tuple(builder, value), type_)]


def _fmuladd(builder):
    """llvm.fmuladd on float32 vectors: x·y + z, fused or not as the target lowers it (the same for every call)."""
    return cgutils.get_or_insert_function(builder.module, ir.FunctionType(_LANES, [_LANES] * 3),
                                          f"llvm.fmuladd.v{WIDE}f32")


def pick(builder, comparison, x, y):
    """x where ``x comparison y`` holds (ordered), else y: one select per lane."""
    return builder.select(builder.fcmp_ordered(comparison, x, y), x, y)


def _constant(x):
    """A float32 vector of WIDE copies of the constant x."""
    return ir.Constant(_LANES, [x] * WIDE)


@intrinsic
def entered_lanes(typingctx, bounds, node, near, inverse_d, offset, lo, best, widen, entries):
    """(mask, with bit s for each slot s of ``node`` the ray may enter within [lo, best] (lo ≥ 0); entries[s] a
    lower bound of its entry t there, for every slot): near the rows of the planes it enters by per axis (0 or 3, 1
    or 4, 2 or 5), inverse_d and offset its float32 1/d and o·(1/d) per axis, widen the absolute widening. Empty
    slots' bits are not masked off."""
    checked("slab lanes", "bounds", bounds, 3)
    checked("slab lanes", "entries", entries, 1)
    signature = types.int64(bounds, node, near, inverse_d, offset, lo, best, widen, entries)

    def codegen(context, builder, signature_, args):
        types_ = signature_.args
        inverse = _splats(context, builder, args[3], types_[3])
        offset_ = [builder.fneg(v) for v in _splats(context, builder, args[4], types_[4])]

        def plane_t(plane, axis):
            return builder.call(_fmuladd(builder), [plane, inverse[axis], offset_[axis]])

        return _step(context, builder, types_, args, plane_t)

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
    move a plane's t by, plus TINY_LANES, in float64, then rounded to float32 and times 1 + 2⁻¹⁹ there: that factor
    covers the roundings on the way, so the widening is at least (that largest + TINY_LANES)(1 + 2⁻²⁰)
    (docs/design.md)."""
    moved = 0.0
    for k in range(3):
        moved = max(moved, abs(origin[k] - np.float64(single[k])) * abs(np.float64(inverse_single[k]))
                    + OFFSET_ERROR * abs(np.float64(offset[k])))
    return np.float32(moved + TINY_LANES) * np.float32(1.0 + 2.0**-19)
