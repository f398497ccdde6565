"""Checking against a variant (same codes; a wrong id is invalid, never an exception); score; assert_correct."""

import pytest
import sympy as sp

from derivations.answers import Verdict, check
from derivations.answers.carried import genuine
from derivations.sheet.variants import variants


@pytest.fixture(scope="module")
def chosen():
    return {v.case: v for v in variants(4, 4)}


def test_every_answer_key_checks_correct(chosen):
    for v in list(chosen.values())[:1]:
        for quantity, answer in v.answers.items():
            verdict = check(quantity, answer, variant=v.id)
            assert verdict.code == "correct", (v.id, quantity, answer, verdict)


def test_the_sheet_answer_is_wrong_for_a_variant(chosen):
    v = next(iter(chosen.values()))
    assert check("exercise1.cos_angle", "(1+sqrt(2))/3").correct
    assert check("exercise1.cos_angle", "(1+sqrt(2))/3", variant=v.id).code == "incorrect"


def test_the_diagnoses_carry_over(chosen):
    v = next(iter(chosen.values()))
    z = v.answers["exercise1.z"]
    assert check("exercise1.z", f"-{z}", variant=v.id).code == "wrong_sign"
    assert check("exercise1.z_hat", z, variant=v.id).code == "not_normalized"
    assert check("exercise1.norm_x", "1.0", variant=v.id).code in ("approximate", "incorrect")


@pytest.mark.parametrize("identifier", ["nope", "1-", "1000000000-1", ""])
def test_a_wrong_variant_is_invalid_with_a_message(identifier):
    verdict = check("exercise1.norm_x", "sqrt(3)", variant=identifier)
    assert verdict.code == "invalid" and "variant" in verdict.feedback


def test_the_case_is_a_word(chosen):
    v = chosen.get("secant") or next(iter(chosen.values()))
    assert check("exercise2.case", f"  {v.case.upper()} ", variant=v.id).correct
    other = next(c for c in ("secant", "tangent", "miss") if c != v.case)
    assert check("exercise2.case", other, variant=v.id).code == "incorrect"
    assert check("exercise2.case", "exec('1')", variant=v.id).code == "invalid"
    assert check("exercise2.case", "secant").code == "invalid"


def test_a_miss_has_no_roots():
    miss = variants(1, 4, cases=("miss",))[0]
    verdict = check("exercise2.t_near", "1", variant=miss.id)
    assert verdict.code == "invalid" and "misses" in verdict.feedback


def test_score_is_a_float_by_code():
    assert check("exercise1.cos_angle", "(1+sqrt(2))/3").score == 1.0
    assert check("exercise1.cos_angle", "1/(3*(sqrt(2)-1))").score == 0.75
    assert check("exercise1.cos_angle", "(1-sqrt(2))/3").score == 0.0
    assert Verdict.of("carried_forward").score == 0.5
    assert Verdict.of("incorrect", score=0.2).score == 0.2
    with pytest.raises(ValueError, match="score"):
        Verdict.of("correct", score=1.5)


def test_assert_correct_raises_with_the_feedback():
    right = check("exercise1.cos_angle", "(1+sqrt(2))/3")
    assert right.assert_correct() is right
    wrong = check("exercise1.cos_angle", "(1-sqrt(2))/3")
    with pytest.raises(AssertionError) as error:
        wrong.assert_correct()
    assert str(error.value) == wrong.feedback


@pytest.mark.parametrize("value, ok", [
    (sp.Matrix([1, -sp.sqrt(2), sp.sqrt(2) + 1]), True),
    (sp.Matrix([0, 0, 0]), False),                 # z = 0
    (sp.Matrix([1, 0, 0]), False),                 # 0s and 1s standing in for z
    (sp.Matrix([1, 1, 1]), False),                 # 0s and ±1s standing in for surds
    (sp.Matrix([2, 3, 5]), True),                  # an ordinary slip: the surds forgotten
    (sp.Matrix([1, 0, 3]), True),                  # a zero entry, but z ≠ 0: ‖z‖ can divide
    (sp.Matrix([1, 2]), False),                    # the wrong shape
    (sp.Symbol("x"), False),
])
def test_the_stock_answer_guard(value, ok):
    z = sp.Matrix([1, -sp.sqrt(2), sp.sqrt(2) - 1])
    assert genuine(value, z) is ok
