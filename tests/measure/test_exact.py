"""Exact ground truth: correctly rounded roots of the float inputs, the exact hit/miss sign, clear input errors."""

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from derivations.measure.exact import exact_roots, surface_distance
from derivations.measure.ulp import FORMATS, round_rational

coordinate = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
vector = st.tuples(coordinate, coordinate, coordinate)
radius = st.floats(1e-3, 1e3)


def _oracle(o, d, c, r, precision):
    """The roots by 6000-bit mpmath arithmetic (enough for subnormal and 1e3 in one ray), rounded to ``precision``
    bits; None on a miss."""
    with mpmath.workprec(6000):
        o, d, c = ([mpmath.mpf(float(x)) for x in v] for v in (o, d, c))
        r = mpmath.mpf(float(r))
        f = [o[i] - c[i] for i in range(3)]
        a = sum(x * x for x in d)
        b = sum(f[i] * d[i] for i in range(3))
        cc = sum(x * x for x in f) - r * r
        disc = b * b - a * cc
        if disc < 0:
            return None
        roots = ((-b - mpmath.sqrt(disc)) / a, (-b + mpmath.sqrt(disc)) / a)
    with mpmath.workprec(precision):
        return tuple(float(+t) for t in roots)


@pytest.mark.parametrize("dtype, precision", [(np.float64, 53), (np.float32, 24)])
@settings(max_examples=150, deadline=None)
@given(o=vector, d=vector, c=vector, r=radius, aim=st.booleans())
def test_roots_are_correctly_rounded(dtype, precision, o, d, c, r, aim):
    if aim:  # make most examples hits: point the ray at the centre, perturbed
        d = tuple(ci - oi + di * 1e-3 for ci, oi, di in zip(c, o, d))
    o, d, c, r = (np.asarray(v, dtype=dtype) for v in (o, d, c, r))
    if not np.any(d):
        return
    exact = exact_roots(o, d, c, r)
    expected = _oracle(o, d, c, r, precision)
    assert bool(exact.hit) == (expected is not None)
    if expected is not None:
        info = np.finfo(dtype)
        # the oracle rounds the mantissa only: compare where the roots are normal numbers of the dtype
        assume(all(t == 0 or info.tiny <= abs(t) <= info.max for t in expected))
        assert (float(exact.t_near), float(exact.t_far)) == expected


def test_tangent_has_sign_zero_and_a_double_root():
    exact = exact_roots([0.0, 0, 0], [1.0, 0, 0], [5.0, 1, 0], 1.0)
    assert exact.discriminant_sign == 0 and exact.hit
    assert exact.t_near == exact.t_far == 5.0


def test_perfect_square_discriminant_gives_exact_rational_roots():
    exact = exact_roots([0.0, 0, 0], [0.0, 3, 0], [0.0, 5, 0], 1.0)  # t = (5 ∓ 1)/3
    assert exact.t_near == float(Fraction(4, 3)) and exact.t_far == 2.0
    assert exact.near_residual == float(Fraction(4, 3) - Fraction(float(Fraction(4, 3))))


def test_miss_decided_by_the_exact_sign_where_floats_cannot_tell():
    # Centre-to-line distance is r·(1 + 2**-60): float64 b² − ac rounds to 0, the exact sign is negative.
    r = 1.0
    gap = 1.0 + 2.0**-52
    exact = exact_roots([0.0, 0, 0], [1.0, 0, 0], [3.0, gap, 0], r)
    assert exact.discriminant_sign == -1 and np.isnan(exact.t_near) and np.isnan(exact.t_far)


def test_origin_on_the_surface_has_root_zero():
    exact = exact_roots([1.0, 0, 0], [-1.0, 0, 0], [0.0, 0, 0], 1.0)
    assert exact.t_near == 0.0 and exact.t_far == 2.0


def test_residual_is_exact_minus_rounded():
    exact = exact_roots([0.0, 0, 0], [1.0, 0, 0], [2.0, 0.5, 0], 1.0)  # roots 2 ∓ √0.75
    true_near = 2 - mpmath.sqrt(mpmath.mpf(3) / 4)
    with mpmath.workprec(200):
        assert float(exact.near_residual) == pytest.approx(float(true_near - mpmath.mpf(float(exact.t_near))),
                                                           rel=1e-9)
    assert abs(exact.near_residual) <= math.ulp(float(exact.t_near)) / 2


def test_float32_inputs_round_to_float32_and_dtype_can_be_chosen():
    args = (np.float32([0, 0, 0]), np.float32([1, 0, 0]), np.float32([3, 0.5, 0]), np.float32(1))
    single = exact_roots(*args)
    double = exact_roots(*args, dtype=np.float64)
    assert single.dtype == np.float32 and double.dtype == np.float64
    assert float(np.float32(single.t_near)) == single.t_near
    assert single.t_near != double.t_near and abs(single.t_near - double.t_near) < 1e-7


def test_broadcasting_and_shapes():
    origins = np.zeros((4, 5, 3))
    exact = exact_roots(origins, [0.0, 0, 1], [[0.0, 0, 10]] * 5, np.arange(1.0, 6.0))
    assert exact.t_near.shape == (4, 5) and exact.discriminant_sign.shape == (4, 5)
    np.testing.assert_array_equal(exact.t_near[0], 10 - np.arange(1.0, 6.0))


def test_ulp_error_counts_floats_between():
    exact = exact_roots([0.0, 0, 0], [1.0, 0, 0], [5.0, 0, 0], 1.0)  # 4 and 6, exactly
    near, far = exact.ulp_error(np.nextafter(4.0, 5.0), np.nextafter(np.nextafter(6.0, 0), 0))
    assert near == pytest.approx(1.0) and far == pytest.approx(2.0)


@pytest.mark.parametrize("args, match", [
    (([0, 0], [1, 0, 0], [5, 0, 0], 1.0), "origins: expected shape"),
    (([0, 0, 0], [0, 0, 0], [5, 0, 0], 1.0), "directions: expected non-zero"),
    (([0, 0, 0], [1, 0, 0], [5, 0, 0], 0.0), "radii: expected positive"),
    (([0, 0, np.nan], [1, 0, 0], [5, 0, 0], 1.0), "origins: expected finite"),
    (([0, 0, 0], [1, 0, 0], [5, 0, np.inf], 1.0), "centers: expected finite"),
    (([[0, 0, 0]] * 2, [[1, 0, 0]] * 3, [5, 0, 0], 1.0), "do not broadcast"),
])
def test_bad_input_is_named(args, match):
    with pytest.raises(ValueError, match=match):
        exact_roots(*args)


def test_non_numeric_input_is_a_type_error():
    with pytest.raises(TypeError, match="radii: expected real numbers"):
        exact_roots([0, 0, 0], [1, 0, 0], [5, 0, 0], "one")
    with pytest.raises(TypeError, match="origins: expected real numbers of at most 64 bits"):
        exact_roots(np.zeros(3, dtype=np.longdouble), [1, 0, 0], [5, 0, 0], 1.0)
    with pytest.raises(TypeError, match="dtype: expected float32 or float64"):
        exact_roots([0, 0, 0], [1, 0, 0], [5, 0, 0], 1.0, dtype=np.float16)


def test_surface_distance_is_exact_where_floats_cancel():
    # p = (1 + 2**-40, 0, 0) on the unit sphere at the origin: distance 2**-40 (floats would give 0 or noise).
    p = [1.0 + 2.0**-40, 0.0, 0.0]
    assert surface_distance(p, [0.0, 0, 0], 1.0) == pytest.approx(2.0**-40, rel=1e-12)
    far = surface_distance([[3.0, 4, 0], [0, 0, 1]], [0.0, 0, 0], [4.0, 1.0])
    np.testing.assert_allclose(far, [1.0, 0.0])


@pytest.mark.parametrize("dtype, precision", [(np.float64, 53), (np.float32, 24)])
def test_exact_matches_the_oracle_on_every_stress_regime(dtype, precision):
    from derivations.measure.regimes import REGIMES, generate

    for name in REGIMES:
        rays = generate(name, 20, dtype, seed=7)
        exact = exact_roots(*rays)
        for i in range(20):
            expected = _oracle(*(a[i] for a in rays), precision)
            assert bool(exact.hit[i]) == (expected is not None), (name, i)
            if expected is not None:
                assert (float(exact.t_near[i]), float(exact.t_far[i])) == expected, (name, i)


def _rounded(x, fmt):
    """An mpmath number rounded once to ``fmt`` (subnormals and overflow included), through its exact ratio."""
    negative, man, exp, _ = x._mpf_
    n, d = (man << exp, 1) if exp >= 0 else (man, 1 << -exp)
    return round_rational(-n if negative else n, d, fmt)


full_range = st.floats(allow_nan=False, allow_infinity=False, allow_subnormal=True)


@settings(max_examples=150, deadline=None, derandomize=True, database=None)
@given(o=st.tuples(full_range, full_range, full_range), c=st.tuples(full_range, full_range, full_range),
       r=full_range.map(abs), towards=st.booleans(), d=st.tuples(full_range, full_range, full_range))
def test_roots_are_right_over_the_whole_float64_range(o, c, r, towards, d):
    """Against 12000-bit mpmath (exact for any three float64 vectors): signs, overflow to ±inf, subnormals."""
    if towards:  # aim at the centre, so that many examples hit
        with np.errstate(over="ignore", invalid="ignore"):
            d = tuple(np.subtract(c, o) * np.ldexp(1.0, -2))
    assume(r > 0 and np.all(np.isfinite(d)) and np.any(np.asarray(d) != 0))
    exact = exact_roots(np.array(o), np.array(d), np.array(c), r)
    with mpmath.workprec(12000):
        f = [mpmath.mpf(oi) - mpmath.mpf(ci) for oi, ci in zip(o, c)]
        dd = [mpmath.mpf(x) for x in d]
        a, b = sum(x * x for x in dd), sum(x * y for x, y in zip(f, dd))
        disc = b * b - a * (sum(x * x for x in f) - mpmath.mpf(r) ** 2)
        assert int(exact.discriminant_sign) == (disc > 0) - (disc < 0)
        if disc < 0:
            return
        for t, rounded, sign in zip(((-b - mpmath.sqrt(disc)) / a, (-b + mpmath.sqrt(disc)) / a),
                                    (exact.t_near, exact.t_far), (exact.near_sign, exact.far_sign)):
            assert float(rounded) == _rounded(t, FORMATS["float64"]) and int(sign) == (t > 0) - (t < 0)
