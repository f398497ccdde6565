"""equivalent(student, teacher) for teachers' own questions: surds, polynomials, rational functions, trig, vectors."""

import pytest
import sympy as sp

from derivations.answers import Limits
from derivations.answers import equivalent as _equivalent

GENEROUS = Limits(seconds=10)  # verdicts must not depend on the machine's load; the bound is tested elsewhere


def equivalent(student, teacher, **options):
    return _equivalent(student, teacher, limits=GENEROUS, **options)


CASES = [  # (student, teacher, verdict, code)
    ("4^(1/2)", "sqrt(4)", "correct", "correct_unsimplified"),
    ("2", "sqrt(4)", "correct", "correct"),
    ("sqrt(8)", "2*sqrt(2)", "correct", "correct_unsimplified"),
    ("sqrt(2)*sqrt(3)", "sqrt(6)", "correct", "correct"),
    ("(x-1)*(x^2+x+1)", "x^3-1", "correct", "correct"),
    ("x^3-1", "(x-1)*(x^2+x+1)", "correct", "correct"),
    ("(x-1)*(x^2+x-1)", "x^3-1", "incorrect", "incorrect"),
    ("x-1", "(x^2-1)/(x+1)", "correct", "correct"),
    ("1/x + 1/y", "(x+y)/(x*y)", "correct", "correct"),
    ("x+1", "(x^2-1)/(x+1)", "incorrect", "incorrect"),
    ("cos(x+y)", "cos(x)cos(y)-sin(x)sin(y)", "correct", "correct"),
    ("cos(x)cos(y)-sin(x)sin(y)", "cos(x+y)", "correct", "correct"),
    ("sin(x)^2 + cos(x)^2", "1", "correct", "correct"),
    ("sin(2x)", "2 sin(x) cos(x)", "correct", "correct"),
    ("cos(x-y)", "cos(x)cos(y)-sin(x)sin(y)", "incorrect", "incorrect"),
    ("exp(x+y)", "exp(x)*exp(y)", "correct", "correct"),
    ("sqrt(x^2)", "abs(x)", "correct", "correct"),
    ("sqrt(x^2)", "x", "incorrect", "incorrect"),
    ("[1, 2]", "[1, 2, 3]", "incorrect", "wrong_dimension"),
    ("[1, 2, 3, 4]", "[1, 2, 3]", "incorrect", "wrong_dimension"),
    ("[x, 2x]", "x*[1, 2]", "correct", "correct"),
    ("-x^2 + 1", "x^2 - 1", "incorrect", "wrong_sign"),
    ("0.5 x", "x/2", "incorrect", "approximate"),
    ("x^2 = 1", "x^2 - 1 = 0", "correct", "correct"),
    ("2x^2 = 2", "x^2 = 1", "correct", "correct"),
    ("x^2 = 2", "x^2 = 1", "incorrect", "incorrect"),
    ("q + 1", "x + 1", "incorrect", "incorrect"),
    ("foo + 1", "x + 1", "invalid", "invalid"),
]


@pytest.mark.parametrize("student, teacher, verdict, code", CASES)
def test_equivalent(student, teacher, verdict, code):
    found = equivalent(student, teacher)
    assert (found.verdict, found.code) == (verdict, code), (found, found.method)


def test_a_wrong_polynomial_is_refuted_exactly():
    found = equivalent("(x-1)*(x^2+x-1)", "x^3-1")
    assert found.exact and "refuted" in found.method


def test_assumptions_make_answers_equal():
    unit = ["d1^2+d2^2+d3^2 = 1"]
    assert not equivalent("t^2*(d1^2+d2^2+d3^2)", "t^2").correct
    found = equivalent("t^2*(d1^2+d2^2+d3^2)", "t^2", assumptions=unit)
    assert found.correct and "Gröbner" in found.method
    assert equivalent("a - 2*b", "0", assumptions=["a = 2*b"]).correct


def test_a_wrong_answer_under_a_unit_assumption_is_refuted_at_a_point_on_the_sphere():
    found = equivalent("t^2*(d1^2+d2^2)", "t^2", assumptions=["d1^2+d2^2+d3^2 = 1"])
    assert not found.correct and found.exact and "nonzero at" in found.method


def test_the_teacher_may_give_sympy_objects():
    x = sp.Symbol("x", real=True)
    assert equivalent("(x+1)^2", sp.expand((x + 1) ** 2)).correct
    assert equivalent("[1, x]", sp.Matrix([1, x])).correct
    assert equivalent("x^2 = 1", sp.Eq(x**2, 1)).correct
    assert equivalent("2", 2).correct
    d1 = sp.Symbol("d1", real=True)
    assert equivalent(
        "d1^2", 1 - sp.Symbol("d2", real=True) ** 2, assumptions=[sp.Eq(d1**2 + sp.Symbol("d2", real=True) ** 2, 1)]
    ).correct


@pytest.mark.parametrize(
    "teacher, assumptions, message",
    [
        ("[1, 2] + 1", (), "teacher: cannot add"),
        ("foo(", (), "teacher: could not read"),
        (object(), (), "teacher: expected text or a SymPy expression"),
        ("x", ("x",), "assumptions: expected equations"),
    ],
)
def test_teacher_errors_raise_with_the_argument_named(teacher, assumptions, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        equivalent("1", teacher, assumptions=assumptions)


def test_the_student_may_use_the_teacher_names_and_single_letters_only():
    assert equivalent("xy", "x*y").correct  # split into the teacher's names, and reported
    assert "'xy' read as 'x*y'" in equivalent("xy", "x*y").feedback
    found = equivalent("theta", "x")
    assert found.verdict == "invalid" and "unknown name 'theta'" in found.feedback
    assert equivalent("theta", "theta + 0").correct
