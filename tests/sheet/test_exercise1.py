"""Exercise 1: every step decided, the results exact, a tampered claim caught."""

import dataclasses

import pytest
import sympy as sp

from derivations.sheet import exercise1

s2 = sp.sqrt(2)


@pytest.fixture(scope="module")
def ex1():
    return exercise1.derivation()


def test_every_step_is_verified(ex1):
    assert ex1.unverified == []
    assert len(ex1.steps) >= 12


@pytest.mark.parametrize("name, value", [
    ("norm_x", sp.sqrt(3)),
    ("norm_y", sp.sqrt(3)),
    ("inner_xy", 1 + s2),
    ("cos_angle", (1 + s2) / 3),
    ("z", sp.Matrix([1, -s2, s2 - 1])),
    ("norm_z", sp.sqrt(6 - 2 * s2)),
    ("u", sp.Matrix([0, 1 - s2, 2]) / sp.sqrt(6 - 2 * s2)),
])
def test_results_are_the_exact_values(ex1, name, value):
    assert sp.simplify(sp.Matrix([ex1.result(name)]) - sp.Matrix([value])).is_zero_matrix


def test_angle_and_cross_product_agree_with_sympy(ex1):
    assert sp.cos(ex1.result("angle")) == ex1.result("cos_angle")
    assert ex1.result("z") == exercise1.x_value.cross(exercise1.y_value)
    z_hat = ex1.result("z_hat")
    assert sp.simplify(z_hat.dot(z_hat)) == 1


def _tampered(ex1, step_id, link, value):
    step = next(s for s in ex1.steps if s.id == step_id)
    chain = list(step.chain)
    chain[link] = value
    return ex1.decide(dataclasses.replace(step, chain=tuple(chain)))


@pytest.mark.parametrize("step_id, link, value", [
    ("norm_z", -1, sp.sqrt(6 + 2 * s2)),               # sign under the root
    ("cos_angle", -1, (1 - s2) / 3),                   # the conjugate: same minimal polynomial
    ("z2", -1, s2),                                    # the cofactor's minus sign dropped
    ("inner_zz", 1, sp.Add(1, 2, 2, 1, 2 * s2, evaluate=False)),
    ("cross", -1, sp.ImmutableMatrix([1, s2, s2 - 1])),  # y × x in one entry
    ("u", -1, sp.ImmutableMatrix([0, s2 - 1, 2]) / sp.sqrt(6 - 2 * s2)),  # wrong sign in u
    ("A_z", -1, sp.ImmutableMatrix([0, 1 - s2, 2, 0])),  # wrong dimension
])
def test_tampered_claim_is_not_verified(ex1, step_id, link, value):
    assert not _tampered(ex1, step_id, link, value).verified


def test_notes_say_where_the_sheet_is_loose(ex1):
    assert any("‖z‖ = 1 = ẑ" in note for note in ex1.notes)
