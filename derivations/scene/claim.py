"""``claim(counter)``: the next task from a parallel loop's shared counter, counter[0] before one is added to it,
as one atomic step (LLVM's atomicrmw add). Numba's threads split a loop's range evenly before they start, however
long each part takes; where each iteration claims tasks until none is left, the first iteration each thread runs
takes tasks for as long as any is left and the later ones find none, so every thread is busy to the end, and a
task's result, its own, is the same whichever thread takes it."""

from numba import types
from numba.extending import intrinsic


@intrinsic
def claim(typingctx, counter):
    """counter[0] (a 1-D int64 array) before adding 1 to it, atomically: each call from any thread gets a value
    no other call gets."""
    if not (isinstance(counter, types.Array) and counter.ndim == 1 and counter.dtype == types.int64):
        return None

    def codegen(context, builder, signature, args):
        array = context.make_array(signature.args[0])(context, builder, args[0])
        return builder.atomic_rmw("add", array.data, context.get_constant(types.int64, 1), "monotonic")

    return types.int64(counter), codegen
