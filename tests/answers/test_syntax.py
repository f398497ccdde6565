"""Answers as students type them: each liberty accepted with the right code and named; two-way forms rejected."""

import re

import pytest

from derivations.answers import check, read
from derivations.answers.limits import Limits
from derivations.answers.parse import ParseError, Vocabulary, parse

Z = "exercise1.z"  # (1, −√2, √2 − 1)
PATIENT = Limits(seconds=20.0)  # these tests are about how answers are read and judged, not about the clock


@pytest.mark.parametrize("quantity, answer, code, note", [
    (Z, "(1, −√2, √2−1)", "correct", "read (1, −√2, √2−1) as a vector"),
    (Z, "[1; -sqrt(2); sqrt(2)-1]", "correct", None),
    (Z, "⟨1, −√2, √2−1⟩", "correct", "read ⟨1, −√2, √2−1⟩ as a vector"),
    (Z, "(1, −√2, √2−1)ᵀ", "correct", "as a vector"),
    (Z, "[1, -√2, √2 - 1]^T", "correct", None),
    (Z, "(−1, √2, 1−√2)", "wrong_sign", "as a vector"),
    (Z, "[1, 2; 3, 4]", "wrong_dimension", None),
    ("exercise1.angle", "cos⁻¹((1+√2)/3)", "correct", "'cos⁻¹' read as 'acos'"),
    ("exercise1.angle", "arccos((1+√2)/3)", "correct", None),
    ("exercise1.norm_x", "√ 3", "correct", "'√ 3' read as 'sqrt(3)'"),
    ("exercise1.norm_x", "sqrt 3", "correct", "'sqrt 3' read as 'sqrt(3)'"),
    ("exercise1.norm_x", "√3", "correct", None),
    ("exercise1.norm_x", "3^(1/2)", "correct", None),
    ("exercise1.cos_angle", "(1 + sqrt 2)/3", "correct", "'sqrt 2' read as 'sqrt(2)'"),
    ("exercise1.cos_angle", "(1+√2)÷3", "correct", None),
    ("exercise1.cos_angle", "(1−√2)/3", "conjugate", None),
    ("exercise1.cos_angle", "(1+√2)·3⁻¹", "correct_unsimplified", None),
    ("exercise1.norm_z", "√(6 − 2√2)", "correct", "'2 √' read as '2*√'"),
    ("exercise2.D_squared", "c1² + c2² + c3² − (d1c1 + d2c2 + d3c3)²", "correct", None),
    ("exercise1.norm_z", "(6 − 2×√2)^(1/2)", "correct", None),
    ("exercise2.D_squared", "c1² + c2² + c3² − (d1c1 + d2c2 + d3c3)²", "correct", "'d1 c1' read as 'd1*c1'"),
    (Z, "z = (1, −√2, √2−1)", "correct", "read 'z = …' as the value of z"),
    ("exercise2.t_near", "t_near = a − b", "correct", "read 't_near = …' as the value of t_near"),
    ("exercise1.angle", "angle=cos⁻¹((1+√2)/3)", "correct", "read 'angle = …' as the value of angle"),
    ("exercise1.inner_xy", "1 + √2x", "invalid", None),  # no x in exercise 1: an unknown name, named
])
def test_each_form_is_accepted_with_its_code_and_named(quantity, answer, code, note):
    verdict = check(quantity, answer, limits=PATIENT)
    assert verdict.code == code, verdict
    if note is not None:
        assert any(note in n for n in verdict.notes), verdict.notes
        assert note in verdict.feedback


@pytest.mark.parametrize("answer, vectors, message", [
    ("1/2x", False, "has two readings: write (1/2)*x or 1/(2*x)"),
    ("1/3(1+√2)", False, "write (1/3)*(1 + sqrt(2)) or 1/(3*(1 + sqrt(2)))"),
    ("√x²", False, "write √(x^n) for the root of the power or (√x)^n for the power of the root"),
    ("sqrt x^2", False, "two readings"),
    ("cos^-1(x)", False, "write acos(x) for the inverse or 1/cos(x) for the reciprocal"),
    ("cos⁻¹⁻¹(x)", False, "two readings"),
    ("sec⁻¹(x)", False, "write 1/sec(x) for the reciprocal"),
    ("(1, 2)", False, "lists 2 values, but the answer is a single value"),
    ("⟨x, y⟩", False, "lists 2 values, but the answer is a single value"),
    ("0,5", False, "write a vector as [a, b, c], and decimals with a point, as 0.5"),
    ("((1, 2), (3, 4))", True, "write a matrix as [[a, b], [c, d]]"),
    ("[[1, 2]; [3, 4]]", True, "write a matrix as [[a, b], [c, d]] or as [a, b; c, d]"),
    ("[1, 2; 3]", True, "rows of the matrix at position 0 have different lengths"),
    ("√xy", False, "put the root's argument in parentheses, as √(xy)"),
    ("sqrt cos(x)", False, "needs parentheses, as in sqrt(x)"),
    ("sin 2x", False, "'sin 2x' at position 0 has two readings: write sin(2*x) or sin(2)*x"),
    ("sin x^2", False, "write sin(x^2) or sin(x)^2"),
    ("sin x/2", False, "write sin(x/2) or sin(x)/2"),
    ("cos x y", False, "write cos(x*y) or cos(x)*y"),
    ("sin cos x", False, "sin needs parentheses, as in sin(x)"),
    ("cos² x", False, "write a power of cos as cos(x)^n"),
    ("⟨1, 2)", True, "unbalanced ')'"),
])
def test_two_way_forms_are_rejected_with_the_ways_to_write_them(answer, vectors, message):
    with pytest.raises(ParseError, match=re.escape(message)):
        parse(answer, Vocabulary(frozenset({"x", "y"}), vectors=vectors))


def test_only_the_quantitys_own_name_may_stand_before_the_value():
    assert "unknown name 'u' at position 0" in check(Z, "u = [1, 2, 3]").feedback
    assert "unknown name 'q' at position 4" in check(Z, "z = q").feedback  # positions still in the typed text
    assert check("exercise2.quadratic", "t^2 - 2(d1c1 + d2c2 + d3c3)t + c1^2 + c2^2 + c3^2 - r^2 = 0").correct


def test_a_two_way_form_is_invalid_in_check_with_its_message():
    verdict = check("exercise1.cos_angle", "1/3(1+√2)")
    assert verdict.code == "invalid"
    assert "(1/3)*(1 + sqrt(2)) or 1/(3*(1 + sqrt(2)))" in verdict.feedback


@pytest.mark.parametrize("a, b", [
    ("x²", "x^2"), ("x³", "x^3"), ("x⁻¹", "x^(-1)"), ("x¹²", "x^12"), ("x − y", "x - y"), ("x × y", "x*y"),
    ("x ÷ y", "x/y"), ("x·y", "x*y"), ("√x", "sqrt(x)"), ("∛x", "cbrt(x)"), ("cos²(x)", "cos(x)^2"),
    ("cos⁻¹(x)", "acos(x)"), ("sin⁻¹(x)", "asin(x)"), ("√2x", "sqrt(2)*x"), ("x\u00a0+\u2009y", "x + y"),
    ("[x; y]", "[x, y]"), ("[x, y; y, x]", "[[x, y], [y, x]]"), ("sin x + cos y", "sin(x) + cos(y)"),
    ("2 sin x", "2*sin(x)"), ("exp 2", "exp(2)"),
])
def test_unicode_and_student_spellings_give_the_plain_tree(a, b):
    vocabulary = Vocabulary(frozenset({"x", "y"}), vectors=True)
    assert parse(a, vocabulary).tree == parse(b, vocabulary).tree


@pytest.mark.parametrize("answer, detail", [
    ("[1, sqrt(2), sqrt(2)-1]", "entries 1 and 3 are right; entry 2 is not"),
    ("(1, −√2, −√2−1)", "entries 1 and 2 are right; entry 3 is not"),
    ("[2, -sqrt(2), 0]", "entry 2 is right; entries 1 and 3 are not"),
    ("[2, 2, 2]", "no entry is right"),
])
def test_feedback_names_the_entries_that_are_right_and_wrong(answer, detail):
    verdict = check(Z, answer, limits=PATIENT)
    assert verdict.code == "incorrect" and verdict.exact
    assert detail in verdict.feedback, verdict.feedback


def test_a_diagnosis_keeps_its_code_and_gains_the_entries():
    verdict = check("exercise1.u", "[1, 2, 3]", limits=PATIENT)  # u = A·ẑ: one entry is unlikely to be right by chance
    assert verdict.code == "incorrect"
    assert "no entry is right" in verdict.feedback
    # all entries negated: the code says it
    assert check(Z, "[-1, sqrt(2), 1-sqrt(2)]", limits=PATIENT).code == "wrong_sign"


@pytest.mark.parametrize("answer, text, latex", [
    ("(1+√2)/3", "(1 + √2)/3", r"\frac{1 + \sqrt{2}}{3}"),
    ("(1+sqrt(2))/3", "(1 + √2)/3", r"\frac{1 + \sqrt{2}}{3}"),
    ("1/(3*(sqrt(2)-1))", "1/(3(√2 − 1))", r"\frac{1}{3 \left(\sqrt{2} - 1\right)}"),
    ("2^-1 + x", "2⁻¹ + x", "2^{-1} + x"),
    ("-(x+1)^2", "−(x + 1)²", r"-\left(x + 1\right)^{2}"),
    ("x - (x - y)", "x − (x − y)", r"x - \left(x - y\right)"),
    ("((1+x)/2)^2", "((1 + x)/2)²", r"\left(\frac{1 + x}{2}\right)^{2}"),
    ("x^(1/2)", "x^(1/2)", r"x^{\frac{1}{2}}"),
    ("cos⁻¹(x)", "arccos(x)", r"\arccos\left(x\right)"),
    ("(x, y)ᵀ", "(x, y)ᵀ", r"\begin{bmatrix} x & y \end{bmatrix}^{\mathsf{T}}"),
    ("[x; y]", "[x, y]", r"\begin{bmatrix} x \\ y \end{bmatrix}"),
])
def test_interpreted_keeps_the_students_structure(answer, text, latex):
    from derivations.answers.interpret import interpret

    shown = interpret(parse(answer, Vocabulary(frozenset({"x", "y"}), vectors=True)).tree)
    assert (shown.text, shown.latex) == (text, latex)
    assert shown.mathml.startswith("<math") and shown.mathml.endswith("</math>")


def test_every_verdict_that_was_read_carries_its_interpretation():
    verdict = check("exercise1.cos_angle", "(1+√2)/3")
    assert verdict.interpreted.text == "(1 + √2)/3"
    assert "<mfrac>" in verdict.interpreted.mathml and "<msqrt><mn>2</mn></msqrt>" in verdict.interpreted.mathml
    assert check("exercise1.cos_angle", "(1+").interpreted is None


def test_read_previews_without_checking():
    shown, notes = read(Z, "(1, −√2, √2−1)")
    assert shown.text == "[1, −√2, √2 − 1]" and notes == ("read (1, −√2, √2−1) as a vector (the form (a, b, c))",)
    with pytest.raises(ParseError, match="unknown name 'q'"):
        read(Z, "q")


@pytest.mark.parametrize("answer, message", [
    ("π·x² + q", "unknown name 'q' at position 7"),
    ("x⁻¹ + ⟨1, 2)", "unbalanced ')' at position 11"),
    ("x² # 1", "unexpected character '#' at position 3"),
    ("√x²", "'√x²' at position 2 has two readings"),
])
def test_positions_and_quotes_are_in_the_students_own_text(answer, message):
    with pytest.raises(ParseError, match=re.escape(message)):
        parse(answer, Vocabulary(frozenset({"x"}), vectors=True))
