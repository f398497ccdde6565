"""RaySphere evaluates exercise 2's results exactly: the case from the sign of D² − r², roots, points on the sphere."""

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.sheet.ray_sphere import RaySphere

R = sp.Rational
CENTER, RADIUS = (5, 0, 0), 3


@pytest.mark.parametrize("direction, case, roots", [
    ((1, 0, 0), "secant", (2, 8)),
    ((R(4, 5), R(3, 5), 0), "tangent", (4,)),
    ((R(3, 5), R(4, 5), 0), "miss", ()),
    ((R(12, 13), R(5, 13), 0), "secant", (R(60, 13) - 8 * sp.sqrt(14) / 13, R(60, 13) + 8 * sp.sqrt(14) / 13)),
])
def test_case_and_roots(direction, case, roots):
    ray = RaySphere(direction, CENTER, RADIUS)
    assert ray.case == case
    assert [sp.simplify(t - expected) for t, expected in zip(ray.roots, roots)] == [0] * len(roots)
    assert len(ray.roots) == len(roots)
    assert all(ray.on_sphere) and len(ray.on_sphere) == len(roots)


def test_moving_the_origin_along_the_ray_shifts_t_not_the_points():
    here = RaySphere((1, 0, 0), CENTER, RADIUS)
    behind = RaySphere((1, 0, 0), CENTER, RADIUS, origin=(-2, 0, 0))
    assert [t + 2 for t in here.roots] == list(behind.roots)
    assert here.points == behind.points


@settings(max_examples=25)
@given(st.integers(-20, 20), st.integers(1, 20), st.integers(-9, 9), st.integers(-9, 9), st.integers(1, 6))
def test_points_found_lie_on_the_sphere_and_on_the_ray(m, n, cx, cy, radius):
    direction = (R(n * n - m * m, n * n + m * m), R(2 * m * n, n * n + m * m), 0)  # a rational unit vector
    ray = RaySphere(direction, (cx, cy, 0), radius, origin=(1, -1, 0))
    for t, p in zip(ray.roots, ray.points):
        assert sp.simplify(sum((pi - ci) ** 2 for pi, ci in zip(p, (cx, cy, 0))) - radius**2) == 0
        assert sp.simplify(p[0] - 1 - t * direction[0]) == 0
    assert all(ray.on_sphere)
    assert (ray.case == "miss") == (len(ray.roots) == 0)


@pytest.mark.parametrize("kwargs, message", [
    (dict(direction=(1, 1, 0), center=CENTER, radius=RADIUS), "direction: expected a unit vector"),
    (dict(direction=(1.0, 0, 0), center=CENTER, radius=RADIUS), "direction: expected exact real numbers"),
    (dict(direction=(1, 0), center=CENTER, radius=RADIUS), "direction: expected 3 exact numbers"),
    (dict(direction=(1, 0, 0), center=(5, 0, sp.I), radius=RADIUS), "center: expected exact real numbers"),
    (dict(direction=(1, 0, 0), center=CENTER, radius=-1), "radius: expected a positive number"),
    (dict(direction=(1, 0, 0), center=CENTER, radius=0.5), "radius: expected exact real numbers"),
])
def test_bad_input_is_refused_by_name(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RaySphere(**kwargs)


def test_displays_agree_with_the_values():
    ray = RaySphere((R(4, 5), R(3, 5), 0), CENTER, RADIUS)
    assert repr(ray).splitlines()[0] == "tangent: D² = 9, r² = 9, so D = r"
    assert r"\frac{16}{5}" in ray._repr_markdown_() and "✓" in ray._repr_markdown_()
