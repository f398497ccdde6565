"""Exercise 1: every step decided, the results exact, a tampered claim caught; for the sheet's values and others."""

import dataclasses

import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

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


s3, s5 = sp.sqrt(3), sp.sqrt(5)
OTHER = ([s3, 2, -1], [1, -s3, 2], [[2, -1, 1], [1, -1, 3], [3, 2, -2]])


def test_other_values_are_all_verified_and_their_forms_are_computed():
    d = exercise1.derivation(*OTHER)
    assert d.unverified == []
    x, y, A = (sp.Matrix(v) for v in OTHER)
    z = x.cross(y)
    assert sp.simplify(sp.Matrix(d.result("z")) - z).is_zero_matrix
    assert sp.simplify(sp.Matrix(d.result("u")) - A * z / sp.sqrt(z.dot(z))).is_zero_matrix
    assert sp.simplify(d.result("cos_angle") - x.dot(y) / (x.norm() * y.norm())) == 0
    inner_zz = next(s for s in d.steps if s.id == "inner_zz")
    assert "with (" in inner_zz.reason  # the squares of z's two-term entries, written out from the values


def test_a_tampered_step_of_other_values_is_caught():
    d = exercise1.derivation(*OTHER)
    step = next(s for s in d.steps if s.id == "z2")
    assert not d.decide(dataclasses.replace(step, chain=step.chain[:-1] + (step.chain[-1] + 1,))).verified


@given(st.lists(st.sampled_from([-2, -1, 1, 2, s2, -s2, s5]), min_size=3, max_size=3),
       st.lists(st.sampled_from([-2, -1, 1, 2, 3]), min_size=3, max_size=3),
       st.lists(st.integers(-3, 3), min_size=9, max_size=9))
@settings(max_examples=6)
def test_any_values_decide_every_step(x, y, A):
    z = sp.Matrix(x).cross(sp.Matrix(y)).applyfunc(sp.expand)
    assume(not z.is_zero_matrix)
    d = exercise1.derivation(x, y, [A[0:3], A[3:6], A[6:9]])
    assert d.unverified == []


@pytest.mark.parametrize("kwargs, argument", [
    ({"x": [1.5, 1, 0]}, "x"), ({"x": [1, 1]}, "x"), ({"x": "1,2,3"}, "x"), ({"y": [1, sp.Symbol("a"), 0]}, "y"),
    ({"y": [1, sp.I, 0]}, "y"), ({"A": [[1, 2, 3], [1, 2, 3]]}, "A"), ({"A": [[1, 2, 3]] * 2 + [[1, 2, s2]]}, "A"),
    ({"A": [[True, 2, 3]] * 3}, "A"),
])
def test_bad_values_name_the_argument(kwargs, argument):
    with pytest.raises(ValueError, match=f"^{argument}: expected"):
        exercise1.derivation(**kwargs)


def test_cos_angle_prints_as_one_fraction(ex1):
    assert str(ex1.result("cos_angle")) == "(1 + sqrt(2))/3"
