"""The sheet's notation as SymPy objects: bold vectors, ⟨u, v⟩, ‖v‖ and u × v, which expand on doit()."""

import sympy as sp

from .printer import latex, text

__all__ = ["Cross", "Inner", "Norm", "Reason", "components", "latex", "say", "sheet_product", "sheet_quotient",
           "sheet_sum", "text", "vector"]


def vector(name):
    """A 3-vector symbol, printed bold as on the sheet, e.g. ``vector("d")``."""
    return sp.MatrixSymbol(name, 3, 1)


def components(prefix):
    """The real component symbols ``prefix1, prefix2, prefix3`` as a column Matrix."""
    return sp.Matrix(sp.symbols(f"{prefix}1:4", real=True))


def _explicit(value):
    """The entries of a vector expression once every vector name in it is bound to components."""
    if isinstance(value, sp.MatrixExpr) and not value.atoms(sp.MatrixSymbol):
        return value.as_explicit()
    return value


class Inner(sp.Function):
    """⟨u, v⟩, the inner product; stays unevaluated until doit() turns it into a sum of products."""

    nargs = 2
    is_commutative = True

    def doit(self, **hints):
        u, v = (_explicit(arg.doit(**hints)) for arg in self.args)
        if isinstance(u, sp.MatrixBase) and isinstance(v, sp.MatrixBase):
            if u.shape != v.shape:
                raise ValueError(f"Inner: shapes {u.shape} and {v.shape} differ")
            return sum((ui * vi for ui, vi in zip(u, v)), sp.S.Zero)
        return self.func(u, v)


class Norm(sp.Function):
    """‖v‖ = √⟨v, v⟩, the Euclidean norm, printed with double bars."""

    nargs = 1
    is_commutative = True
    is_nonnegative = True

    def doit(self, **hints):
        v = self.args[0].doit(**hints)
        inner = Inner(v, v).doit(**hints)
        return sp.sqrt(inner) if not isinstance(inner, Inner) else self.func(v)


class Cross(sp.Function):
    """u × v, the cross product of two 3-vectors, unevaluated until doit()."""

    nargs = 2

    def doit(self, **hints):
        u, v = (_explicit(arg.doit(**hints)) for arg in self.args)
        if isinstance(u, sp.MatrixBase) and isinstance(v, sp.MatrixBase):
            return sp.ImmutableMatrix(u.cross(v))
        return self.func(u, v)


def sheet_sum(*terms):
    """A sum kept exactly as the sheet writes it (order and all), e.g. 2 + 1 + 0 or p − c."""
    if any(isinstance(term, sp.MatrixExpr) for term in terms):
        return sp.MatAdd(*terms, evaluate=False)
    return sp.Add(*terms, evaluate=False)


def sheet_quotient(numerator, denominator):
    """A fraction kept as the sheet writes it, e.g. (1 + √2) / 3 rather than 1/3 + √2/3."""
    return sp.Mul(numerator, sp.Pow(denominator, -1, evaluate=False), evaluate=False)


def sheet_product(*factors):
    """A product kept as the sheet writes it, e.g. √2 · √2."""
    return sp.Mul(*factors, evaluate=False)


class Reason(str):
    """A step's reason: prose whose formulas were printed by ``text``, kept in ``formulas`` to be read back."""

    formulas = ()


def say(template, *formulas):
    """A Reason from a template with one ``{}`` per formula, each printed by ``text``, e.g.
    ``say("with ‖x‖ = {}", sp.sqrt(3))`` → 'with ‖x‖ = √3'."""
    reason = Reason(template.format(*(text(f) for f in formulas)))
    reason.formulas = tuple(formulas)
    return reason
