"""Read a printed expression back with the package's own answer parser, to check that it says what it should.

The sheet's notation that answers do not use (⟨u, v⟩, ‖v‖, u × v, determinants, vector names, subscripted
names) is first replaced by fresh capital letters, each one atom to the parser; an atom's own arguments are
checked on their own. What is left, the brackets, signs, fractions, powers, roots and vectors, is what a
reader can misread. Letters the printer juxtaposes are read one by one (as ``d₁c₁²`` is), not as one name.
"""

import re

import sympy as sp

from derivations.answers.build import build, is_matrix
from derivations.answers.latex import parse_latex
from derivations.answers.limits import Limits
from derivations.answers.parse import Vocabulary, parse
from derivations.proof.deciders import decide_equal
from derivations.proof.notation import Cross, Inner, Norm
from derivations.proof.printer import latex, text

LETTERS = "ABCDFGHJKLMNPQRSUVWXYZ"  # no E, I, O, T: nothing a parser might take for a constant or ᵀ
SIDE_BY_SIDE = re.compile(r"(?<=[A-Z])(?=[A-Z])")
OPAQUE = (Inner, Norm, Cross, sp.Determinant, sp.MatrixSymbol, sp.Symbol)
ROOMY = Limits(length=20000, depth=200, nodes=20000, exponent=10000, root=10000, degree=10000, terms=100000,
               bits=200000, seconds=30)


class Atoms:
    """The letters that stand for the sheet's notation in one expression, and the arguments still to check."""

    def __init__(self):
        self.letters, self.inside = {}, []

    def letter(self, expr):
        if expr not in self.letters:
            if len(self.letters) == len(LETTERS):
                raise ValueError(f"more than {len(LETTERS)} atoms in one expression")
            self.letters[expr] = sp.Symbol(LETTERS[len(self.letters)])
            if not isinstance(expr, (sp.MatrixSymbol, sp.Symbol)):
                self.inside += [a for a in expr.args if isinstance(a, (sp.Expr, sp.MatrixBase))
                                and not isinstance(a, (sp.MatrixSymbol, sp.Symbol, sp.Integer))]
        return self.letters[expr]


def opaque(expr, atoms):
    """``expr`` with every atom of the sheet's notation replaced by a letter; the rest kept as written."""
    if isinstance(expr, OPAQUE):
        return atoms.letter(expr)
    if isinstance(expr, sp.MatrixBase):
        return sp.ImmutableMatrix(expr.rows, expr.cols, [opaque(e, atoms) for e in expr])
    if isinstance(expr, (sp.MatMul, sp.MatAdd)) and expr.atoms(sp.MatrixSymbol):
        scalar = sp.Mul if isinstance(expr, sp.MatMul) else sp.Add
        return scalar(*(opaque(a, atoms) for a in expr.args), evaluate=False)
    if isinstance(expr, sp.MatrixExpr) and expr.atoms(sp.MatrixSymbol):
        return atoms.letter(expr)
    if not expr.args or expr.is_Atom:
        return expr
    return expr.func(*(opaque(a, atoms) for a in expr.args), evaluate=False)


def _same(value, expected):
    """Decided: the parsed value equals the expression printed (expansion, the proof's deciders, simplify)."""
    if is_matrix(expected) or is_matrix(value):
        return (is_matrix(expected) and is_matrix(value) and value.shape == expected.shape
                and all(_same(a, b) for a, b in zip(value, expected)))
    if sp.expand(value - expected) == 0 or decide_equal(value, expected).verified:
        return True
    return sp.simplify(value - expected) == 0  # a radical identity in the symbols, by exact rewriting


def misread(expr):
    """The printed forms of ``expr`` (and of its atoms' arguments) that read back as something else: [(form, text)]."""
    atoms = Atoms()
    todo, wrong = [expr], []
    while todo:
        shown = opaque(sp.sympify(todo.pop()), atoms)
        todo += atoms.inside
        atoms.inside = []
        symbols = {str(s): s for s in shown.free_symbols}
        vocabulary = Vocabulary(frozenset(symbols), vectors=is_matrix(shown))
        expected = shown.doit()
        if isinstance(expected, sp.MatrixExpr):
            expected = expected.as_explicit()
        for form, printed, reader in (("text", text(shown), parse), ("latex", latex(shown), parse_latex)):
            try:
                value = build(reader(SIDE_BY_SIDE.sub(" ", printed), vocabulary, ROOMY).tree, symbols).value
            except ValueError as error:
                wrong.append((form, f"{printed!r} cannot be read: {error}"))
                continue
            if not _same(value, expected):
                wrong.append((form, f"{printed!r} reads as {value}, not {expected}"))
    return wrong
