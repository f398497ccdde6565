"""What a route's loop leaves to robust's later tiers (settle.py) ends as the closest hit of every pair's roots():
rays from a surface defer their own sphere, rays from where two spheres touch are left unsettled, on every route."""

import numpy as np
import pytest

from derivations import roots
from derivations.scene import Scene
from derivations.scene import route as routes
from derivations.scene.closest import _route, scene_kernel
from derivations.scene.sphere_test import UNSETTLED

pytestmark = pytest.mark.numba


def _scene(m=80, seed=0):
    """Random spheres, then two that touch at the point (0, 0, 10)."""
    rng = np.random.default_rng(seed)
    centers, radii = rng.uniform(-6, 6, (m, 3)), rng.uniform(0.2, 1.0, m)
    touching = np.array([[0.0, 0.0, 9.0], [0.0, 0.0, 12.0]])
    return np.vstack([centers, touching]), np.concatenate([radii, [1.0, 2.0]])


def _rays(centers, radii, n, seed=1):
    """n rays (origins, directions): half from points on the random spheres' surfaces, half from the touching
    point, all in random directions."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    j = rng.integers(0, len(radii) - 2, n // 2)
    normal = rng.normal(size=(n // 2, 3))
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    on_surface = centers[j] + radii[j, None] * normal
    return np.vstack([on_surface, np.tile([0.0, 0.0, 10.0], (n - n // 2, 1))]), d


def _reference(o, d, centers, radii, t_min, t_max):
    """(t, index) of the closest root in [t_min, t_max] over every pair, from roots() (float64: the loops' working
    type, so its roots are theirs), ties to the lower index."""
    near, far = roots(o[:, None, :], d[:, None, :], centers[None], radii[None])
    t = np.where(near >= t_min, near, far)
    t = np.where((t >= t_min) & (t <= t_max), t, np.inf)
    index = np.argmin(t, axis=1)  # the first of equal minima: the lower index
    best = t[np.arange(len(t)), index]
    return np.where(np.isfinite(best), best, np.inf), np.where(np.isfinite(best), index, -1)


@pytest.mark.parametrize("route", [routes.SWEEP, routes.BVH])
@pytest.mark.parametrize("t_min, t_max", [(0.0, np.inf), (0.0, 3.0), (0.5, np.inf)])
def test_deferred_and_unsettled_rays_end_as_every_pairs_closest_root(route, t_min, t_max):
    centers, radii = _scene()
    o, d = _rays(centers, radii, 200)
    scene = Scene(centers, radii)
    hits = scene.intersect(o, d, t_min=t_min, t_max=t_max, route=route)
    t, index = _reference(o, d, centers, radii, t_min, t_max)
    assert np.array_equal(hits.index, index)
    assert np.array_equal(hits.t, t)
    hit = scene.intersect(o, d, need="hit", t_min=t_min, t_max=t_max, route=route).hit
    assert np.array_equal(hit, index >= 0)


@pytest.mark.parametrize("route", [routes.SWEEP, routes.BVH])
def test_the_loops_defer_a_surface_rays_sphere_and_leave_a_touching_points_rays_unsettled(route):
    """The test above takes both paths: the loop's own answer has deferred spheres and unsettled rays."""
    centers, radii = _scene()
    o, d = _rays(centers, radii, 200)
    scene = Scene(centers, radii)
    module = scene_kernel("robust", "float64").module
    tree = scene.tree if route == routes.BVH else None
    _, index, deferred, _ = _route(module, o, d, centers, radii, 0.0, np.inf, False, tree, None, route)
    assert np.sum(index[100:] == UNSETTLED) > 50  # from the touching point: two spheres' roots near 0
    assert np.sum((deferred[:100] >= 0) & (index[:100] != UNSETTLED)) > 50  # from a surface: its own sphere


def test_camera_rays_through_the_grid_settle_as_brute_force():
    """A camera at the touching point, its rays through the grid cell by cell and ray by ray."""
    centers, radii = _scene(m=400)
    d = np.random.default_rng(2).normal(size=(4096, 3))
    scene = Scene(centers, radii)
    origin = np.array([0.0, 0.0, 10.0])
    t, index = _reference(np.tile(origin, (len(d), 1)), d, centers, radii, 0.0, np.inf)
    for route in (routes.CELLS, routes.GRID):
        hits = scene.intersect(origin, d, route=route)
        assert np.array_equal(hits.index, index), route
        assert np.array_equal(hits.t, t), route
        assert np.array_equal(scene.intersect(origin, d, need="hit", route=route).hit, index >= 0), route
