"""Interval enclosures: a zero-free enclosure proves a constant nonzero, and agrees with exact arithmetic."""

from fractions import Fraction

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.answers.enclose import enclosure, excludes_zero
from derivations.proof.deciders import X

s = sp.sqrt


def test_a_sum_of_roots_is_shown_nonzero_without_its_degree_32_minimal_polynomial():
    assert excludes_zero(s(2) + s(3) + s(5) + s(7) - s(6 - 2 * s(2)))
    assert excludes_zero(sp.pi - sp.Rational(22, 7))


def test_zero_is_never_excluded_and_what_cannot_be_enclosed_has_no_enclosure():
    assert not excludes_zero(sp.Add(s(2), -s(2), evaluate=False))
    assert not excludes_zero(sp.Pow(27, sp.Rational(1, 3), evaluate=False) - 3)
    assert enclosure(s(-2)) is None and enclosure(sp.cos(1)) is None and enclosure(sp.Symbol("x")) is None


TERMS = st.tuples(st.integers(-4, 4), st.integers(1, 3), st.sampled_from([1, 2, 3, 5, 6]))


@settings(max_examples=80, deadline=None, derandomize=True)
@given(st.lists(TERMS, min_size=1, max_size=4), st.integers(-6, 6))
def test_an_enclosure_agrees_with_the_minimal_polynomial(terms, constant):
    value = sum((sp.Rational(p, q) * s(r) for p, q, r in terms), sp.Integer(constant))
    if excludes_zero(value):
        assert sp.minimal_polynomial(value, X) != X
    low, high = enclosure(value)
    assert sp.Rational(low.numerator, low.denominator) <= value <= sp.Rational(high.numerator, high.denominator)
    assert high - low < Fraction(1, 10**30)
