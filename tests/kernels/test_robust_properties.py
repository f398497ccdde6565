"""Properties of ``robust`` against exact arithmetic, for random valid rays of every kind the stress regimes name.

For every ray: hit/miss is the exact discriminant's sign; both roots are within 2 ULP of the exact roots (where
those are normal floats); the closest-hit point p = fl(o + fl(t d)) lies within the stated bound of the sphere:

    |‖p − c‖ − r| ≤ 5u·|t|·‖d‖ + 2u·‖p‖,   u = 2⁻²⁴ (float32) or 2⁻⁵³ (float64),

which is what a t within 2 ULP (≤ 4u|t|) plus the two roundings of o + t d allow.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, note, settings
from hypothesis import strategies as st

from derivations.kernels.roots import roots
from derivations.measure.exact import exact_roots, surface_distance
from derivations.measure.metrics import ROBUST_BOUND_ULPS
from derivations.measure.ulp import is_normal
from derivations.scene import Scene
from tests.rays import unit as normalised

pytestmark = pytest.mark.numba

UNIT_ROUNDOFF = {np.float32: 2.0**-24, np.float64: 2.0**-53}
# Rays Hypothesis found where robust float64 broke its promise (see test_robust_regressions.py and
# ``derivations stress``): kept as explicit examples, so that the float64 cases stay checked deterministically.
SECONDARY = (np.array([-9.568909166545138, -16.74559104145399, 16.043109083345485]),
             np.array([-0.5773502691896258, -0.5773502691896258, -0.5773502691896258]), np.array([0.0, 0.0, 17.0]),
             19.31047597009436)
ON_SURFACE_LEAVING = (np.array([-0.6246950475544243, -0.6246950475544243, -0.4685212856658182]),
                      np.array([-0.5773502691896258, -0.5773502691896258, -0.5773502691896258]), np.zeros(3), 1.0)
SETTINGS = settings(max_examples=200, suppress_health_check=[HealthCheck.too_slow])


# Tilted directions whose components stay well away from underflow: the bound assumes no underflow (as error
# bounds of floating-point geometry do); subnormal intermediate products are outside it.
component = st.tuples(st.sampled_from((-1.0, 1.0)), st.floats(0.05, 1)).map(lambda sv: sv[0] * sv[1])
unit = st.tuples(component, component, component).map(normalised)
log_scale = st.floats(-3, 6).map(lambda e: 10.0**e)


@st.composite
def rays(draw):
    """One ray and sphere: ordinary, grazing, inside, on the surface, far, huge or offset, with scaled d."""
    kind = draw(st.sampled_from(("ordinary", "grazing", "inside", "surface", "far", "huge", "offset")))
    r = draw(log_scale) if kind in ("ordinary", "surface", "inside") else draw(st.floats(0.1, 10))
    c = np.array(draw(st.tuples(*[st.floats(-100, 100).filter(lambda x: x == 0 or abs(x) > 1e-6)] * 3)))
    n, w = draw(unit), draw(unit)
    side = np.cross(n, w)
    side = side / np.linalg.norm(side) if np.linalg.norm(side) > 1e-6 else normalised(np.cross(n, [0.3, 0.4, 0.5]))
    if kind == "inside":
        o, d = c + draw(st.floats(0, 0.999)) * r * n, w
    elif kind == "surface":
        o, d = c + r * n, w
    elif kind == "huge":
        r = draw(st.floats(1e3, 6.4e6))
        o = c + (r + draw(st.floats(1e-2, 1))) * n
        d = normalised(-draw(st.floats(0, 1)) * n + side)
    else:
        distance = r * (10.0 ** draw(st.floats(2, 8)) if kind == "far" else draw(st.floats(1.5, 50)))
        o = c + distance * n
        gap = 1 + draw(st.sampled_from((-1, 1))) * draw(st.floats(-7, -1).map(lambda e: 10.0**e)) \
            if kind == "grazing" else draw(st.floats(0, 1.3))
        d = normalised(c + gap * r * side - o)
        if kind == "offset":
            shift = 1e6 * draw(unit)
            o, c = o + shift, c + shift
    d = d * draw(st.floats(-3, 3).map(lambda e: 10.0**e))
    return o, d, c, r


def _in(dtype, ray):
    """The ray's o, d, c, r as arrays of dtype, noted so that a failing example can be replayed."""
    o, d, c, r = (np.asarray(x, dtype=dtype) for x in ray)
    note(f"o, d, c, r = {o.tolist()!r}, {d.tolist()!r}, {c.tolist()!r}, {r.tolist()!r}")
    return o, d, c, r


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@SETTINGS
@given(ray=rays())
@example(ray=SECONDARY)
def test_robust_roots_are_within_bound_and_classify_as_the_exact_sign(dtype, ray):
    o, d, c, r = _in(dtype, ray)
    exact = exact_roots(o, d, c, r)
    t_near, t_far = roots(o, d, c, r, method="robust")
    assert t_near.dtype == dtype
    assert bool(exact.hit) == (not np.isnan(t_near)) == (not np.isnan(t_far))
    if exact.hit:
        for computed, error, truth in zip((t_near, t_far), exact.ulp_error(t_near, t_far),
                                          (exact.t_near, exact.t_far)):
            if is_normal(truth, dtype):
                assert error <= ROBUST_BOUND_ULPS, (float(computed), float(truth), float(error))
            assert np.sign(computed) == np.sign(truth) or truth == 0


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@SETTINGS
@given(ray=rays())
def test_closest_hit_points_lie_on_the_sphere_within_the_stated_bound(dtype, ray):
    o, d, c, r = _in(dtype, ray)
    hits = Scene(c[None], r[None]).intersect(o, d[None], need=("t", "point"))
    exact = exact_roots(o, d, c, r)
    first = exact.t_near if exact.t_near >= 0 else exact.t_far
    assert bool(np.isfinite(hits.t[0])) == bool(exact.hit and first >= 0)
    if np.isfinite(hits.t[0]):
        t, p = float(hits.t[0]), hits.point[0].astype(np.float64)
        u = UNIT_ROUNDOFF[dtype]
        bound = 5 * u * abs(t) * np.linalg.norm(d.astype(np.float64)) + 2 * u * np.linalg.norm(p)
        assert surface_distance(p, c, r) <= bound


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@SETTINGS
@given(ray=rays())
@example(ray=ON_SURFACE_LEAVING)
def test_hit_only_query_agrees_with_the_exact_first_root(dtype, ray):
    o, d, c, r = _in(dtype, ray)
    hit = Scene(c[None], r[None]).intersect(o, d[None], need=("hit",)).hit[0]
    exact = exact_roots(o, d, c, r)
    assert bool(hit) == bool(exact.hit and (exact.t_near >= 0 or exact.t_far >= 0))
