"""The sheet's notation expands to components on doit()."""

import sympy as sp

from derivations.proof.notation import Cross, Inner, Norm, vector

x, y = vector("x"), vector("y")
VALUES = {x: sp.ImmutableMatrix([sp.sqrt(2), 1, 0]), y: sp.ImmutableMatrix([1, 1, 1])}


def test_inner_norm_cross_expand():
    assert Inner(x, y).subs(VALUES).doit() == 1 + sp.sqrt(2)
    assert Norm(x).subs(VALUES).doit() == sp.sqrt(3)
    assert Cross(x, y).subs(VALUES).doit() == sp.ImmutableMatrix([1, -sp.sqrt(2), sp.sqrt(2) - 1])


def test_unbound_vectors_stay_unevaluated():
    assert isinstance(Inner(x, y).doit(), Inner)
