"""``prefer_512()``: called first in a Numba function, it asks LLVM to vectorise that function's loops with 512-bit
registers where the CPU has them. LLVM's default on AVX-512 CPUs is 256 bits, so a float64 loop got 4 lanes,
not 8; no effect on a CPU without AVX-512, and none on the results (the same operations, more lanes)."""

from numba import types
from numba.extending import intrinsic

ATTRIBUTE = '"prefer-vector-width"="512"'  # LLVM's per-function form of clang's -mprefer-vector-width=512


@intrinsic
def prefer_512(typingctx):
    """Marks the LLVM function being compiled; llvmlite knows no string attributes, so the set takes it as is."""

    def codegen(context, builder, signature, args):
        set.add(builder.function.attributes, ATTRIBUTE)
        return context.get_dummy_value()

    return types.none(), codegen
