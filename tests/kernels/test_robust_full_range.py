"""robust over the whole float range, against the exact oracle: any finite input, subnormals included.

Hit/miss is the exact discriminant's sign; a root that is a normal float is within 2 ULP; a root past the
dtype's largest float is ±inf with its sign; a subnormal root is within one subnormal spacing; the closest-hit and
hit-only queries agree with the exact first root ≥ 0.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, note, settings
from hypothesis import strategies as st

from derivations.kernels.roots import roots
from derivations.measure.exact import exact_roots
from derivations.measure.metrics import ROBUST_BOUND_ULPS
from derivations.measure.ulp import is_normal
from derivations.scene import Scene
from tests.rays import unit as normalised

pytestmark = pytest.mark.numba

SETTINGS = settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
EXPONENTS = {np.float32: (-160, 140), np.float64: (-1100, 1040)}


@st.composite
def scaled_rays(draw, dtype):
    """An ordinary ray aimed near a sphere (hits and misses), then o − c and r scaled by 2**p and d by 2**q, each
    exponent anywhere in (and past) the dtype's range; rounded to dtype, kept when every input is finite, r > 0
    and d ≠ 0."""
    unit = st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1).map(normalised)
    c = np.array(draw(st.tuples(*[st.floats(-10, 10)] * 3)))
    r = draw(st.floats(0.1, 10))
    n, w = draw(unit), draw(unit)
    side = np.cross(n, w)
    assume(np.linalg.norm(side) > 1e-3)
    o = c + r * draw(st.floats(1.5, 30)) * n  # outside: the aimed direction is never zero
    d = normalised(c + draw(st.floats(0, 1.5)) * r * normalised(side) - o) if draw(st.booleans()) else w
    low, high = EXPONENTS[dtype]
    p, q = draw(st.integers(low, high)), draw(st.integers(low, high))
    with np.errstate(over="ignore", under="ignore"):
        ray = tuple(np.asarray(np.ldexp(x, s), dtype=dtype) for x, s in ((o, p), (d, q), (c, p), (r, p)))
    assume(all(np.all(np.isfinite(x)) for x in ray) and ray[3] > 0 and np.any(ray[1] != 0))
    return ray


@st.composite
def raw_rays(draw, dtype):
    """Ten independent finite floats of dtype, subnormals allowed, for o, d, c and r (r > 0, d ≠ 0)."""
    width = 32 if dtype == np.float32 else 64
    value = st.floats(allow_nan=False, allow_infinity=False, allow_subnormal=True, width=width)
    o, d, c = (np.array(draw(st.tuples(value, value, value)), dtype=dtype) for _ in range(3))
    r = np.asarray(abs(draw(value)), dtype=dtype)
    assume(r > 0 and np.any(d != 0))
    return o, d, c, r


def _check_root(computed, truth, error, dtype):
    """One root against the exact one: the promise for where the exact root lies."""
    computed, truth = float(computed), float(truth)
    if np.isinf(truth):
        assert computed == truth
    elif is_normal(truth, dtype):
        assert error <= ROBUST_BOUND_ULPS, (computed, truth, float(error))
    elif truth != 0:  # subnormal
        spacing = float(np.finfo(dtype).smallest_subnormal)
        assert abs(computed - truth) <= spacing, (computed, truth)


def _roots_agree(o, d, c, r, dtype):
    note(f"o, d, c, r = {o.tolist()!r}, {d.tolist()!r}, {c.tolist()!r}, {r.tolist()!r}")
    exact = exact_roots(o, d, c, r)
    t_near, t_far = roots(o, d, c, r)
    assert t_near.dtype == dtype
    assert bool(exact.hit) == (not np.isnan(t_near)) == (not np.isnan(t_far))
    if exact.hit:
        for computed, error, truth in zip((t_near, t_far), exact.ulp_error(t_near, t_far),
                                          (exact.t_near, exact.t_far)):
            _check_root(computed, truth, error, dtype)
    return exact


def _closest_agrees(o, d, c, r, exact):
    scene = Scene(c[None], r[None])
    truth, _, exists = (x.item() for x in exact.first_hit())
    assert bool(scene.intersect(o, d[None], need=("hit",)).hit[0]) == exists
    hits = scene.intersect(o, d[None], need=("t", "index"))
    assert (hits.index[0] >= 0) == exists
    t = float(hits.t[0])
    assert t == truth or abs(t - truth) <= ROBUST_BOUND_ULPS * np.spacing(np.asarray(truth, hits.t.dtype))


@pytest.mark.numba
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@SETTINGS
@given(data=st.data())
def test_roots_and_closest_hit_of_scaled_rays_against_exact(dtype, data):
    o, d, c, r = data.draw(scaled_rays(dtype))
    exact = _roots_agree(o, d, c, r, dtype)
    _closest_agrees(o, d, c, r, exact)


@pytest.mark.numba
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@SETTINGS
@given(data=st.data())
def test_roots_and_closest_hit_of_any_finite_floats_against_exact(dtype, data):
    o, d, c, r = data.draw(raw_rays(dtype))
    exact = _roots_agree(o, d, c, r, dtype)
    _closest_agrees(o, d, c, r, exact)


@pytest.mark.numba
@pytest.mark.parametrize("scale, direction", [(1e150, 1.0), (1e-150, 1.0), (1e-150, 1e-150), (1.0, 1e-160),
                                              (1e300, 1e-10)])
@pytest.mark.parametrize("shared", [True, False])
def test_scenes_of_many_spheres_at_the_ends_of_the_range_give_the_exact_closest_hit(scale, direction, shared):
    """The closest-hit loops of twelve spheres (sweep, hit-only sweep, origins per ray), scaled."""
    rng = np.random.default_rng(14)
    centers, radii = rng.uniform(-10, 10, (12, 3)), rng.uniform(0.5, 3, 12)
    directions = centers[rng.integers(0, 12, 64)] + rng.normal(0, 2, (64, 3)) - [0, 0, -30.0]
    origins = np.array([0, 0, -30.0]) + (0 if shared else rng.normal(0, 1, (64, 3)))
    o, d, c, r = origins * scale, directions * direction, centers * scale, radii * scale
    scene = Scene(c, r)
    hits = scene.intersect(o, d, need=("t", "index"))
    only = scene.intersect(o, d, need=("hit",)).hit
    rays = np.broadcast_to(o, d.shape)
    for i in range(len(d)):
        exact = exact_roots(np.broadcast_to(rays[i], c.shape), np.broadcast_to(d[i], c.shape), c, r)
        t, _, exists = exact.first_hit()
        nearest = float(t.min()) if exists.any() else np.inf
        assert bool(only[i]) == bool(exists.any()) == (hits.index[i] >= 0)
        assert hits.t[i] == nearest or abs(hits.t[i] - nearest) <= ROBUST_BOUND_ULPS * np.spacing(nearest)
