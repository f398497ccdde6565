"""Rays with an origin each walk the tree alone (bvh/walk.py): brute force's hits (same index, same t) on random
clouds and a One-Weekend scene's bounce and shadow rays, per-ray bounds read in the loop as scalar queries give them,
and rays the float32 node step does not take (a zero direction component, a negative t_min, an origin past its
range) walked in float64 to the same hits."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations import roots
from derivations.scene import Scene
from derivations.scene import route as routes
from derivations.scene import scene as scene_module
from derivations.scene.bvh import walk
from derivations.scene.closest import closest, scene_kernel
from derivations.scene.scene import Hits

from .test_bvh import DTYPES, _cloud, _same, _weekend

pytestmark = pytest.mark.numba


def _walked(scene, o, d, need, t_min=0.0, t_max=np.inf):
    """The query walked through the tree ray by ray, whatever its bounds (scalar bounds given as one per ray)."""
    n = len(d)
    t_min, t_max = (np.broadcast_to(np.asarray(b, np.float64), n).copy() for b in (t_min, t_max))
    t, index, _ = closest(scene_kernel("robust", d.dtype), o, d, scene.centers, scene.radii, t_min, t_max,
                          need == ("hit",), scene.tree)
    return Hits(index >= 0, t.astype(d.dtype), index, None, None)


def _both(scene, o, d, need, **bounds):
    """The query walked through the tree and by brute force (the sweep; per-ray bounds by ray_bounds.per_ray)."""
    return _walked(scene, o, d, need, **bounds), scene.intersect(o, d, need=need, route=routes.SWEEP, **bounds)


@pytest.mark.parametrize("dtype", DTYPES)
def test_rays_from_inside_and_around_a_cloud_get_brute_forces_hits(dtype):
    centers, radii = (x.astype(dtype) for x in _cloud(300, 1))
    scene = Scene(centers, radii)
    rng = np.random.default_rng(2)
    o, d = rng.uniform(-6, 6, (2000, 3)).astype(dtype), rng.normal(size=(2000, 3)).astype(dtype)
    for need in (("t", "index"), ("hit",)):
        for window in ({}, {"t_min": 0.5, "t_max": 3.0}, {"t_min": -2.0, "t_max": 4.0}):
            a, b = _both(scene, o, d, need, **window)
            assert _same(a, b, need), (need, window)
    assert 0.2 < np.mean(scene.intersect(o, d).index >= 0) < 0.99


def _bounces_and_shadows(scene, n, seed):
    """Bounce rays (t, index) and shadow rays (toward a light, t_max per ray) from the hits of n rays near a camera."""
    rng = np.random.default_rng(seed)
    origins = np.array([13.0, 2.0, 3.0]) + rng.uniform(-0.2, 0.2, (n, 3))
    d = -origins + rng.normal(size=(n, 3)) * [3.0, 1.0, 3.0]
    dtype = scene.centers.dtype
    hits = scene.intersect(origins.astype(dtype), d.astype(dtype), need=("index", "point", "normal", "point_error"),
                           route=routes.BVH)
    kept = hits.index >= 0
    hits = type(hits)(*(None if f is None else f[kept] for f in hits))
    bounce = (hits.normal + rng.normal(size=hits.normal.shape) * 0.7).astype(dtype)
    return (scene.spawn(hits, bounce), bounce), scene.spawn_to(hits, np.array([4.0, 12.0, 8.0]))


@pytest.mark.parametrize("dtype", DTYPES)
def test_bounce_and_shadow_rays_of_a_weekend_scene_get_brute_forces_hits(dtype):
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    assert list(scene.tree.huge) == [0]
    (o, d), (so, sd, t_max) = _bounces_and_shadows(scene, 3000, 3)
    a, b = _both(scene, o, d, ("t", "index"))
    assert _same(a, b, ("t", "index"))
    assert np.mean(a.index == 0) > 0.05 and np.mean(a.index > 0) > 0.05  # the ground and the spheres
    a, b = _both(scene, so, sd, ("hit",), t_max=t_max)
    assert _same(a, b, ("hit",))
    full = scene.intersect(so, sd, t_max=np.max(t_max), route=routes.SWEEP)
    assert np.array_equal(a.hit, (full.index >= 0) & (full.t <= t_max))
    assert 0.05 < np.mean(a.hit) < 0.95


def _scalar(scene, o, d, t_min, t_max):
    """Each ray alone by brute force with its own scalar bounds: (t, index)."""
    one = [scene.intersect(o[i:i + 1], d[i:i + 1], t_min=float(t_min[i]), t_max=float(t_max[i]),
                           route=routes.BRUTE_FORCE) for i in range(len(d))]
    return np.array([h.t[0] for h in one]), np.array([h.index[0] for h in one])


@pytest.mark.parametrize("dtype", DTYPES)
def test_per_ray_bounds_in_the_loop_are_each_rays_scalar_query(dtype, monkeypatch):
    centers, radii = (x.astype(dtype) for x in _cloud(200, 4))
    scene = Scene(centers, radii)
    rng = np.random.default_rng(5)
    n = 60
    o, d = rng.uniform(-6, 6, (n, 3)).astype(dtype), rng.normal(size=(n, 3)).astype(dtype)
    t_min = rng.choice([0.0, -1.0, 0.5, 2.0], n) * rng.uniform(0, 1, n)
    t_max = np.where(rng.uniform(size=n) < 0.3, np.inf, t_min + rng.uniform(0, 6, n))
    hits = scene.intersect(o, d, t_min=t_min, t_max=t_max, route=routes.BVH)
    t, index = _scalar(scene, o, d, t_min, t_max)
    assert np.array_equal(hits.index, index) and np.array_equal(hits.t, t)
    assert np.array_equal(scene.intersect(o, d, need="hit", t_min=t_min, t_max=t_max).hit, index >= 0)
    assert 0.1 < np.mean(index >= 0) < 0.9
    monkeypatch.setattr(scene_module, "per_ray", None)  # the loop reads them: no scalar queries
    assert np.array_equal(scene.intersect(o, d, t_min=t_min, t_max=t_max).index, index)


@pytest.mark.parametrize("dtype", DTYPES)
def test_a_t_max_per_ray_is_read_in_the_walk_as_each_rays_scalar_query(dtype, monkeypatch):
    """A scalar t_min and a t_max per ray walk (no scalar queries): each ray gets its scalar query's hit, a float32
    t rounded past its own t_max included."""
    centers, radii = (x.astype(dtype) for x in _cloud(200, 4))
    scene = Scene(centers, radii)
    rng = np.random.default_rng(6)
    n = 80
    o, d = rng.uniform(-6, 6, (n, 3)).astype(dtype), rng.normal(size=(n, 3)).astype(dtype)
    first = scene.intersect(o, d)
    just_below = np.where(first.index >= 0, np.nextafter(first.t.astype(np.float64), -np.inf), np.inf)
    wanted = {}
    for t_min, t_max in ((0.0, np.where(rng.uniform(size=n) < 0.3, np.inf, rng.uniform(0, 6, n))),
                         (0.5, np.where(rng.uniform(size=n) < 0.3, np.inf, 0.5 + rng.uniform(0, 6, n))),
                         (0.0, just_below)):
        wanted[t_min, t_max.tobytes()] = _scalar(scene, o, d, np.full(n, t_min), t_max)
    monkeypatch.setattr(scene_module, "per_ray", None)
    for (t_min, key), (t, index) in wanted.items():
        t_max = np.frombuffer(key)
        hits = scene.intersect(o, d, t_min=t_min, t_max=t_max, route=routes.BVH)
        assert np.array_equal(hits.index, index) and np.array_equal(hits.t, t)
        assert np.array_equal(scene.intersect(o, d, need="hit", t_min=t_min, t_max=t_max).hit, index >= 0)
    assert all(0.05 < np.mean(index >= 0) < 0.95 for _, index in list(wanted.values())[:2])
    kept = wanted[0.0, just_below.tobytes()][1] >= 0  # hits whose unrounded root lies below t_max
    assert np.all(first.index[kept] >= 0) and np.sum(kept) < np.sum(first.index >= 0)
    assert (np.sum(kept) > 0) == (dtype == np.float32)  # float32: the float64 root below its rounded t


def test_a_float32_t_rounded_past_its_rays_bound_is_kept_as_by_a_scalar_query():
    """The loops compare the unrounded root with the bounds; a float32 t may round past them. Every route keeps such
    a hit as that ray's scalar query does (per_ray filters in the working type, so its rounds also end)."""
    centers, radii = (x.astype(np.float32) for x in _cloud(100, 6))
    scene = Scene(centers, radii)
    rng = np.random.default_rng(7)
    o, d = rng.uniform(-6, 6, (300, 3)).astype(np.float32), rng.normal(size=(300, 3)).astype(np.float32)
    first = scene.intersect(o, d)
    hit = first.index >= 0
    t32 = first.t.astype(np.float64)
    for t_min, t_max in ((np.zeros(300), np.where(hit, np.nextafter(t32, -np.inf), np.inf)),
                         (np.where(hit, np.nextafter(t32, np.inf), 0.0), np.full(300, np.inf))):
        a, b = _both(scene, o, d, ("t", "index"), t_min=t_min, t_max=t_max)
        assert _same(a, b, ("t", "index"))
        t, index = _scalar(scene, o[:60], d[:60], t_min[:60], t_max[:60])
        assert np.array_equal(a.index[:60], index) and np.array_equal(a.t[:60], t)
    assert np.sum(a.index >= 0) > 10  # some of the float64 roots lay past the float32 t they round to


def _touching():
    """Random spheres, then two that touch at the point (0, 0, 10): rays from there leave two pairs unsettled."""
    rng = np.random.default_rng(8)
    centers, radii = rng.uniform(-6, 6, (80, 3)), rng.uniform(0.2, 1.0, 80)
    return np.vstack([centers, [[0.0, 0.0, 9.0], [0.0, 0.0, 12.0]]]), np.concatenate([radii, [1.0, 2.0]])


def test_deferred_and_unsettled_rays_settle_within_their_own_bounds():
    centers, radii = _touching()
    rng = np.random.default_rng(9)
    j = rng.integers(0, 80, 100)
    normal = rng.normal(size=(100, 3))
    on_surface = centers[j] + radii[j, None] * normal / np.linalg.norm(normal, axis=1, keepdims=True)
    o, d = np.vstack([on_surface, np.tile([0.0, 0.0, 10.0], (100, 1))]), rng.normal(size=(200, 3))
    t_min = rng.choice([0.0, 0.0, 0.5], 200)
    t_max = np.where(rng.uniform(size=200) < 0.5, np.inf, t_min + rng.uniform(0.1, 4, 200))
    near, far = roots(o[:, None, :], d[:, None, :], centers[None], radii[None])
    t = np.where(near >= t_min[:, None], near, far)
    t = np.where((t >= t_min[:, None]) & (t <= t_max[:, None]), t, np.inf)
    index = np.argmin(t, axis=1)  # the first of equal minima: the lower index
    best = t[np.arange(200), index]
    index = np.where(np.isfinite(best), index, -1)
    scene = Scene(centers, radii)
    hits = scene.intersect(o, d, t_min=t_min, t_max=t_max, route=routes.BVH)
    assert np.array_equal(hits.index, index) and np.array_equal(hits.t, np.where(index >= 0, best, np.inf))
    assert np.array_equal(scene.intersect(o, d, need="hit", t_min=t_min, t_max=t_max).hit, index >= 0)


def test_subnormal_directions_with_bounds_per_ray_find_their_spheres():
    """1/d overflows: the ray tests every sphere, within its own bounds."""
    centers, radii = _cloud(200, 3)
    scene = Scene(centers, radii)
    origin = np.array([float(scene.tree.bounds[0, 0, 0]), 0.25, -6.0])  # on the root's first box's low-x plane
    d = np.ldexp(centers - origin, -1070)
    o = origin + np.random.default_rng(4).uniform(-0.01, 0.01, d.shape) * [0, 1, 1]
    t_max = np.where(np.random.default_rng(5).uniform(size=len(d)) < 0.5, np.inf, 1.0)  # t ≈ 2^1070 or none
    for need in (("t", "index"), ("hit",)):
        a, b = _both(scene, o, d, need, t_max=t_max)
        assert _same(a, b, need), need
    assert 0.2 < np.mean(a.hit) < 0.8


@given(blocks=st.integers(1, 5000))
def test_the_tasks_runs_of_blocks_cover_every_block_once_in_order(blocks):
    tasks = walk.task_count(blocks)
    assert tasks == min(blocks, walk.WALK_TASKS)
    runs = [walk.task_blocks(task, tasks, blocks) for task in range(tasks)]
    assert all(first < stop for first, stop in runs)  # tasks ≤ blocks: every run holds a block
    assert [b for first, stop in runs for b in range(first, stop)] == list(range(blocks))
    assert max(stop - first for first, stop in runs) - min(stop - first for first, stop in runs) <= 1


def test_every_task_takes_its_blocks():
    """More blocks than tasks and a last block cut short: every ray is answered."""
    centers, radii = _cloud(100, 10)
    scene = Scene(centers, radii)
    n = walk.WALK_BLOCK * (walk.WALK_TASKS + 3) + 5
    rng = np.random.default_rng(11)
    o, d = rng.uniform(-6, 6, (n, 3)), rng.normal(size=(n, 3))
    a, b = _both(scene, o, d, ("t", "index"))
    assert _same(a, b, ("t", "index"))


@pytest.mark.parametrize("dtype", DTYPES)
def test_rays_the_float32_step_does_not_take_are_walked_in_float64(dtype):
    """Axis-aligned directions (a zero component: no float32 1/d), a negative t_min and a scene scaled past 2⁶² (beyond
    the float32 step's range) walk by float64 slabs, to brute force's hits."""
    centers, radii = (x.astype(dtype) for x in _cloud(300, 12))
    scene = Scene(centers, radii)
    rng = np.random.default_rng(13)
    n = 600
    o = rng.uniform(-6, 6, (n, 3))
    d = np.zeros((n, 3))
    d[np.arange(n), rng.integers(0, 3, n)] = rng.choice([-1.0, 1.0], n)
    d[n // 2:] += rng.normal(size=(n - n // 2, 3)) * (rng.uniform(size=(n - n // 2, 1)) < 0.5)
    o, d = o.astype(dtype), d.astype(dtype)
    for window in ({}, {"t_min": -3.0, "t_max": 5.0}):
        for need in (("t", "index"), ("hit",)):
            a, b = _both(scene, o, d, need, **window)
            assert _same(a, b, need), (need, window)
    assert 0.1 < np.mean(scene.intersect(o, d).index >= 0) < 0.9
    far = Scene(centers * dtype(2.0**70), radii * dtype(2.0**70))
    a, b = _both(far, o * dtype(2.0**70), d, ("t", "index"))
    assert _same(a, b, ("t", "index")) and far.tree.reach > 2.0**62
