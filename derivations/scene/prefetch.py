"""``prefetch_row(F, j)`` and ``prefetch_span(a, first, stop)``: ask the CPU to bring row j of a 2-D array, or
a[first:stop] of a 1-D one, into its caches without waiting for it (LLVM's llvm.prefetch: a hint, no effect on
the results). For a table read at random, or the next block of rays read a block at a time: the load that later
uses it finds it near instead of stalling on it."""

import numba
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

LINE = 64  # bytes of a cache line


def _prefetch_codegen(context, builder, signature, args):
    """llvm.prefetch of the address of args[0][args[1:]], for reading, to be kept in every cache level."""
    array_type = signature.args[0]
    array = context.make_array(array_type)(context, builder, args[0])
    indices = [context.cast(builder, value, kind, types.intp) for value, kind in zip(args[1:], signature.args[1:])]
    address = builder.bitcast(cgutils.get_item_pointer(context, builder, array_type, array, indices),
                              ir.IntType(8).as_pointer())
    int32 = ir.IntType(32)
    function = cgutils.get_or_insert_function(
        builder.module, ir.FunctionType(ir.VoidType(), [address.type, int32, int32, int32]), "llvm.prefetch.p0i8")
    builder.call(function, [address, int32(0), int32(3), int32(1)])  # read, keep in all levels, data
    return context.get_dummy_value()


@intrinsic
def prefetch(typingctx, table, i, k):
    """The cache line holding table[i, k] (a 2-D array), for reading, to be kept in every cache level."""
    if not (isinstance(table, types.Array) and table.ndim == 2 and isinstance(i, types.Integer)
            and isinstance(k, types.Integer)):
        return None
    return types.none(table, i, k), _prefetch_codegen


@intrinsic
def prefetch_item(typingctx, array, i):
    """The cache line holding array[i] (a 1-D array), for reading, to be kept in every cache level."""
    if not (isinstance(array, types.Array) and array.ndim == 1 and isinstance(i, types.Integer)):
        return None
    return types.none(array, i), _prefetch_codegen


@numba.njit(inline="always")
def prefetch_row(table, i):
    """Every cache line of table[i] for a row of at most two lines' length (128 bytes): its first, middle and last
    elements' lines cover it wherever it starts."""
    last = table.shape[1] - 1
    prefetch(table, i, 0)
    prefetch(table, i, last // 2)
    prefetch(table, i, last)


@numba.njit(inline="always")
def prefetch_span(array, first, stop):
    """Every cache line of array[first:stop] (a 1-D array; first < stop ≤ its length): one item a line apart from
    ``first``, and the last."""
    step = max(1, LINE // array.itemsize)
    for i in range(first, stop, step):
        prefetch_item(array, i)
    prefetch_item(array, stop - 1)
