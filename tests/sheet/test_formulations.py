"""Every formulation is proved equal to exercise 2's roots; a wrong one is not; the deciders' radicand rule is sound."""

import dataclasses

import pytest
import sympy as sp

from derivations.proof.deciders import decide_equal
from derivations.sheet import catalog
from derivations.sheet import formulations as fm


@pytest.fixture(scope="module")
def derivation():
    return fm.derivation()


def test_every_formulation_step_is_verified(derivation):
    assert derivation.unverified == []
    ids = {s.id for s in derivation.steps}
    for method in fm.METHODS:
        assert any(i.startswith(f"{method}_equals_sheet") for i in ids)
        assert any(i.startswith(f"{method}_solves_quadratic") for i in ids)
    assert {"stable_equals_sheet_sign_b_nonnegative", "stable_equals_sheet_sign_b_negative"} <= ids


def test_formulations_are_in_verify():
    assert "formulations" in catalog.NAMES
    assert catalog.derivation("formulations").all_verified


def _step(derivation, step_id):
    return next(s for s in derivation.steps if s.id == step_id)


def test_a_wrong_root_choice_is_refuted(derivation):
    step = _step(derivation, "stable_equals_sheet_sign_b_negative")
    swapped = sp.ImmutableMatrix([step.chain[0][1], step.chain[0][0]])
    assert not derivation.decide(dataclasses.replace(step, chain=(swapped, step.chain[1]))).verified


def test_textbook_without_the_factor_four_is_refuted(derivation):
    step = _step(derivation, "textbook_coefficients")
    wrong = sp.ImmutableMatrix([step.chain[1][0], step.chain[1][1] / 4])
    assert not derivation.decide(dataclasses.replace(step, chain=(step.chain[0], wrong))).verified


def test_unit_direction_is_needed_for_the_sheet(derivation):
    step = _step(derivation, "half_b_equals_sheet")
    without = dataclasses.replace(step, assumptions=step.assumptions[:-1])
    assert not derivation.decide(without).verified


def test_radicands_equal_modulo_the_assumptions_are_one_radical():
    a, b, x = sp.symbols("a b x")
    unit = (sp.Eq(a**2 + b**2, 1),)
    assert decide_equal(sp.sqrt((a**2 + b**2) * x), sp.sqrt(x), unit).verified
    assert not decide_equal(sp.sqrt((a**2 + b**2) * x), sp.sqrt(x)).verified
    assert not decide_equal(sp.sqrt((a**2 + b**2) * x), -sp.sqrt(x), unit).verified
    assert decide_equal(sp.sqrt(x / (a**2 + b**2)), sp.sqrt(x), unit).verified


def test_sign_zero_goes_with_plus():
    h = fm.half_b
    assert fm.sign_plus(h).subs(h, 0) == 1
    assert fm.sign_plus(h).subs(h, -2) == -1


def test_unknown_method_is_a_clear_error():
    with pytest.raises(ValueError, match="method: expected one of"):
        fm.formulation("fastest")
