"""The error-free transformations of eft.py as Numba intrinsics: each call is a few LLVM instructions emitted in
place, so the generated loops vectorise through them and compiling a program costs no inlining of Numba IR;
TwoProduct by a hardware FMA."""

from numba import types
from numba.extending import intrinsic


def _floats(x, y):
    """The float type of a pair of arguments (the wider of two floats), or None where one is not a float."""
    if isinstance(x, types.Float) and isinstance(y, types.Float):
        return x if x.bitwidth >= y.bitwidth else y
    return None


def _pair(transform):
    """An intrinsic (a, b) -> (hi, lo) whose LLVM IR ``transform(builder, a, b)`` emits, both floats of one type."""

    def typer(typingctx, a, b):
        kind = _floats(a, b)
        if kind is None:
            return None

        def codegen(context, builder, signature, args):
            x, y = (context.cast(builder, v, t, kind) for v, t in zip(args, signature.args))
            return context.make_tuple(builder, signature.return_type, transform(builder, x, y))

        return types.UniTuple(kind, 2)(a, b), codegen

    typer.__name__ = transform.__name__
    typer.__doc__ = transform.__doc__
    return intrinsic(typer)


@intrinsic
def fma(typingctx, x, y, z):
    """x·y + z with one rounding (LLVM's fma), for TwoProduct."""
    if isinstance(x, types.Float) and x == y == z:
        return x(x, y, z), lambda context, builder, sig, args: builder.fma(*args)
    return None


@_pair
def two_sum(builder, a, b):
    """Knuth's TwoSum: s = fl(a + b) and the exact error a + b − s."""
    s = builder.fadd(a, b)
    bb = builder.fsub(s, a)
    return s, builder.fadd(builder.fsub(a, builder.fsub(s, bb)), builder.fsub(b, bb))


@_pair
def fast_two_sum(builder, a, b):
    """Dekker's FastTwoSum (|a| ≥ |b| or a = 0): s = fl(a + b) and the exact error."""
    s = builder.fadd(a, b)
    return s, builder.fsub(b, builder.fsub(s, a))


@_pair
def two_prod(builder, a, b):
    """TwoProduct by FMA: p = fl(a·b) and the exact error a·b − p."""
    p = builder.fmul(a, b)
    return p, builder.fma(a, b, builder.fneg(p))
