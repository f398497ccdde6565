"""The slab tests of a packet of LANES rays with origins of their own against all WIDE boxes of a node, one ray per
SIMD lane, as LLVM IR: each ray's own ``entered_lanes`` step (slab_lanes.py), side by side.

``node_lanes`` reads the packet's float32 1/d, o·(1/d), widening and lo from a block's setup rows (ray_setup.py:
rows WALK_BLOCK apart, the packet's rays consecutive in each), and per slot takes each plane's t by the same
multiply-add as ``entered_lanes``; a ray's near plane per axis is the lesser of the two planes' t, which for a
finite 1/d of either sign is the one ``entered_lanes`` picks by that sign (a rounding is monotone), so the widened
entry, exit and bit of every lane are that ray's own, and docs/design.md's proof holds for each. ``lanes_within``
is the packet's test of a pushed node's entries against its rays' bounds.
"""

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from .build import WIDE
from .ray_setup import IX, IY, IZ, LO32, QX, QY, QZ, WIDEN
from .slab_lanes import LEAVE_WIDENING, SLACK_LANES, checked, pick

LANES = 16  # rays of a packet: one float32 AVX-512 register

_VECTOR = ir.VectorType(ir.FloatType(), LANES)
_INDEX = ir.IntType(64)


def _data(context, builder, type_, value):
    """The data pointer of an array argument."""
    return context.make_array(type_)(context, builder, value).data


def _vector_at(builder, pointer, index):
    """The LANES float32 values from pointer[index] on."""
    return builder.load(builder.bitcast(builder.gep(pointer, [index]), _VECTOR.as_pointer()), align=4)


def _splat(builder, value):
    """A vector of LANES copies of the float32 ``value``."""
    vector = builder.insert_element(ir.Constant(_VECTOR, ir.Undefined), value, ir.Constant(ir.IntType(32), 0))
    return builder.shuffle_vector(vector, ir.Constant(_VECTOR, ir.Undefined),
                                  ir.Constant(ir.VectorType(ir.IntType(32), LANES), [0] * LANES))


def _constant(x):
    """A vector of LANES copies of the constant x."""
    return ir.Constant(_VECTOR, [x] * LANES)


def _fmuladd(builder):
    """llvm.fmuladd on the lanes, as slab_lanes takes it."""
    return cgutils.get_or_insert_function(builder.module, ir.FunctionType(_VECTOR, [_VECTOR] * 3),
                                          f"llvm.fmuladd.v{LANES}f32")


def _lane_bits(builder, condition):
    """The LANES-bit mask of a vector condition, as an int64."""
    return builder.zext(builder.bitcast(condition, ir.IntType(LANES)), _INDEX)


def _least(builder, vector):
    """The least of a vector's lanes (none NaN), by halving: a min of each half with the other, log2(LANES) times."""
    width = LANES
    while width > 1:
        width //= 2
        upper_half = builder.shuffle_vector(vector, ir.Constant(_VECTOR, ir.Undefined), ir.Constant(
            ir.VectorType(ir.IntType(32), LANES), [width + k if k < width else k for k in range(LANES)]))
        vector = pick(builder, "<", vector, upper_half)
    return builder.extract_element(vector, ir.Constant(ir.IntType(32), 0))


@intrinsic
def node_lanes(typingctx, bounds, node, single, at, limit, active, filled, masks, entries):
    """Bit s set for each slot s of ``node`` that a ray of the packet with bit k of ``active`` may enter within
    its [lo, best]: masks[s] the bits k of those rays and entries[s, k] ray k's widened entry (+inf for the
    others). The packet's rays are at ``at`` of the setup rows ``single`` (ray_setup.py's float32 rows); limit[k]
    is ray k's best t rounded up to float32. ``filled``: the node's slots (Tree.slots): a pair of slots from which
    on it fills none is skipped, its masks and entries left as they were, its bits 0; an empty slot of a pair tested
    is not masked off."""
    checked("packet lanes", "bounds", bounds, 3)
    checked("packet lanes", "single", single, 1)
    checked("packet lanes", "limit", limit, 1)
    checked("packet lanes", "masks", masks, 1, types.int64)
    checked("packet lanes", "entries", entries, 2)
    signature = types.int64(bounds, node, single, at, limit, active, filled, masks, entries)

    def codegen(context, builder, signature_, args):
        types_ = signature_.args
        planes = _data(context, builder, types_[0], args[0])
        rows = _data(context, builder, types_[2], args[2])
        node_ = context.cast(builder, args[1], types_[1], types.int64)
        at_ = context.cast(builder, args[3], types_[3], types.int64)
        active_ = context.cast(builder, args[5], types_[5], types.int64)
        filled_ = context.cast(builder, args[6], types_[6], types.int64)
        masks_, entries_ = (_data(context, builder, types_[k], args[k]) for k in (7, 8))

        def row(start):
            return _vector_at(builder, rows, builder.add(at_, ir.Constant(_INDEX, start)))

        inverse = [row(start) for start in (IX, IY, IZ)]
        minus_offset = [builder.fneg(row(start)) for start in (QX, QY, QZ)]
        widen, lo = row(WIDEN), row(LO32)
        best = _vector_at(builder, _data(context, builder, types_[4], args[4]), ir.Constant(_INDEX, 0))
        leave_widen = builder.fmul(widen, _constant(LEAVE_WIDENING))
        minus_widen = builder.fneg(widen)
        lanes_on = builder.bitcast(builder.trunc(active_, ir.IntType(LANES)), ir.VectorType(ir.IntType(1), LANES))
        first = builder.mul(node_, ir.Constant(_INDEX, 6 * WIDE))
        fmuladd = _fmuladd(builder)
        entered = cgutils.alloca_once_value(builder, ir.Constant(_INDEX, 0))
        done = builder.append_basic_block("slots_done")
        for s in range(WIDE):
            if s and s % 2 == 0:  # the next pair only where the node fills a slot from it on
                pair = builder.append_basic_block(f"slots_{s}")
                later = builder.lshr(filled_, ir.Constant(_INDEX, s))
                builder.cbranch(builder.icmp_unsigned("!=", later, ir.Constant(_INDEX, 0)), pair, done)
                builder.position_at_end(pair)
            near, far = [], []
            for axis in range(3):
                t = [builder.call(fmuladd, [_splat(builder, builder.load(builder.gep(planes, [builder.add(
                        first, ir.Constant(_INDEX, (axis + 3 * side) * WIDE + s))]))), inverse[axis],
                        minus_offset[axis]]) for side in (0, 1)]
                near.append(pick(builder, "<", t[0], t[1]))
                far.append(pick(builder, ">", t[0], t[1]))
            enter = pick(builder, ">", pick(builder, ">", near[0], near[1]), near[2])
            leave = pick(builder, "<", pick(builder, "<", far[0], far[1]), far[2])
            enter = builder.call(fmuladd, [enter, _constant(1.0 - SLACK_LANES), minus_widen])
            leave = builder.call(fmuladd, [leave, _constant(1.0 + SLACK_LANES), leave_widen])
            enter, leave = pick(builder, ">", enter, lo), pick(builder, "<", leave, best)
            inside = builder.and_(builder.fcmp_ordered("<=", enter, leave), lanes_on)
            out = builder.select(inside, enter, _constant(float("inf")))
            at_slot = builder.gep(entries_, [ir.Constant(_INDEX, s * LANES)])
            builder.store(out, builder.bitcast(at_slot, _VECTOR.as_pointer()), align=4)
            bits = _lane_bits(builder, inside)
            builder.store(bits, builder.gep(masks_, [ir.Constant(_INDEX, s)]))
            some = builder.zext(builder.icmp_unsigned("!=", bits, ir.Constant(_INDEX, 0)), _INDEX)
            builder.store(builder.or_(builder.load(entered), builder.shl(some, ir.Constant(_INDEX, s))), entered)
        builder.branch(done)
        builder.position_at_end(done)
        return builder.load(entered)

    return signature, codegen


@intrinsic
def lanes_within(typingctx, entries, row, limit):
    """The bits k where entries[row, k] ≤ limit[k]: the rays of a packet that may still enter a pushed node."""
    checked("packet lanes", "entries", entries, 2)
    checked("packet lanes", "limit", limit, 1)
    signature = types.int64(entries, row, limit)

    def codegen(context, builder, signature_, args):
        types_ = signature_.args
        row_ = builder.mul(context.cast(builder, args[1], types_[1], types.int64), ir.Constant(_INDEX, LANES))
        entry = _vector_at(builder, _data(context, builder, types_[0], args[0]), row_)
        best = _vector_at(builder, _data(context, builder, types_[2], args[2]), ir.Constant(_INDEX, 0))
        return _lane_bits(builder, builder.fcmp_ordered("<=", entry, best))

    return signature, codegen


@intrinsic
def least_entry(typingctx, entries, row):
    """The least of entries[row]: the nearest entry of a packet's rays into a slot (+inf where none enters)."""
    checked("packet lanes", "entries", entries, 2)
    signature = types.float32(entries, row)

    def codegen(context, builder, signature_, args):
        types_ = signature_.args
        row_ = builder.mul(context.cast(builder, args[1], types_[1], types.int64), ir.Constant(_INDEX, LANES))
        return _least(builder, _vector_at(builder, _data(context, builder, types_[0], args[0]), row_))

    return signature, codegen


@intrinsic
def copy_lanes(typingctx, source, row, target, target_row):
    """target[target_row] = source[row]: one packet's LANES float32 entries."""
    checked("packet lanes", "source", source, 2)
    checked("packet lanes", "target", target, 2)
    signature = types.none(source, row, target, target_row)

    def codegen(context, builder, signature_, args):
        types_ = signature_.args
        at = [builder.mul(context.cast(builder, args[k], types_[k], types.int64), ir.Constant(_INDEX, LANES))
              for k in (1, 3)]
        value = _vector_at(builder, _data(context, builder, types_[0], args[0]), at[0])
        pointer = builder.gep(_data(context, builder, types_[2], args[2]), [at[1]])
        builder.store(value, builder.bitcast(pointer, _VECTOR.as_pointer()), align=4)
        return context.get_dummy_value()

    return signature, codegen


@intrinsic
def lane_count(typingctx, bits):
    """How many bits of the int64 ``bits`` are set."""
    signature = types.int64(bits)

    def codegen(context, builder, signature_, args):
        return builder.ctpop(context.cast(builder, args[0], signature_.args[0], types.int64))

    return signature, codegen
