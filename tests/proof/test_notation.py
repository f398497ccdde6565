"""The sheet's notation prints like the sheet and expands to components on doit()."""

import sympy as sp

from derivations.proof.notation import Cross, Inner, Norm, latex, sheet_quotient, sheet_sum, text, vector

x, y = vector("x"), vector("y")
VALUES = {x: sp.ImmutableMatrix([sp.sqrt(2), 1, 0]), y: sp.ImmutableMatrix([1, 1, 1])}


def test_inner_norm_cross_expand():
    assert Inner(x, y).subs(VALUES).doit() == 1 + sp.sqrt(2)
    assert Norm(x).subs(VALUES).doit() == sp.sqrt(3)
    assert Cross(x, y).subs(VALUES).doit() == sp.ImmutableMatrix([1, -sp.sqrt(2), sp.sqrt(2) - 1])


def test_unbound_vectors_stay_unevaluated():
    assert isinstance(Inner(x, y).doit(), Inner)


def test_latex_in_the_sheets_order_and_bold():
    assert latex(sheet_sum(2, 1, 0)) == "2 + 1 + 0"
    assert latex(Norm(sheet_sum(x, -y)) ** 2) == r"\left\| \mathbf{x} - \mathbf{y} \right\|^{2}"
    assert latex(sheet_quotient(sheet_sum(1, sp.sqrt(2)), 3)) == r"\frac{1 + \sqrt{2}}{3}"


def test_text_for_terminals():
    assert text(sp.sqrt(sheet_sum(2, 1, 0))) == "√(2 + 1 + 0)"
    assert text(Inner(x, y) / (Norm(x) * Norm(y))) == "⟨x, y⟩/(‖x‖*‖y‖)"
    assert text(sp.ImmutableMatrix([1, 2, 3])) == "[1, 2, 3]ᵀ"
