"""Per-ray t_min and t_max: the same hits, ray by ray, as brute force queried with that ray's own bounds."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations import Scene

pytestmark = pytest.mark.numba


def _scene(dtype):
    rng = np.random.default_rng(11)
    centers = rng.uniform(-4, 4, (12, 3))
    return Scene(centers.astype(dtype), rng.uniform(0.5, 1.5, 12).astype(dtype))


def _rays(seed, n, dtype):
    rng = np.random.default_rng(seed)
    return rng.uniform(-6, 6, (n, 3)).astype(dtype), rng.normal(size=(n, 3)).astype(dtype)


@settings(max_examples=12)
@given(st.sampled_from(["float32", "float64"]), st.integers(0, 2**16), st.booleans())
def test_per_ray_bounds_match_brute_force_ray_by_ray(dtype, seed, shared):
    scene, (origins, directions) = _scene(dtype), _rays(seed, 24, dtype)
    rng = np.random.default_rng(seed + 1)
    t_min = rng.choice([0.0, 0.5, 2.0, 5.0], 24) * rng.uniform(0, 1, 24)
    t_max = np.where(rng.uniform(size=24) < 0.3, np.inf, t_min + rng.uniform(0, 8, 24))
    o = origins[0] if shared else origins
    hits = scene.intersect(o, directions, need=("t", "index"), t_min=t_min, t_max=t_max)
    hit_only = scene.intersect(o, directions, need="hit", t_min=t_min, t_max=t_max).hit
    for i in range(24):
        one = scene.intersect((origins[0] if shared else origins[i])[None], directions[i:i + 1],
                              t_min=t_min[i], t_max=t_max[i], route="brute force")
        assert (hits.index[i], hits.t[i]) == (one.index[0], one.t[0])
        assert hit_only[i] == (one.index[0] >= 0)


def test_a_scalar_and_an_equal_array_agree():
    scene, (origins, directions) = _scene("float64"), _rays(3, 50, "float64")
    scalar = scene.intersect(origins, directions, t_min=0.25, t_max=6.0)
    array = scene.intersect(origins, directions, t_min=np.full(50, 0.25), t_max=np.full(50, 6.0))
    assert np.array_equal(scalar.index, array.index) and np.array_equal(scalar.t, array.t)


@pytest.mark.parametrize("kwargs, message", [
    ({"t_min": np.zeros(3)}, r"t_min: expected a scalar or shape \(2,\)"),
    ({"t_max": np.ones((2, 1))}, r"t_max: expected a scalar or shape \(2,\)"),
    ({"t_max": [1.0, np.nan]}, "t_max: expected numbers, got NaN at ray 1"),
    ({"t_min": float("nan")}, "t_min: expected a number, got NaN"),
    ({"t_min": [0.0, 2.0], "t_max": [1.0, 1.0]}, "t_min, t_max: expected finite t_min ≤ t_max"),
    ({"t_min": [0.0, -np.inf]}, "t_min, t_max: expected finite"),
])
def test_each_bad_bound_gets_its_error(kwargs, message):
    scene = Scene(np.zeros((1, 3)), [1.0])
    with pytest.raises(ValueError, match=message):
        scene.intersect([0, 0, -5], [[0, 0, 1], [0, 1, 0]], **kwargs)
