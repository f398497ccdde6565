"""Rays walked LANES at a time (bvh/hybrid.py): each lane's slab step is its own ray's (packet_lanes.py against
slab_lanes.py's ``entered_lanes``, bit for bit), and bounce and shadow rays from a camera's neighbouring hits, rays
fanning out of one point, packets with rays the float32 step does not take, packets cut short and rays far apart get
brute force's hits (same index, same t; hit-only: the same hits, a sphere each ray hits), the same for any thread count;
a query takes packets from route.COHERENT_FROM rays, but for a closest-hit query whose packets' origins lie apart."""

import numba
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from derivations.scene import Scene
from derivations.scene import route as routes
from derivations.scene.bvh import ray_order
from derivations.scene.bvh.build import WIDE
from derivations.scene.bvh.packet_lanes import LANES, lanes_within, least_entry, node_lanes
from derivations.scene.bvh.ray_setup import IX, IY, IZ, LO32, QX, QY, QZ, SINGLE_ROWS, WALK_BLOCK, WIDEN
from derivations.scene.bvh.slab_lanes import entered_lanes, lane_widening, takes_lanes
from derivations.scene.closest import closest, scene_kernel
from derivations.scene.float_keys import down32, up32

from .test_bvh import DTYPES, _cloud, _same, _weekend

pytestmark = pytest.mark.numba

LIGHT = np.array([4.0, 12.0, 8.0])


@numba.njit
def _lanes(bounds, single, at, limit, active, filled):
    """node_lanes on node 0 of ``bounds`` with slots ``filled``: (entered, masks, each slot's least_entry,
    entries)."""
    masks, nearest = np.zeros(WIDE, np.int64), np.empty(WIDE, np.float32)
    entries = np.full((WIDE, LANES), np.inf, np.float32)
    entered = node_lanes(bounds, 0, single, at, limit, active, filled, masks, entries)
    for s in range(WIDE):
        nearest[s] = least_entry(entries, s)
    return entered, masks, nearest, entries


@numba.njit
def _own(bounds, near, inverse, offset, lo, best, widen):
    """entered_lanes on node 0 of ``bounds``: (mask, entries)."""
    entries = np.empty(WIDE, np.float32)
    return entered_lanes(bounds, 0, near, inverse, offset, lo, best, widen, entries), entries


@numba.njit
def _within(entries, row, limit):
    return lanes_within(entries, row, limit)


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), spread=st.sampled_from([0.0, 0.01, 1.0, 30.0]),
       at=st.sampled_from([0, LANES, WALK_BLOCK - LANES]), active=st.integers(0, 2**LANES - 1),
       lo=st.sampled_from([0.0, 2.0**-30, 0.5]), best=st.sampled_from([np.inf, 1.0, 10.0, 2.0**40]),
       slots=st.integers(1, WIDE))
def test_each_lane_of_the_packets_step_is_its_own_rays_step(seed, spread, at, active, lo, best, slots):
    rng = np.random.default_rng(seed)
    origins = rng.normal(size=3) * 10 + rng.uniform(-spread, spread, (LANES, 3))
    d = (rng.normal(size=(LANES, 3)) * rng.choice([1e-3, 1.0, 1e3], (LANES, 3))).astype(np.float32)
    assume(np.all(d != 0))
    singles, inverses = origins.astype(np.float32), np.float32(1.0) / d
    assume(all(takes_lanes(tuple(singles[k]), tuple(inverses[k])) for k in range(LANES)))
    offsets = singles * inverses
    t = rng.choice([0.0, 1e-6, 0.3, 1.0, 5.0, 1e3], WIDE) * rng.uniform(0.5, 1.5, WIDE)
    middle = origins[0] + t[:, None] * d[0] + rng.normal(size=(WIDE, 3)) * rng.choice([0.0, 0.1, 1.0, 10.0], (WIDE, 1))
    half = np.abs(rng.normal(size=(WIDE, 3))) * rng.choice([0.0, 1e-7, 0.05, 2.0, 50.0], (WIDE, 1))
    bounds = np.ascontiguousarray(np.concatenate([(middle - half).T, (middle + half).T])[None], np.float32)
    widen = [lane_widening(tuple(origins[k]), tuple(singles[k]), tuple(inverses[k]), tuple(offsets[k]))
             for k in range(LANES)]
    los, bests = rng.choice([lo, 2 * lo + 0.1], LANES), rng.choice([best, best / 2], LANES)
    single = np.full(SINGLE_ROWS * WALK_BLOCK, np.nan, np.float32)
    for row, values in zip((IX, IY, IZ, QX, QY, QZ), (*inverses.T, *offsets.T)):
        single[row + at:row + at + LANES] = values
    single[WIDEN + at:WIDEN + at + LANES] = widen
    single[LO32 + at:LO32 + at + LANES] = [down32(x) for x in los]
    limit = np.array([up32(x) for x in bests], np.float32)
    entered, masks, nearest, entries = _lanes(bounds, single, at, limit, active, (1 << slots) - 1)
    tested = slots + slots % 2  # the pairs of slots the node fills
    for k in range(LANES):
        near = tuple(axis if inverses[k, axis] >= 0 else axis + 3 for axis in range(3))
        own, own_entries = _own(bounds, near, tuple(inverses[k]), tuple(offsets[k]), down32(los[k]), limit[k],
                                widen[k])
        own = own & ((1 << tested) - 1) if (active >> k) & 1 else 0  # a pair past the filled ones is skipped
        for s in range(WIDE):
            assert (masks[s] >> k) & 1 == (own >> s) & 1, (k, s)
            assert entries[s, k] == (own_entries[s] if (own >> s) & 1 else np.inf), (k, s)
    assert entered >> tested == 0
    for s in range(WIDE):
        assert (entered >> s) & 1 == (masks[s] != 0)
        assert nearest[s] == entries[s].min()
        assert _within(entries, s, limit) == sum(1 << k for k in range(LANES) if entries[s, k] <= limit[k])


@pytest.fixture
def packets_first(monkeypatch):
    """Every query through the tree walks its coherent rays as packets first, however few its rays."""
    monkeypatch.setattr(routes, "COHERENT_FROM", 0)


def _camera(width, height, dtype):
    """Rays of a pinhole camera at (13, 2, 3) toward the origin, row by row: neighbours are neighbouring pixels."""
    eye, ahead = np.array([13.0, 2.0, 3.0]), -np.array([13.0, 2.0, 3.0]) / np.linalg.norm([13.0, 2.0, 3.0])
    right = np.cross(ahead, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, ahead)
    x, y = np.meshgrid(np.linspace(-0.15, 0.15, width), np.linspace(0.05, -0.15, height))
    d = ahead + x.reshape(-1, 1) * right + y.reshape(-1, 1) * up
    return np.tile(eye, (len(d), 1)).astype(dtype), d.astype(dtype)


def _hits(scene, width, height):
    """The hits of a camera's rays, in pixel order, with their points, normals and point errors."""
    o, d = _camera(width, height, scene.centers.dtype)
    hits = scene.intersect(o, d, need=("index", "point", "normal", "point_error"))
    kept = hits.index >= 0
    return type(hits)(*(None if f is None else f[kept] for f in hits))


def _shadow_rays(scene, width=96, height=64):
    """Shadow rays (origins, directions, t_max) toward LIGHT from the hits of a camera's rays, in pixel order."""
    return scene.spawn_to(_hits(scene, width, height), LIGHT)


def _bounces(scene, width=96, height=64, seed=0):
    """Diffuse bounce rays (origins, directions) from the hits of a camera's rays, in pixel order: neighbouring
    rays leave neighbouring points."""
    hits = _hits(scene, width, height)
    v = np.random.default_rng(seed).normal(size=hits.normal.shape)
    bounce = (hits.normal + v / np.linalg.norm(v, axis=1, keepdims=True)).astype(scene.centers.dtype)
    return scene.spawn(hits, bounce), bounce


def _together(scene, o):
    """The share of a query's LANES-ray packets whose origins lie within ray_order.APART of the root's side."""
    tree = scene.tree
    filled = (tree.slots[0] >> np.arange(WIDE)) & 1 == 1
    side = max(tree.bounds[0, k + 3, filled].max() - tree.bounds[0, k, filled].min() for k in range(3))
    n = len(o) // LANES * LANES
    packets = o[:n].astype(np.float64).reshape(-1, LANES, 3)
    return np.mean((packets.max(1) - packets.min(1)).max(1) <= ray_order.APART * side)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("window", [{}, {"t_min": 0.01}, {"t_max": 2.0}, "per ray"])
def test_bounce_rays_walked_in_packets_get_brute_forces_hits(dtype, window, packets_first):
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    o, d = _bounces(scene)
    if window == "per ray":
        window = {"t_max": np.random.default_rng(1).choice([0.5, 3.0, np.inf], len(d))}
    assert _together(scene, o) > 0.8
    a = scene.intersect(o, d, **window)
    b = scene.intersect(o, d, route=routes.SWEEP, **window)
    assert _same(a, b, ("t", "index"))
    assert np.mean(a.index == 0) > 0.05 and np.mean(a.index > 0) > 0.05  # the ground and the spheres


@pytest.mark.parametrize("dtype", DTYPES)
def test_rays_fanning_out_of_one_point_get_brute_forces_hits(dtype, packets_first):
    """Every packet together at the root, its rays parting on the way down: nodes few of its rays enter, pushed
    nodes its rays' best t have passed."""
    centers, radii = (x.astype(dtype) for x in _cloud(2000, 3))
    scene = Scene(centers, radii * dtype(0.3))
    rng = np.random.default_rng(4)
    n = 40 * LANES + 7  # a last packet cut short
    o = (rng.uniform(-1e-3, 1e-3, (n, 3)) + [0.5, -0.5, 0.25]).astype(dtype)
    d = rng.normal(size=(n, 3)).astype(dtype)
    assert _together(scene, o) == 1.0
    a = scene.intersect(o, d)
    b = scene.intersect(o, d, route=routes.SWEEP)
    assert _same(a, b, ("t", "index")) and 0.5 < np.mean(a.index >= 0) <= 1


@pytest.mark.parametrize("dtype", DTYPES)
def test_rays_side_by_side_through_one_sphere_get_brute_forces_hits(dtype, packets_first):
    """Nearly parallel rays down onto the One-Weekend scene from above: each packet's rays all keep the ground and
    the same small spheres, so the packet takes their roots side by side (hybrid.SIDE_BY_SIDE and more)."""
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    rng = np.random.default_rng(5)
    n = 24 * LANES
    spots = np.repeat(rng.uniform(-8, 8, (n // LANES, 3)) * [1, 0, 1], LANES, axis=0)  # a packet's rays together
    o = (spots + rng.uniform(-0.02, 0.02, (n, 3)) + [0.0, 30.0, 0.0]).astype(dtype)
    d = (np.array([0.0, -1.0, 0.0]) + rng.normal(size=(n, 3)) * 1e-3).astype(dtype)
    a = scene.intersect(o, d)
    b = scene.intersect(o, d, route=routes.SWEEP)
    assert _same(a, b, ("t", "index")) and np.all(a.index >= 0)


@pytest.mark.parametrize("dtype", DTYPES)
def test_packets_with_rays_the_float32_step_does_not_take_get_brute_forces_hits(dtype, packets_first):
    """Axis-aligned rays and rays with a negative t_min inside packets: walked in float64, the others in lanes."""
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    o, d = _bounces(scene, 48, 32, seed=2)
    rng = np.random.default_rng(3)
    aligned = rng.uniform(size=len(d)) < 0.1
    d[aligned] = np.eye(3, dtype=dtype)[rng.integers(0, 3, aligned.sum())] * rng.choice([-1, 1], (aligned.sum(), 1))
    t_min = np.where(rng.uniform(size=len(d)) < 0.1, -0.5, 0.0)
    a = scene.intersect(o, d, t_min=t_min)
    b = scene.intersect(o, d, t_min=t_min, route=routes.SWEEP)
    assert _same(a, b, ("t", "index"))
    a, b = (scene.intersect(o, d, need="hit", t_min=t_min, route=route) for route in (None, routes.SWEEP))
    assert np.array_equal(a.hit, b.hit)  # hit-only: its walks keep no t, the float64 slabs' rays none either


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("window", [None, {}, {"t_min": 0.01}, {"t_max": 2.0}])
def test_shadow_rays_walked_in_packets_get_brute_forces_hits(dtype, window, packets_first):
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    o, d, t_max = _shadow_rays(scene)
    window = {"t_max": t_max} if window is None else window
    assert _together(scene, o) > 0.8
    a = scene.intersect(o, d, need="hit", **window)
    b = scene.intersect(o, d, need="hit", route=routes.SWEEP, **window)
    assert np.array_equal(a.hit, b.hit) and 0.02 < np.mean(a.hit) < 0.98


@pytest.mark.parametrize("dtype", DTYPES)
def test_rays_far_apart_get_brute_forces_hits_alone_and_in_packets(dtype, packets_first):
    """A closest-hit query of them walks its rays alone; a hit-only one takes its packets all the same."""
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    rng = np.random.default_rng(6)
    far, d = rng.uniform(-6, 6, (500, 3)).astype(dtype), rng.normal(size=(500, 3)).astype(dtype)
    assert _together(scene, far) == 0.0
    assert _same(scene.intersect(far, d), scene.intersect(far, d, route=routes.SWEEP), ("t", "index"))
    assert _same(scene.intersect(far, d, need="hit", t_max=3.0),
                 scene.intersect(far, d, need="hit", t_max=3.0, route=routes.SWEEP), ("hit",))


def test_every_thread_count_gives_a_packets_rays_the_same_hits(packets_first):
    """Closest hits, and a hit-only query's spheres (which depend on its task's rays before each): the same for
    one thread and for every one."""
    scene = Scene(*_weekend())
    o, d = _bounces(scene, 64, 48)
    so, sd, t_max = _shadow_rays(scene)
    kernel, before, answers = scene_kernel("robust", d.dtype), numba.get_num_threads(), []
    try:
        for threads in sorted({1, numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(threads)
            answers.append((scene.intersect(o, d), closest(kernel, so, sd, scene.centers, scene.radii, 0.0, t_max,
                                                           True, scene.tree, route=routes.BVH)[1]))
    finally:
        numba.set_num_threads(before)
    (bounces, spheres), *others = answers
    assert (spheres >= 0).any()
    for other_bounces, other_spheres in others:
        assert _same(bounces, other_bounces, ("t", "index")) and np.array_equal(spheres, other_spheres)


def _packet_calls(monkeypatch, dtype):
    """The rays of each call of the packets' kernel (closest_bvh_hybrid) from here on, as they come."""
    module, calls = scene_kernel("robust", dtype).module, []
    original = module.closest_bvh_hybrid

    def counted(*args):
        calls.append(len(args[1]))
        return original(*args)

    monkeypatch.setattr(module, "closest_bvh_hybrid", counted)
    return calls


def test_a_closest_hit_query_whose_packets_lie_apart_walks_its_rays_alone(monkeypatch):
    """Its packets would walk the nodes of all their rays; a hit-only query's take them all the same."""
    scene = Scene(*_weekend())
    o, d = _bounces(scene, 48, 32)
    scattered = np.random.default_rng(3).permutation(len(d))
    o, d = o[scattered], d[scattered]
    assert _together(scene, o) < 0.5
    calls = _packet_calls(monkeypatch, d.dtype)
    monkeypatch.setattr(routes, "COHERENT_FROM", 0)
    assert _same(scene.intersect(o, d), scene.intersect(o, d, route=routes.SWEEP), ("t", "index")) and calls == []
    monkeypatch.setattr(routes, "ORDERED_FROM", 1 << 62)  # no sort: the packets as the query orders them
    hits = scene.intersect(o, d, need="hit", t_max=2.0)
    assert np.array_equal(hits.hit, scene.intersect(o, d, need="hit", t_max=2.0, route=routes.SWEEP).hit)
    assert calls == [len(d)]


def test_a_large_query_takes_packets_and_a_small_one_walks_alone(monkeypatch):
    scene = Scene(*_weekend())
    o, d = _bounces(scene, 48, 32)
    calls = _packet_calls(monkeypatch, d.dtype)
    small = scene.intersect(o, d)
    assert calls == []
    monkeypatch.setattr(routes, "COHERENT_FROM", len(d))
    assert _same(scene.intersect(o, d), small, ("t", "index")) and calls == [len(d)]
    assert np.array_equal(scene.intersect(o, d, need="hit").hit, small.index >= 0) and calls == [len(d)] * 2


@pytest.mark.parametrize("walk", ["packets", "alone", "in origins' order"])
@pytest.mark.parametrize("bad, message", [((0, np.nan), "origins: expected finite"),
                                          ((0, np.inf), "origins: expected finite"),
                                          ((1, np.nan), "directions: expected finite"),
                                          ((1, 0.0), "directions: expected nonzero")])
def test_a_bad_ray_among_rays_walking_the_tree_gets_its_error(walk, bad, message, monkeypatch):
    # The walk's float32 step takes only finite origins and finite nonzero directions; the rest are checked after.
    scene = Scene(*_weekend())
    o, d, t_max = _shadow_rays(scene)
    if walk == "in origins' order":
        monkeypatch.setattr(routes, "ORDERED_FROM", 0)
        order = np.random.default_rng(2).permutation(len(o))
        o, d, t_max = o[order], d[order], t_max[order]
    monkeypatch.setattr(routes, "COHERENT_FROM", 1 << 62 if walk == "alone" else 0)
    which, value = bad
    rays = [o.copy(), d.copy()]
    rays[which][len(o) // 2] = value if value != value or value == np.inf else (0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=message):
        scene.intersect(*rays, need="hit", t_max=t_max)
    with pytest.raises(ValueError, match=message):
        scene.intersect(*rays)
