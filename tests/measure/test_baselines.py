"""The hand-written baselines: right on easy rays, dtype kept, closest hit equal to the exact nearest sphere."""

import numpy as np
import pytest

from derivations.measure import baselines
from derivations.measure.exact import exact_roots
from derivations.measure.metrics import compare, first_hit
from derivations.measure.regimes import generate

pytestmark = pytest.mark.numba


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("function", [baselines.numpy_textbook, baselines.lambdify_textbook,
                                      baselines.numba_stable])
def test_baselines_are_right_on_well_conditioned_rays(function, dtype):
    rays = generate("ordinary", 500, dtype)
    # aim straight at the centres: far from tangent, so every formula is accurate
    directions = (rays.centers - rays.origins).astype(dtype)
    rays = rays._replace(directions=directions)
    t_near, t_far = function(*rays)
    assert t_near.dtype == dtype and t_far.dtype == dtype
    metrics = compare(exact_roots(*rays), t_near, t_far)
    assert metrics["disagreements"] == 0 and metrics["sign_errors"] == 0
    assert metrics["t_near"]["max"] < 64 and metrics["t_far"]["max"] < 64


def test_numba_stable_reports_misses_as_nan():
    t_near, t_far = baselines.numba_stable(np.zeros((1, 3)), np.array([[1.0, 0, 0]]), np.array([[5.0, 2, 0]]),
                                           np.ones(1))
    assert np.isnan(t_near[0]) and np.isnan(t_far[0])


def test_closest_hit_is_the_nearest_exact_first_hit():
    rng = np.random.default_rng(3)
    centers = rng.uniform(-5, 5, (12, 3)) + (0, 0, 20)
    radii = rng.uniform(0.5, 2, 12)
    directions = rng.normal((0, 0, 1), 0.2, (300, 3))
    origin = np.zeros(3)
    t, index = baselines.numba_closest_hit(origin, directions, centers, radii)
    exact = [exact_roots(origin, directions, c, r) for c, r in zip(centers, radii)]
    firsts = np.stack([first_hit(e.t_near, e.t_far) for e in exact], axis=1)
    expected = np.where(np.isfinite(firsts.min(axis=1)), firsts.argmin(axis=1), -1)
    np.testing.assert_array_equal(index, expected)
    hit = index >= 0
    assert 0 < hit.mean() < 1
    np.testing.assert_allclose(t[hit], firsts.min(axis=1)[hit], rtol=1e-12)
    assert np.all(np.isinf(t[~hit]))


def test_closest_hit_takes_an_origin_per_ray_too():
    rng = np.random.default_rng(4)
    centers, radii = rng.uniform(-5, 5, (8, 3)) + (0, 0, 20), rng.uniform(0.5, 2, 8)
    directions = rng.normal((0, 0, 1), 0.2, (200, 3))
    shared = baselines.numba_closest_hit(np.zeros(3), directions, centers, radii)
    each = baselines.numba_closest_hit(np.zeros((200, 3)), directions, centers, radii)
    assert np.array_equal(shared[1], each[1]) and np.array_equal(shared[0], each[0])
    moved = baselines.numba_closest_hit(np.tile([0.0, 0.0, 30.0], (200, 1)), directions, centers, radii)
    assert not np.array_equal(moved[1], shared[1])  # the origins are used, not only the first one
