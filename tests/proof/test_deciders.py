"""The deciders prove true claims and never pass a false one."""

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.proof.deciders import decide_equal, decide_positive

s2 = sp.sqrt(2)
a, b, u = sp.symbols("a b u", real=True)
k = sp.Symbol("k", positive=True)


def test_algebraic_constant_by_minimal_polynomial():
    decision = decide_equal(sp.sqrt(1 + 2 + 2 + 1 - 2 * s2) ** 2, 6 - 2 * s2)
    assert decision.verified


def test_conjugate_shares_the_minimal_polynomial_but_is_refuted():
    # (1+√2)/3 and (1−√2)/3 have the same minimal polynomial; their difference does not.
    decision = decide_equal((1 + s2) / 3, (1 - s2) / 3)
    assert not decision.verified
    assert "refuted" in decision.method


def test_nested_radical_equality():
    # √(3 + 2√2) = 1 + √2, not identical as written.
    decision = decide_equal(sp.sqrt(3 + 2 * s2), 1 + s2)
    assert decision.verified and decision.method == "minimal polynomial"


def test_polynomial_identity_and_its_negation():
    assert decide_equal((a + b) ** 2, a**2 + 2 * a * b + b**2).verified
    assert not decide_equal((a + b) ** 2, a**2 - 2 * a * b + b**2).verified


def test_identity_modulo_an_assumption():
    unit = (sp.Eq(a**2 + b**2, 1),)
    assert decide_equal(u**2 * (a**2 + b**2), u**2, unit).verified
    assert not decide_equal(u**2 * (a**2 + b**2), u**2).verified


def test_square_root_of_a_square_is_not_the_value():
    # √(a²) = |a|, not a: the deciders must not pass it.
    assert not decide_equal(sp.sqrt(a**2), a).verified


def test_radical_with_positive_content_pulled_out():
    assert decide_equal(sp.sqrt(4 * a**2 + 4 * b), 2 * sp.sqrt(a**2 + b)).verified


def test_matrices_entrywise_and_shape():
    assert decide_equal(sp.Matrix([1, s2]), sp.Matrix([1, sp.sqrt(8) / 2])).verified
    assert not decide_equal(sp.Matrix([1, s2]), sp.Matrix([1, s2, 0])).verified
    assert not decide_equal(sp.Matrix([1, s2]), s2).verified


def test_transcendental_constant_is_undecided_not_passed():
    decision = decide_equal(sp.pi, sp.Rational(355, 113))
    assert not decision.verified


def test_decimals_are_never_exact():
    assert not decide_equal(sp.Float(0.5) * a, a / 2).verified


def test_positivity_from_symbol_assumptions():
    assert decide_positive(k**2 + 1).verified
    assert not decide_positive(a**2).verified  # zero at a = 0
    assert not decide_positive(a).verified


@settings(max_examples=60)
@given(st.integers(-20, 20), st.integers(-20, 20), st.integers(1, 20))
def test_constant_claims_agree_with_integer_arithmetic(p, q, n):
    # (p + q√n)² = p² + n q² + 2pq√n always; shifting the rational part by one is always false.
    lhs = (p + q * sp.sqrt(n)) ** 2
    truth = p**2 + n * q**2 + 2 * p * q * sp.sqrt(n)
    assert decide_equal(lhs, truth).verified
    assert not decide_equal(lhs, truth + 1).verified


def test_radical_of_a_quotient_keeps_its_denominator():
    # regression: a radicand N/D with constant N was once replaced by N's root, dropping D
    assert not decide_equal(sp.sqrt(1 / a), 1).verified
    assert decide_equal(sp.sqrt(1 / a) ** 2 * a, 1).verified


def test_numeric_radical_beside_a_symbolic_one_terminates():
    # regression: √2 next to √(2/(a² + 1)) once looped for ever
    decision = decide_equal(sp.sqrt(2 / (a**2 + 1)) * sp.sqrt(a**2 + 1), sp.sqrt(2), (sp.Eq(b, 1),))
    assert decision.verified or decision.method.startswith("undecided")


def test_radicand_constant_modulo_the_assumptions():
    unit = (sp.Eq(a**2 + b**2, 1),)
    assert decide_equal(u * sp.sqrt(a**2 + b**2), u, unit).verified
    assert not decide_equal(u * sp.sqrt(a**2 + b**2), -u, unit).verified
