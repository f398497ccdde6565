"""roots() and Scene.intersect(): contracts, closest hit against brute force, and an error for each bad input."""

import numpy as np
import pytest

from derivations import Scene, roots

pytestmark = pytest.mark.numba


def test_roots_broadcast_dtype_and_miss():
    t_near, t_far = roots([0, 0, -5], [[0, 0, 1], [0, 1, 0]], [0, 0, 0], 1)
    assert t_near.dtype == np.float64 and t_near.shape == (2,)
    assert (t_near[0], t_far[0]) == (4.0, 6.0)
    assert np.isnan(t_near[1]) and np.isnan(t_far[1])
    f32 = roots(np.float32([0, 0, -5]), np.float32([0, 0, 1]), np.float32([0, 0, 0]), np.float32(1))
    assert f32[0].dtype == np.float32 and f32[0] == 4


def test_non_contiguous_and_read_only_inputs():
    o = np.zeros((4, 6))[:, ::2]
    o[:, 2] = -5
    d = np.tile([0.0, 0.0, 1.0], (4, 1))
    d.setflags(write=False)
    t_near, _ = roots(o, d, np.zeros(3), np.ones(4))
    assert np.all(t_near == 4)


def _brute(origin, directions, centers, radii):
    t_near, t_far = roots(origin, directions[:, None, :], centers[None], radii[None], method="robust")
    t = np.where(t_near >= 0, t_near, np.where(t_far >= 0, t_far, np.inf))
    return np.min(t, axis=1), np.where(np.isfinite(np.min(t, axis=1)), np.argmin(t, axis=1), -1)


@pytest.fixture(scope="module")
def camera():
    rng = np.random.default_rng(7)
    centers = rng.uniform(-4, 4, (16, 3)) + [0, 0, 10]
    radii = rng.uniform(0.5, 2, 16)
    directions = rng.normal(size=(500, 3)) * [0.3, 0.3, 1] + [0, 0, 1]
    return np.zeros(3), directions, Scene(centers, radii)


def _slow(*methods):
    """Methods as parameters run with -m slow: a plain method's scene loops differ from stable's only in the
    program, which test_generate.py checks in roots(), so stable stands for them by default."""
    return [pytest.param(method, marks=pytest.mark.slow) for method in methods]


@pytest.mark.parametrize("method", [*_slow("textbook"), "stable", "robust"])
def test_closest_hit_matches_brute_force(camera, method):
    origin, directions, scene = camera
    hits = scene.intersect(origin, directions, need=("hit", "t", "index"), method=method)
    t, index = _brute(origin, directions, scene.centers, scene.radii)
    assert np.array_equal(hits.index, index)
    np.testing.assert_allclose(hits.t, t, rtol=1e-9)
    assert np.array_equal(hits.hit, index >= 0) and hits.hit.any() and not hits.hit.all()


def test_hit_only_and_per_ray_origins_agree(camera):
    origin, directions, scene = camera
    hits = scene.intersect(origin, directions, need="hit")
    assert hits.t is None and hits.index is None and hits.point is None
    full = scene.intersect(np.tile(origin, (len(directions), 1)), directions, need=("hit",))
    assert np.array_equal(hits.hit, full.hit)
    assert np.array_equal(hits.hit, scene.intersect(origin, directions).index >= 0)


def test_points_lie_on_their_spheres_and_normals_are_unit(camera):
    origin, directions, scene = camera
    hits = scene.intersect(origin, directions, need=("point", "normal", "index"))
    on = hits.index >= 0
    distance = np.linalg.norm(hits.point[on] - scene.centers[hits.index[on]], axis=1)
    np.testing.assert_allclose(distance, scene.radii[hits.index[on]], rtol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(hits.normal[on], axis=1), 1, rtol=1e-9)
    assert np.isnan(hits.point[~on]).all()


def test_t_range_and_inside_origin():
    scene = Scene([[0, 0, 0]], [1])
    assert scene.intersect([0, 0, 0], [[0, 0, 1]]).t[0] == 1  # inside: the far root
    assert scene.intersect([0, 0, -5], [[0, 0, 1]], t_max=3.0).index[0] == -1
    assert scene.intersect([0, 0, -5], [[0, 0, 1]], t_min=4.5).t[0] == 6


def _one():
    """A scene of one unit sphere at the origin."""
    return Scene(np.zeros((1, 3)), [1.0])


@pytest.mark.parametrize("call, error, message", [
    (lambda: roots([0, 0], [0, 0, 1], [0, 0, 0], 1), ValueError, "origins: expected shape"),
    (lambda: roots([0, 0, 0], [0, 0, 0], [0, 0, 5], 1), ValueError, "directions: expected nonzero"),
    (lambda: roots([0, 0, 0], [0, 0, 1], [0, 0, 5], 0), ValueError, "radii: expected radii > 0"),
    (lambda: roots([0, 0, 0], [0, 0, 1], [0, 0, 5], -1), ValueError, "radii: expected radii > 0"),
    (lambda: roots([0, np.nan, 0], [0, 0, 1], [0, 0, 5], 1), ValueError, "origins: expected finite"),
    (lambda: roots([0, 0, 0], [0, 0, 1], [0, np.inf, 5], 1), ValueError, "centers: expected finite"),
    (lambda: roots(["a", "b", "c"], [0, 0, 1], [0, 0, 5], 1), TypeError, "origins: expected a float32"),
    (lambda: roots(np.zeros((2, 3)), np.ones((3, 3)), [0, 0, 5], 1), ValueError, "do not broadcast"),
    (lambda: roots([0, 0, 0], [0, 0, 1], [0, 0, 5], 1, method="fast"), ValueError, "method: expected"),
    (lambda: Scene(np.zeros((2, 3)), [1.0]), ValueError, "centers, radii: expected shapes"),
    (lambda: _one().intersect(np.zeros((2, 3)), np.ones((3, 3))), ValueError, "origins: expected shape"),
    (lambda: _one().intersect([0, 0, 0], [[0, 0, 1]], need=("colour",)), ValueError, "need: expected"),
    (lambda: _one().intersect([0, 0, 0], [[0, 0, 1]], t_min=2, t_max=1), ValueError, "t_min, t_max"),
])
def test_each_bad_input_gets_its_error(call, error, message):
    with pytest.raises(error, match=message):
        call()


@pytest.mark.parametrize("spheres", [6, 12])  # 12: the branch-free pass over the spheres, 6: the loop alone
@pytest.mark.parametrize("dtype", ["float32", pytest.param("float64", marks=pytest.mark.slow)])
@pytest.mark.parametrize("t_range", [(0.0, np.inf), (0.0, 1.0), (0.5, np.inf)])
def test_hit_only_agrees_with_the_t_query_from_surfaces_and_inside(dtype, t_range, spheres):
    # hit-only decides t_far > 0 by signs when t is in [0, inf) and by roots otherwise; both must match the t query.
    rng = np.random.default_rng(5)
    centers = rng.uniform(-3, 3, (spheres, 3))
    radii = rng.uniform(0.5, 2, spheres)
    on = centers[0] + radii[0] * np.array([0.6, 0.0, 0.8])  # on sphere 0's surface, inside others perhaps
    scene = Scene(centers.astype(dtype), radii.astype(dtype))
    directions = rng.normal(size=(400, 3)).astype(dtype)
    for origin in (on.astype(dtype), centers[1].astype(dtype), np.array([9.0, 9.0, 9.0], dtype)):
        t_query = scene.intersect(origin, directions, need=("t", "index"), t_min=t_range[0], t_max=t_range[1])
        hit = scene.intersect(origin, directions, need=("hit",), t_min=t_range[0], t_max=t_range[1]).hit
        assert np.array_equal(hit, t_query.index >= 0)
        rays = scene.intersect(np.tile(origin, (len(directions), 1)), directions, need=("t", "index"),
                               t_min=t_range[0], t_max=t_range[1])  # ray by ray, against the shared origin's sweep
        assert np.array_equal(rays.index, t_query.index)
        np.testing.assert_allclose(rays.t, t_query.t, rtol=4 * np.finfo(dtype).eps)


@pytest.mark.parametrize("method", [*_slow("textbook", "half_b", "seed"), "stable", "robust"])
def test_an_origin_per_ray_gives_the_shared_origins_answers(camera, method):
    # The two sweeps (per-sphere work shared, or done per ray) run different code for the same rays.
    origin, directions, scene = camera
    shared = scene.intersect(origin, directions, need=("t", "index"), method=method)
    each = scene.intersect(np.tile(origin, (len(directions), 1)), directions, need=("t", "index"), method=method)
    assert np.array_equal(shared.index, each.index)
    np.testing.assert_allclose(shared.t, each.t, rtol=1e-12)
