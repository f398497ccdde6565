"""Hit-only rays walked eight at a time (bvh/coherent.py): shadow rays from a camera's neighbouring hits go as packets
and get brute force's answers (a sphere each ray hits, none where it hits none); packets that are not coherent are
declined, and a packet past its node steps leaves its open rays to walk alone, to the same answers; a query takes
packets from route.COHERENT_FROM rays."""

import numpy as np
import pytest

from derivations.scene import Scene
from derivations.scene import route as routes
from derivations.scene.bvh.coherent import COHERENT, PACK
from derivations.scene.bvh.ray_setup import SETUP_ROWS, SINGLE_ROWS, WALK_BLOCK
from derivations.scene.closest import closest, scene_kernel
from derivations.scene.sphere_test import UNSETTLED

from .test_bvh import DTYPES, _cloud, _weekend

pytestmark = pytest.mark.numba

LIGHT = np.array([4.0, 12.0, 8.0])


def _camera(width, height, dtype):
    """Rays of a pinhole camera at (13, 2, 3) toward the origin, row by row: neighbours are neighbouring pixels."""
    eye, ahead = np.array([13.0, 2.0, 3.0]), -np.array([13.0, 2.0, 3.0]) / np.linalg.norm([13.0, 2.0, 3.0])
    right = np.cross(ahead, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, ahead)
    x, y = np.meshgrid(np.linspace(-0.15, 0.15, width), np.linspace(0.05, -0.15, height))
    d = ahead + x.reshape(-1, 1) * right + y.reshape(-1, 1) * up
    return np.tile(eye, (len(d), 1)).astype(dtype), d.astype(dtype)


def _shadow_rays(scene, width=96, height=64):
    """Shadow rays (origins, directions, t_max) toward LIGHT from the hits of a camera's rays, in pixel order."""
    o, d = _camera(width, height, scene.centers.dtype)
    hits = scene.intersect(o, d, need=("index", "point", "normal", "point_error"))
    kept = hits.index >= 0
    return scene.spawn_to(type(hits)(*(None if f is None else f[kept] for f in hits)), LIGHT)


def _packets(scene, o, d, t_max):
    """walk_packets on each PACK rays in turn, set up by block_setup (a task of closest_bvh_coherent hands it a
    block): (the bits it left to walk alone per packet, index per ray (-9 where no packet answered), deferred per
    ray: a sphere left to settle.py)."""
    module, tree = scene_kernel("robust", d.dtype).module, scene.tree
    W = module.W
    n = len(d) // PACK * PACK
    index, deferred, best_t = np.full(n, -9, np.int64), np.empty(n, np.int64), np.empty(n, W)
    stack = np.empty(tree.depth * 8 + 2, np.int64)
    first = np.concatenate([[-1], tree.huge]).astype(np.int64)
    best, ints = np.empty(PACK, W), np.empty((2, PACK), np.int64)
    rows, single = np.empty(SETUP_ROWS * WALK_BLOCK, W), np.empty(SINGLE_ROWS * WALK_BLOCK, np.float32)
    marks = np.empty(WALK_BLOCK, np.int64)
    spread = module.packet_spread(tree.bounds, tree.slots, COHERENT)
    lo, hi = np.zeros(1, W), t_max.astype(W)
    alone = []
    for g in range(0, n, PACK):
        module.block_setup(o.reshape(-1), d.reshape(-1), lo, hi, True, scene.centers, scene.radii, tree.huge, True, g,
                           g + PACK, rows, single, marks)
        alone.append(module.walk_packets(o, d, scene.centers, scene.radii, tree.bounds, tree.order, tree.huge,
                                         tree.slots, tree.ref, spread, stack, np.empty(8, np.float32), first, g,
                                         g + PACK, rows, single, best, ints, best_t, index, deferred))
    return np.array(alone), index, deferred


def _hits_sphere(scene, o, d, t_max, index):
    """Whether each ray hits its sphere ``index`` within [0, t_max], by brute force on that sphere alone."""
    out = np.zeros(len(d), bool)
    for j in np.unique(index):
        rays = np.flatnonzero(index == j)
        one = Scene(scene.centers[j:j + 1], scene.radii[j:j + 1])
        out[rays] = one.intersect(o[rays], d[rays], need="hit", t_max=t_max[rays], route=routes.SWEEP).hit
    return out


@pytest.mark.parametrize("dtype", DTYPES)
def test_shadow_rays_of_neighbouring_pixels_walk_as_packets_to_brute_forces_answers(dtype):
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    o, d, t_max = _shadow_rays(scene)
    alone, index, deferred = _packets(scene, o, d, t_max)
    assert np.mean(alone == 0) > 0.6  # most packets walked their rays together
    walked = np.repeat(alone == 0, PACK)
    o, d, t_max = o[:len(walked)][walked], d[:len(walked)][walked], t_max[:len(walked)][walked]
    index, deferred = index[walked], deferred[walked]
    truth = scene.intersect(o, d, need="hit", t_max=t_max, route=routes.SWEEP).hit
    assert not (index >= 0)[~truth].any()  # no hit where brute force finds none
    assert ((index >= 0) | (index == UNSETTLED) | (deferred >= 0))[truth].all()  # a hit, or one for settle.py
    assert (index >= 0).any() and 0.05 < np.mean(truth) < 0.95
    hit = index >= 0
    assert _hits_sphere(scene, o[hit], d[hit], t_max[hit], index[hit]).all()


def test_a_packet_whose_rays_part_ways_is_declined():
    scene = Scene(*_weekend())
    o, d, t_max = _shadow_rays(scene)
    g = PACK * np.flatnonzero(_packets(scene, o, d, t_max)[0] == 0)[0]  # a packet walked together
    o, d, t_max = o[g:g + PACK].copy(), d[g:g + PACK].copy(), t_max[g:g + PACK].copy()
    assert _packets(scene, o, d, t_max)[0][0] == 0
    d[3, 0] = -d[3, 0]  # one ray's x component of the other sign
    assert _packets(scene, o, d, t_max)[0][0] == (1 << PACK) - 1
    d[3, 0], o[5] = -d[3, 0], o[5] + 30.0  # one origin far from the others
    alone, index, _ = _packets(scene, o, d, t_max)
    assert alone[0] == (1 << PACK) - 1 and (index == -9).all()


@pytest.fixture
def packets_first(monkeypatch):
    """Every hit-only query through the tree walks its coherent rays as packets first, however few its rays."""
    monkeypatch.setattr(routes, "COHERENT_FROM", 0)


@pytest.mark.parametrize("dtype", DTYPES)
def test_a_packet_past_its_node_steps_leaves_its_open_rays_to_walk_alone(dtype, packets_first):
    centers, radii = (x.astype(dtype) for x in _cloud(3000, 4))
    scene = Scene(centers, radii * dtype(0.3))
    rng = np.random.default_rng(5)
    o = np.full((64, 3), -8.0) + rng.uniform(0, 0.05, (64, 3))
    d = rng.uniform(0.05, 1.0, (64, 3))  # one sign per axis, directions far apart: a loose interval
    o, d, t_max = o.astype(dtype), d.astype(dtype), np.full(64, 30.0)
    alone, index, _ = _packets(scene, o, d, t_max)
    stopped = np.flatnonzero(alone != 0)  # walked (their rays' answers written), then stopped: not declined
    assert stopped.size and (index.reshape(-1, PACK)[stopped] != -9).all()
    a = scene.intersect(o, d, need="hit", t_max=t_max)
    b = scene.intersect(o, d, need="hit", t_max=t_max, route=routes.SWEEP)
    assert np.array_equal(a.hit, b.hit) and 0 < np.mean(a.hit) < 1


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("window", [None, {}, {"t_min": 0.01}, {"t_max": 2.0}])
def test_coherent_hit_only_queries_get_brute_forces_hits(dtype, window, packets_first):
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    o, d, t_max = _shadow_rays(scene)
    window = {"t_max": t_max} if window is None else window
    a = scene.intersect(o, d, need="hit", **window)
    b = scene.intersect(o, d, need="hit", route=routes.SWEEP, **window)
    assert np.array_equal(a.hit, b.hit) and 0.02 < np.mean(a.hit) < 0.98


def test_a_large_hit_only_query_takes_packets_and_a_small_one_walks_alone(monkeypatch):
    scene = Scene(*_weekend())
    o, d, t_max = _shadow_rays(scene)
    module = scene_kernel("robust", d.dtype).module
    calls = []
    original = module.closest_bvh_coherent

    def counted(*args):
        calls.append(len(args[1]))
        return original(*args)

    monkeypatch.setattr(module, "closest_bvh_coherent", counted)
    small = scene.intersect(o, d, need="hit", t_max=t_max)
    assert calls == []
    monkeypatch.setattr(routes, "COHERENT_FROM", len(d))
    assert np.array_equal(scene.intersect(o, d, need="hit", t_max=t_max).hit, small.hit) and calls == [len(d)]
    scene.intersect(o, d, t_max=t_max)  # a closest-hit query never
    assert calls == [len(d)]


def test_every_thread_count_gives_a_packets_rays_the_same_spheres(packets_first):
    import numba

    scene = Scene(*_weekend())
    o, d, t_max = _shadow_rays(scene)
    before, answers = numba.get_num_threads(), []
    try:
        for threads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS), numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(threads)
            answers.append(closest(scene_kernel("robust", d.dtype), o, d, scene.centers, scene.radii, 0.0, t_max,
                                   True, scene.tree, route=routes.BVH)[1])
    finally:
        numba.set_num_threads(before)
    assert (answers[0] >= 0).any()
    for other in answers[1:]:
        assert np.array_equal(answers[0], other)
