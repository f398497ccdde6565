"""SymPy objects from a parse tree (never from text), with hints on where the answer is not in simplest form."""

from dataclasses import dataclass, field
from fractions import Fraction
from math import gcd

import sympy as sp

from .interpret import unparse

FUNCTIONS = {
    "sqrt": sp.sqrt, "cbrt": sp.cbrt, "root": sp.root, "abs": sp.Abs, "exp": sp.exp, "log": sp.log, "ln": sp.log,
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "sec": sp.sec, "csc": sp.csc, "cot": sp.cot,
    "asin": sp.asin, "acos": sp.acos, "atan": sp.atan, "arcsin": sp.asin, "arccos": sp.acos, "arctan": sp.atan,
}
VECTOR_ALGEBRA = ("dot", "norm", "cross")
CONSTANTS = {"pi": sp.pi, "e": sp.E}
DECIMAL_DIGITS = 30


class BuildError(ValueError):
    """The tree is well formed but means nothing, e.g. a vector plus a number."""


@dataclass(frozen=True)
class Equation:
    """lhs = rhs as the student wrote it (SymPy's Eq would evaluate it to True or False)."""

    lhs: object
    rhs: object


@dataclass
class Built:
    """The answer as SymPy; hints where it is not in simplest form; whether a root was divided by."""

    value: object
    hints: list = field(default_factory=list)
    radical_denominator: bool = False


def build(tree, symbols):
    """The SymPy value of a tree; ``symbols`` maps each name to its Symbol."""
    builder = _Builder(symbols)
    value = builder.visit(tree)
    return Built(value, _hints(tree, builder.values), builder.radical_denominator)


def is_matrix(value):
    return isinstance(value, sp.MatrixBase)


def _shape(value):
    return "×".join(map(str, value.shape)) if is_matrix(value) else "a number"


class _Builder:
    """One visit per node, bottom up; checks that shapes fit and notes reducible sub-expressions."""

    def __init__(self, symbols):
        self.symbols = symbols
        self.values = {}
        self.radical_denominator = False

    def visit(self, node):
        value = self.value(node)
        self.values[id(node)] = value
        return value

    def value(self, node):
        kind = node[0]
        if kind == "int":
            return sp.Integer(node[1])
        if kind == "dec":
            exact = Fraction(node[1])
            return sp.Float(sp.Rational(exact.numerator, exact.denominator), DECIMAL_DIGITS)
        if kind == "const":
            return CONSTANTS[node[1]]
        if kind == "name":
            return self.symbols[node[1]]
        if kind == "vec":
            entries = [self.scalar(self.visit(e), "a vector entry") for e in node[1]]
            return sp.ImmutableMatrix(entries)
        if kind == "mat":
            rows = [[self.scalar(self.visit(e), "a matrix entry") for e in row] for row in node[1]]
            return sp.ImmutableMatrix(rows)
        if kind == "eq":
            return Equation(self.visit(node[1]), self.visit(node[2]))
        if kind == "T":
            return self.transpose(self.visit(node[1]))
        if kind == "neg":
            return -self.visit(node[1])
        if kind == "call" and node[1] in VECTOR_ALGEBRA:
            return getattr(self, node[1])(*(self.visit(a) for a in node[2]))
        if kind == "call":
            args = [self.scalar(self.visit(a), f"the argument of {node[1]}") for a in node[2]]
            return FUNCTIONS[node[1]](*args)
        left, right = self.visit(node[1]), self.visit(node[2])
        return getattr(self, kind)(left, right)

    @staticmethod
    def scalar(value, what):
        if is_matrix(value) or isinstance(value, Equation):
            raise BuildError(f"{what} must be a number or expression, not {_shape(value)}")
        return value

    @staticmethod
    def transpose(value):
        """Vectors are columns: ^T turns a row into a column and leaves a column as the sheet's [a b c]ᵀ."""
        if not is_matrix(value):
            raise BuildError("^T applies to a vector or matrix, not to a number")
        return value if value.shape[1] == 1 else value.T

    @staticmethod
    def dot(u, v):
        """⟨u, v⟩ of two vectors of one shape."""
        if not (is_matrix(u) and is_matrix(v) and u.shape == v.shape and 1 in u.shape):
            raise BuildError(f"⟨u, v⟩ needs two vectors of one length, got {_shape(u)} and {_shape(v)}")
        return sum((a * b for a, b in zip(u, v)), sp.S.Zero)

    def norm(self, u):
        """‖u‖ = √⟨u, u⟩ of a vector; of a number, its absolute value."""
        if isinstance(u, Equation):
            raise BuildError("‖…‖ holds a vector or a number, not an equation")
        return sp.sqrt(self.dot(u, u)) if is_matrix(u) else sp.Abs(u)

    def cross(self, u, v):
        """u × v of two 3-vectors; between numbers, × is the product."""
        if not (is_matrix(u) or is_matrix(v)):
            return self.mul(u, v)
        if not (is_matrix(u) and is_matrix(v) and u.shape == v.shape == (3, 1)):
            raise BuildError(f"u × v needs two 3-vectors, got {_shape(u)} and {_shape(v)}")
        return sp.ImmutableMatrix(u.cross(v))

    def add(self, a, b):
        if is_matrix(a) != is_matrix(b) or (is_matrix(a) and a.shape != b.shape):
            raise BuildError(f"cannot add {_shape(a)} and {_shape(b)}")
        return a + b

    def sub(self, a, b):
        return self.add(a, -b)

    def mul(self, a, b):
        if is_matrix(a) and is_matrix(b):
            if a.shape[1] != b.shape[0]:
                products = "; ⟨u, v⟩ is the inner product, u × v the cross product" if a.shape == b.shape else ""
                raise BuildError(f"cannot multiply {_shape(a)} by {_shape(b)}{products}")
            return sp.ImmutableMatrix(a * b)
        return a * b

    def div(self, a, b):
        if is_matrix(b):
            raise BuildError("cannot divide by a vector or matrix")
        if _has_radical(b):
            self.radical_denominator = True
        return a / b

    def pow(self, a, b):
        if is_matrix(a) or is_matrix(b):
            raise BuildError("powers of vectors and matrices are not part of the answer language")
        if b.is_Rational and b.is_negative and (not b.is_Integer or _has_radical(a)):
            self.radical_denominator = True
        return a**b


def _hints(tree, values, most=3):
    """Where the answer is not in simplest form, outermost first: pending arithmetic, like terms, reducible roots."""
    hints, stack = [], [tree]
    while stack and len(hints) < most:
        node = stack.pop()
        value = values.get(id(node))
        if node[0] == "div" and _common_factor(values[id(node[1])], values[id(node[2])]) > 1:
            hints.append(f"{unparse(node)} can be reduced")
            continue
        if value is None or is_matrix(value) or isinstance(value, Equation):
            stack.extend(reversed(_children(node)))
            continue
        pending = node[0] in ("add", "sub", "mul", "div", "pow", "neg", "call")
        if pending and value.is_Rational and not _is_literal(node):
            hints.append(f"{unparse(node)} is just {sp.sstr(value)}")
            continue
        if node[0] == "call" and node[1] in ("sqrt", "cbrt", "root") and values[id(node[2][0])].is_Rational:
            if not (value.is_Pow and value.base == values[id(node[2][0])]):
                hints.append(f"{unparse(node)} simplifies to {sp.sstr(value)}")
                continue
        if node[0] in ("add", "sub"):
            written = [t for t in _terms(node) if not values[id(t)].is_Number]
            kept = [t for t in sp.Add.make_args(value) if not t.is_Number]
            if len(written) > len(kept):
                hints.append(f"like terms can be collected in {unparse(node)}")
                continue
        stack.extend(reversed(_children(node)))
    return hints


def _common_factor(numerator, denominator):
    """The integer content shared by a numerator (every entry of a vector) and a denominator, e.g. 2 in (2 + 2√2)/6."""
    if is_matrix(denominator):
        return 1
    parts = [e for e in numerator if e != 0] if is_matrix(numerator) else [numerator]
    contents = [part.as_content_primitive()[0] for part in parts + [denominator]]
    if not all(c.is_Rational and c != 0 for c in contents):
        return 1
    return gcd(*(int(c.p) for c in contents))


def _children(node):
    if node[0] in ("call", "vec", "mat"):
        items = node[2] if node[0] == "call" else node[1]
        return [n for item in items for n in (item if isinstance(item, list) else [item])]
    return [part for part in node[1:] if isinstance(part, tuple)]


def _is_radical(value):
    return value.is_Pow and value.exp.is_Rational and not value.exp.is_Integer


def _has_radical(value):
    return any(_is_radical(p) for p in value.atoms(sp.Pow))


def _is_literal(node):
    """An integer, or a fraction p/q in lowest terms (with its sign): already a single number."""
    if node[0] == "neg":
        return _is_literal(node[1])
    if node[0] == "int":
        return True
    if node[0] == "div" and node[2][0] == "int":
        top = node[1][1] if node[1][0] == "neg" else node[1]  # -p/q reads as (-p)/q
        if top[0] == "int":
            p, q = top[1], node[2][1]
            return q > 1 and gcd(p, q) == 1
    return False


def _terms(node):
    """The terms of a sum as written, through + − and unary minus (iterative: sums can be long)."""
    terms, stack = [], [node]
    while stack:
        part = stack.pop()
        if part[0] in ("add", "sub"):
            stack.extend((part[2], part[1]))
        elif part[0] == "neg" and part[1][0] in ("add", "sub"):
            stack.append(part[1])
        else:
            terms.append(part)
    return terms
