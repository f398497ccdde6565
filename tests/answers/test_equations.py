"""Equations compared by their real solutions: proved when they agree, refuted with a root where they do not."""

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.answers.equations import compare

t, s = sp.Symbol("t", real=True), sp.Symbol("s", real=True)
ROOT = st.integers(-5, 5)


@settings(max_examples=25)
@given(ROOT, ROOT, st.integers(1, 3))
def test_a_factored_quadratic_is_its_roots_and_loses_one_without_it(p, q, k):
    quadratic = [sp.expand(k * (t - p) * (t - q))]
    both = [t - p, t - q]
    assert compare(quadratic, both, "⇔", t)["code"] == "correct"
    assert compare(quadratic, [t - p], "⇒", t)["code"] == "correct"  # ⇒ may lose a solution
    lost = compare(quadratic, [t - p], "⇔", t)
    assert lost["code"] == ("correct" if p == q else "lost_root")
    gained = compare([t - p], both, "⇒", t)
    assert gained["code"] == ("correct" if p == q else "gained_root")
    if p != q:
        shown = f"t = {q}".replace("-", "−")
        assert shown in lost["detail"] and shown in gained["detail"]


@settings(max_examples=15)
@given(ROOT, st.integers(1, 4))
def test_a_square_root_of_a_parameter_is_decided_for_both_signs_at_once(p, m):
    square = [sp.expand((t - p) ** 2 - m * s**2)]
    root = sp.sqrt(m) * s
    assert compare(square, [t - p - root, t - p + root], "⇔", t)["code"] == "correct"
    assert compare(square, [t - p - root], "⇔", t)["code"] == "lost_root"


def test_where_no_point_settles_it_the_answer_is_undecided_not_a_guess():
    found = compare([t**5 - t - s], [t - s], "⇔", t)
    assert found["code"] in ("undecided", "lost_root", "gained_root")
    assert found["exact"] is (found["code"] != "undecided")
