"""Variants: deterministic per seed, distinct notes, excluded cases absent, every step decided, keys recomputed.

The answer keys are recomputed from each variant's parameters by this file's own route: the parameters'
text read by SymPy (our own output, trusted), the formulas written out here, compared at 50 digits.
"""

import pytest
import sympy as sp

from derivations.sheet import variants as module
from derivations.sheet.variants import candidate, variant, variants

SEEDS = range(4)
MANY_SEEDS = range(100, 130)
t = sp.Symbol("t", real=True)


def read(text):
    """Our own output (trusted): a number, vector, matrix or vector/norm in the contract's ASCII, as SymPy values."""
    if text.startswith("[") and "]/" in text:
        vector, _, below = text.rpartition("]/")
        return read(vector + "]") / read(below)
    value = sp.sympify(text.replace("^", "**"), locals={"t": t})
    if isinstance(value, list):
        rows = value if isinstance(value[0], list) else [[e] for e in value]
        return sp.Matrix(rows)
    return value


def close(a, b, digits=50):
    """Two exact values agree to ``digits`` significant digits, entry by entry."""
    a = list(a) if isinstance(a, sp.MatrixBase) else [a]
    b = list(b) if isinstance(b, sp.MatrixBase) else [b]
    assert len(a) == len(b)
    for p, q in zip(a, b):
        p, q = complex(sp.N(p, digits)), complex(sp.N(q, digits))
        assert abs(p - q) <= 1e-40 * (1 + abs(q)), (p, q)


def recomputed(parameters):
    """Every answer from the parameters alone, by the textbook formulas, in plain SymPy arithmetic."""
    x, y, A, o, d, c = (read(parameters[k]) for k in "x y A o d c".split())
    r = read(parameters["r"])
    nx, ny = sp.sqrt(sum(e**2 for e in x)), sp.sqrt(sum(e**2 for e in y))
    inner = sum(p * q for p, q in zip(x, y))
    z = sp.Matrix([x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]])
    nz = sp.sqrt(sum(e**2 for e in z))
    f = o - c
    b = 2 * sum(p * q for p, q in zip(d, f))          # t² + b t + k
    k = sum(e**2 for e in f) - r**2
    disc = b**2 - 4 * k
    keys = {"exercise1.norm_x": nx, "exercise1.norm_y": ny, "exercise1.inner_xy": inner,
            "exercise1.cos_angle": inner / (nx * ny), "exercise1.angle": sp.acos(inner / (nx * ny)),
            "exercise1.z": z, "exercise1.norm_z": nz, "exercise1.z_hat": z / nz, "exercise1.u": A * z / nz,
            "exercise2.quadratic": t**2 + b * t + k, "exercise2.ray_substituted": t**2 + b * t + k,
            "exercise2.discriminant": disc, "exercise2.D_squared": sum(e**2 for e in f) - (b / 2) ** 2}
    sign = sp.sign(sp.nsimplify(disc))
    case = {1: "secant", 0: "tangent", -1: "miss"}[int(sign)]
    if case != "miss":
        keys["exercise2.t_near"] = (-b - sp.sqrt(disc)) / 2
        keys["exercise2.t_far"] = (-b + sp.sqrt(disc)) / 2
    return keys, case


@pytest.fixture(scope="module")
def drawn():
    return {seed: variants(2, seed) for seed in SEEDS}


def test_every_variant_is_all_verified(drawn):
    for found in drawn.values():
        for v in found:
            assert v.all_verified
            assert all(d.unverified == [] for d in v.exercises().values())


def _keys_agree(v):
    keys, case = recomputed(v.parameters)
    assert v.answers["exercise2.case"] == case == v.case
    assert set(v.answers) - {"exercise2.case", "exercise2.sphere_vector_form"} == set(keys)
    for quantity, value in keys.items():
        given = read(v.answers[quantity])
        if quantity in ("exercise2.quadratic", "exercise2.ray_substituted"):
            assert sp.Poly(given - value, t).is_zero, quantity
        else:
            close(given, value)


def test_answer_keys_recomputed_from_the_parameters(drawn):
    for found in drawn.values():
        for v in found:
            _keys_agree(v)


@pytest.mark.slow
def test_answer_keys_and_decisions_for_many_seeds():
    for seed in MANY_SEEDS:
        for v in variants(2, seed):
            assert v.all_verified
            _keys_agree(v)


def test_sphere_vector_form_vanishes_at_the_points_of_the_ray(drawn):
    x, y, z = sp.symbols("x y z")
    for found in drawn.values():
        for v in found:
            form = sp.sympify(v.answers["exercise2.sphere_vector_form"].replace("^", "**"))
            o, d = read(v.parameters["o"]), read(v.parameters["d"])
            for name in ("exercise2.t_near", "exercise2.t_far"):
                if name in v.answers:
                    p = o + read(v.answers[name]) * d
                    close(form.subs({x: p[0], y: p[1], z: p[2]}), 0)


def test_the_same_seed_gives_the_same_variants(drawn):
    again = variants(2, 3)
    assert [v.to_json() for v in again] == [v.to_json() for v in drawn[3]]
    assert [v.id for v in variants(3, 3)][:2] == [v.id for v in drawn[3]]


def test_different_seeds_give_different_variants(drawn):
    notes = [v.note for found in drawn.values() for v in found]
    assert len(set(notes)) == len(notes)


def test_notes_are_distinct_within_a_set():
    found = variants(6, 41)
    assert len({v.note for v in found}) == len(found) == 6
    assert len({v.id for v in found}) == 6


@pytest.mark.parametrize("cases", [("tangent",), ("secant", "miss"), ("miss",)])
def test_excluded_cases_never_occur(cases):
    found = variants(4, 5, cases=cases)
    assert {v.case for v in found} <= set(cases)
    assert all(v.answers["exercise2.case"] in cases for v in found)


def test_a_tangent_is_exact():
    for v in variants(3, 9, cases=("tangent",)):
        keys, case = recomputed(v.parameters)
        assert case == "tangent" and sp.simplify(keys["exercise2.discriminant"]) == 0
        assert v.answers["exercise2.t_near"] == v.answers["exercise2.t_far"]


def test_an_id_finds_its_variant_in_any_process():
    v = variants(1, 12)[0]
    assert variant(v.id) == v and variant(f" {v.id} ").note == v.note


@pytest.mark.parametrize("identifier", ["", "7", "7-", "-1-2", "7-0-1", "x-1", "7-1234567", None, 7])
def test_a_malformed_id_is_refused_with_its_form(identifier):
    with pytest.raises(ValueError, match="variant: expected an id SEED-NUMBER"):
        variant(identifier)


def test_a_rejected_draw_is_no_variant():
    seed, number = next((s, n) for s in range(5) for n in range(50) if candidate(s, n) is None)
    with pytest.raises(ValueError, match="rejected"):
        variant(f"{seed}-{number}")


def test_degenerate_draws_are_rejected():
    for number in range(60):
        v = candidate(2, number)
        if v is None:
            continue
        z = v.x.cross(v.y).applyfunc(sp.expand)
        assert all(e != 0 for e in z) and sp.expand(v.x.dot(v.y)) != 0
        assert any(sp.expand(e) != 0 for e in v.A * z)
        assert all(e != 0 for e in v.d) and v.d.dot(v.c - v.o) > 0


@pytest.mark.parametrize("kwargs, message", [
    ({"count": 0, "seed": 1}, "count"), ({"count": True, "seed": 1}, "count"), ({"count": 10**6, "seed": 1}, "count"),
    ({"count": 2, "seed": -1}, "seed"),
    ({"count": 2, "seed": 1.5}, "seed"), ({"count": 1, "seed": 1, "cases": ("tangents",)}, "cases"),
    ({"count": 1, "seed": 1, "cases": ()}, "cases"),
])
def test_bad_arguments_name_themselves(kwargs, message):
    with pytest.raises(ValueError, match=message):
        variants(**kwargs)


def test_every_direction_is_a_unit_vector_without_zero_entries():
    for a, b, c, n in module.QUADRUPLES:
        assert a * a + b * b + c * c == n * n and 0 < a <= b <= c


def test_plain_text_is_what_the_contract_says():
    assert module.ascii_text(sp.Matrix([sp.sqrt(2), 1, 0])) == "[sqrt(2), 1, 0]"
    assert module.ascii_text(sp.Matrix([[1, 2], [3, 4]])) == "[[1, 2], [3, 4]]"
    assert module.ascii_text(sp.Rational(2, 7)) == "2/7"
    assert module.ascii_text(t**2 - 3) == "t^2 - 3"
