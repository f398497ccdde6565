"""Trigonometric identities and constant angles decided exactly, not left undecided."""

import pytest

from derivations.answers import check, equivalent
from derivations.answers.limits import Limits
from derivations.answers.prove import prove_equal

PATIENT = Limits(seconds=20.0)  # these tests are about what is decided; a loaded machine must not turn them invalid


@pytest.mark.parametrize("student, teacher", [
    ("sin(x/2)/(1+tan(x)tan(x/2))", "sin(x/2)cos(x)"),  # a STACK AlgEquiv fixture
    ("tan(x/2)", "sin(x)/(1+cos(x))"),
    ("sec(x)^2", "1 + tan(x)^2"),
    ("cot(x) - cot(2x)", "csc(2x)"),
    ("cos(x/3)^3", "(cos(x) + 3cos(x/3))/4"),
    ("(1 - tan(x/2)^2)/(1 + tan(x/2)^2)", "cos(x)"),
    ("sin(x)cos(y/2) + cos(x)sin(y/2)", "sin(x + y/2)"),
])
def test_rational_trigonometric_identities_are_proved_by_the_half_angle_substitution(student, teacher):
    verdict = equivalent(student, teacher, limits=PATIENT)
    assert verdict.code == "correct" and verdict.exact, verdict


@pytest.mark.parametrize("student, teacher", [
    ("sin(x/2)/(1+tan(x)tan(x/2))", "sin(x/2)cos(x) + 1/100"),
    ("tan(x/2)", "sin(x)/(1-cos(x))"),
    ("x sin(x)", "sin(x)"),
])
def test_false_identities_are_not_accepted(student, teacher):
    assert not equivalent(student, teacher, limits=PATIENT).correct


def test_the_substitution_is_not_tried_where_it_does_not_apply():
    import sympy as sp

    x = sp.Symbol("x", real=True)
    assert prove_equal(x * sp.sin(x), sp.sin(x) * x).verified  # by the deciders; x outside sin is no rational identity
    assert not prove_equal(sp.sin(sp.sqrt(2) * x), sp.sin(x)).verified


@pytest.mark.parametrize("answer, code", [
    ("atan(√(9−(1+√2)²)/(1+√2))", "correct_unsimplified"),  # the tangent of the angle; the root is in a denominator
    ("asin(√(9−(1+√2)²)/3)", "correct"),
    ("2atan(√(9−(1+√2)²)/(4+√2))", "correct_unsimplified"),  # twice the half angle
    ("pi/2 - asin((1+√2)/3)", "correct"),
    ("cos⁻¹((1+√2)/3)", "correct"),
])
def test_an_angle_written_another_way_is_proved(answer, code):
    verdict = check("exercise1.angle", answer, limits=PATIENT)
    assert verdict.code == code and verdict.exact, verdict


@pytest.mark.parametrize("answer", [
    "atan(√(9−(1+√2)²)/(1+√2)) + 2pi",  # cosines equal, 2π apart
    "-atan(√(9−(1+√2)²)/(1+√2))",        # cosines equal, sines of opposite signs
    "pi - acos((1+√2)/3)",
])
def test_angles_with_the_same_cosine_but_not_equal_are_not_accepted(answer):
    assert not check("exercise1.angle", answer, limits=PATIENT).correct
