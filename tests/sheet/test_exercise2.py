"""Exercise 2: every step decided, results for a general origin reduce to the sheet's at o = 0, tampering caught."""

import dataclasses

import pytest
import sympy as sp

from derivations.sheet import exercise2 as e2


@pytest.fixture(scope="module")
def ex2():
    return e2.derivation()


def test_every_step_is_verified(ex2):
    assert ex2.unverified == []
    assert len(ex2.steps) >= 12


def _sheet(ex2, name):
    return ex2.result(name).subs(e2.SHEET_ORIGIN)


def test_quadratic_at_the_sheet_origin_is_the_sheets(ex2):
    a = e2.d1 * e2.c1 + e2.d2 * e2.c2 + e2.d3 * e2.c3
    cc = e2.c1**2 + e2.c2**2 + e2.c3**2
    assert sp.expand(_sheet(ex2, "quadratic") - (e2.t**2 - 2 * a * e2.t + cc - e2.r**2)) == 0
    assert sp.expand(_sheet(ex2, "D_squared") - (cc - a**2)) == 0
    assert sp.expand(_sheet(ex2, "discriminant") - 4 * (e2.r**2 - cc + a**2)) == 0
    b = sp.sqrt(e2.r**2 + a**2 - cc)
    assert sp.expand(_sheet(ex2, "t_near") - (a - b)) == 0
    assert sp.expand(_sheet(ex2, "t_far") - (a + b)) == 0


def test_roots_at_a_numeric_scene_hit_the_sphere(ex2):
    # o = (0, 0, -5), d = z axis, c = 0, r = 1: roots 4 and 6.
    scene = {e2.o1: 0, e2.o2: 0, e2.o3: -5, e2.d1: 0, e2.d2: 0, e2.d3: 1, e2.c1: 0, e2.c2: 0, e2.c3: 0, e2.r: 1}
    assert ex2.result("t_near").subs(scene) == 4
    assert ex2.result("t_far").subs(scene) == 6


def test_sphere_vector_form_is_the_implicit_sphere(ex2):
    assert sp.expand(ex2.result("sphere_vector_form") - e2.implicit_sphere(e2.x, e2.y, e2.z).doit()) == 0


def _step(ex2, step_id):
    return next(s for s in ex2.steps if s.id == step_id)


def test_sign_flip_in_the_expansion_is_caught(ex2):
    step = _step(ex2, "expand")
    wrong = sp.Add(e2.t**2 * e2.Norm(e2.d) ** 2, 2 * e2.t * e2.Inner(e2.d, e2.c), e2.Norm(e2.c) ** 2, -e2.r**2)
    assert not ex2.decide(dataclasses.replace(step, chain=step.chain[:-1] + (wrong,))).verified


def test_unit_direction_is_needed(ex2):
    step = _step(ex2, "unit_direction")
    assert not ex2.decide(dataclasses.replace(step, assumptions=())).verified


def test_points_off_the_sphere_for_a_wrong_root(ex2):
    step = _step(ex2, "points_on_sphere")
    a, b, d, c, r, Norm = e2.a, e2.b, e2.d, e2.c, e2.r, e2.Norm
    wrong = sp.ImmutableMatrix([Norm((a + 2 * b) * d - c) ** 2 - r**2, Norm((a - b) * d - c) ** 2 - r**2])
    assert not ex2.decide(dataclasses.replace(step, chain=(wrong, step.chain[1]))).verified


def test_cases_need_their_hypotheses(ex2):
    secant = _step(ex2, "secant")
    assert not ex2.decide(dataclasses.replace(secant, assumptions=(sp.Eq(e2.D, e2.r + e2.delta),))).verified
    miss = _step(ex2, "miss")
    assert not ex2.decide(dataclasses.replace(miss, assumptions=(sp.Eq(e2.r, e2.D + e2.delta),))).verified
    tangent = _step(ex2, "tangent")
    assert not ex2.decide(dataclasses.replace(tangent, assumptions=(e2.D_DEFINED,))).verified


def test_notes_name_the_origin_and_the_task_labels(ex2):
    assert any("o + t·d" in note for note in ex2.notes)
    assert any("Task" in note for note in ex2.notes)
