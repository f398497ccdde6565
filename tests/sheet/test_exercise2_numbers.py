"""Exercise 2 at numbers: every step decided for a secant, a tangent and a miss; results agree with RaySphere."""

import pytest
import sympy as sp

from derivations.sheet import exercise2_numbers
from derivations.sheet.ray_sphere import RaySphere

R = sp.Rational
D = (R(2, 7), R(3, 7), R(6, 7))
t = sp.Symbol("t", real=True)


@pytest.mark.parametrize("origin, center, radius, case", [
    ((1, -2, 0), (3, 2, 5), 4, "secant"),
    ((0, 0, 0), (2, 3, 6), 1, "secant"),
    ((0, 0, 0), (7, 0, 0), sp.sqrt(49 - 4), "tangent"),
    ((0, 0, 0), (3, 2, 5), 1, "miss"),
])
def test_every_step_is_decided_and_the_case_is_right(origin, center, radius, case):
    d = exercise2_numbers.derivation(origin, D, center, radius)
    assert d.unverified == [] and d.case == case
    ray = RaySphere(D, center, radius, origin)
    assert ray.case == case
    if case == "miss":
        assert "t_near" not in d.results
    else:
        assert sp.simplify(d.result("t_near") - ray.roots[0]) == 0
        assert sp.simplify(d.result("t_far") - ray.roots[-1]) == 0
        assert sp.expand(d.result("quadratic").subs(t, d.result("t_far"))) == 0


def test_a_wrong_case_claim_is_not_verified():
    d = exercise2_numbers.derivation((0, 0, 0), D, (3, 2, 5), 1)
    step = next(s for s in d.steps if s.id == "case")
    swapped = type(step)(step.id, step.title, step.chain[::-1], step.reason, relation=">")
    assert not d.decide(swapped).verified


@pytest.mark.parametrize("args, argument", [
    (((0, 0, 0), (1, 1, 0), (3, 2, 5), 1), "direction"),
    (((0, 0, 0), D, (3, 2, 5), -1), "radius"),
    (((0, 0, 0), D, (3, 2), 1), "center"),
    (((0.5, 0, 0), D, (3, 2, 5), 1), "origin"),
])
def test_bad_numbers_name_the_argument(args, argument):
    with pytest.raises(ValueError, match=argument):
        exercise2_numbers.derivation(*args)
