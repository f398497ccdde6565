"""The BVH gives brute force's closest hits (same index, same t) on random and degenerate scenes, in every query."""

import numpy as np
import pytest

from derivations.scene import Scene
from derivations.scene import route as scene_module
from derivations.scene.bvh.build import Tree
from derivations.scene.bvh.slabs import INVERSE32, NEAR32, PACKET
from derivations.scene.route import ROWS_PER_PACKET

pytestmark = pytest.mark.numba
# The dtypes of the tests run for each: float32 by default, as only its queries take the float32 programs, cells,
# view pass and grid build; float64 with -m slow, its routes being run by the unparametrised tests (NumPy's dtype).
DTYPES = [np.float32, pytest.param(np.float64, marks=pytest.mark.slow)]


class Routed:
    """A Scene whose every query is forced to one route (route.choose gives way where a query cannot take it)."""

    def __init__(self, centers, radii, route):
        self.scene, self.route = Scene(centers, radii), route

    def __getattr__(self, name):
        return getattr(self.scene, name)

    def intersect(self, *args, **kwargs):
        return self.scene.intersect(*args, route=self.route, **kwargs)


def _brute(centers, radii):
    """The same scene by brute force: no tree, no grid."""
    return Routed(centers, radii, scene_module.SWEEP)


def _tree(centers, radii):
    """The scene through its tree whatever its size and query (no grid: test_direction_grid.py tests that)."""
    return Routed(centers, radii, scene_module.BVH)


def _rays(n, seed=0, origin=(0.0, 0.5, -12.0)):
    """n directions from origin spread over the scene, and an origin per ray jittered around it."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3)) * [0.35, 0.35, 1.0] + [0.0, 0.0, 1.0]
    o = np.asarray(origin)
    return o, d, o + rng.uniform(-0.3, 0.3, (n, 3))


def _cloud(m, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-4, 4, (m, 3)), rng.uniform(0.05, 0.6, m)


def _weekend(seed=0):
    """A ground sphere of radius 1000 under a grid of small spheres, as in Ray Tracing in One Weekend."""
    rng = np.random.default_rng(seed)
    grid = np.array([(a + 0.9 * rng.uniform(), 0.2, b + 0.9 * rng.uniform()) for a in range(-6, 6)
                     for b in range(-6, 6)])
    centers = np.vstack([[0.0, -1000.0, 0.0], grid, [[0, 1, 0], [-4, 1, 0], [4, 1, 0]]])
    return centers, np.concatenate([[1000.0], np.full(len(grid), 0.2), [1.0, 1.0, 1.0]])


SCENES = {
    "random": lambda: _cloud(300),
    "all equal": lambda: (np.tile([0.3, -0.2, 1.0], (80, 1)), np.full(80, 0.7)),
    "nested": lambda: (np.tile([0.0, 0.0, 2.0], (70, 1)) + np.linspace(0, 1e-3, 70)[:, None], np.linspace(0.1, 3, 70)),
    "coincident centres": lambda: (np.repeat(_cloud(20, 1)[0], 5, axis=0), np.tile([0.1, 0.2, 0.3, 0.4, 0.5], 20)),
    "one huge sphere": _weekend,
}


def _same(a, b, need):
    if need == ("hit",):
        return np.array_equal(a.hit, b.hit)
    return np.array_equal(a.index, b.index) and np.array_equal(a.t, b.t)


@pytest.mark.parametrize("name", SCENES)
@pytest.mark.parametrize("dtype", DTYPES)
def test_the_tree_gives_brute_forces_hits(name, dtype):
    centers, radii = (x.astype(dtype) for x in SCENES[name]())
    tree_scene, brute = _tree(centers, radii), _brute(centers, radii)
    assert tree_scene.tree is not None
    origin, d, own = (x.astype(dtype) for x in _rays(3000, origin=(0.0, 1.5, -12.0) if name == "one huge sphere"
                                                     else (0.0, 0.5, -12.0)))
    for o in (origin, own):
        for need in (("t", "index"), ("hit",)):
            for t_min, t_max in ((0.0, np.inf), (11.0, 13.5)):
                a = tree_scene.intersect(o, d, need=need, t_min=t_min, t_max=t_max)
                b = brute.intersect(o, d, need=need, t_min=t_min, t_max=t_max)
                assert _same(a, b, need), (o.shape, need, t_min, t_max)
                if need == ("t", "index") and t_max == np.inf:
                    assert 0.01 < np.mean(a.index >= 0)  # the scene is in view


@pytest.mark.parametrize("dtype", DTYPES)
def test_rows_computed_where_tested_give_the_tables_hits(dtype):
    """A query with fewer rays than the scene has spheres (per packet, ROWS_PER_PACKET) computes the sphere rows
    it uses where it uses them, instead of the whole table first: the same hits either way."""
    centers, radii = (x.astype(dtype) for x in _weekend(seed=1))
    centers, radii = np.vstack([centers, _cloud(2000, seed=7)[0]]).astype(dtype), np.concatenate(
        [radii, np.full(2000, 0.05)]).astype(dtype)
    tree_scene, brute = _tree(centers, radii), _brute(centers, radii)
    few, many = 2 * PACKET, PACKET * (len(radii) // ROWS_PER_PACKET + 1)
    assert len(radii) > ROWS_PER_PACKET * 2 and len(radii) < ROWS_PER_PACKET * many // PACKET
    origin, d, _ = (x.astype(dtype) for x in _rays(many, seed=8, origin=(0.0, 1.5, -12.0)))
    for rays in (few, many):  # rows where tested; the table
        for need in (("t", "index"), ("hit",)):
            a, b = tree_scene.intersect(origin, d[:rays], need=need), brute.intersect(origin, d[:rays], need=need)
            assert _same(a, b, need), (rays, need)
    assert np.mean(tree_scene.intersect(origin, d[:few]).index >= 0) > 0.1


def test_ties_go_to_the_lowest_index():
    centers, radii = np.tile([0.0, 0.0, 0.0], (100, 1)), np.ones(100)
    hits = Scene(centers, radii).intersect([0.0, 0.0, -5.0], [[0.0, 0.0, 1.0], [0.01, 0.0, 1.0]])
    assert list(hits.index) == [0, 0] and hits.t[0] == 4.0


def test_hit_only_agrees_with_the_t_query_from_inside_and_on_surfaces():
    centers, radii = _cloud(400, seed=3)
    scene = Scene(centers, radii)
    rng = np.random.default_rng(4)
    on_surface = centers[:50] + radii[:50, None] * np.array([1.0, 0.0, 0.0])
    inside = centers[50:100] + 0.1 * radii[50:100, None]
    origins = np.vstack([on_surface, inside])
    d = rng.normal(size=(100, 3))
    for t_min, t_max in ((0.0, np.inf), (0.0, 0.05), (0.5, np.inf)):
        full = scene.intersect(origins, d, t_min=t_min, t_max=t_max)
        hit = scene.intersect(origins, d, need=("hit",), t_min=t_min, t_max=t_max)
        assert np.array_equal(hit.hit, full.index >= 0)


def test_a_subnormal_direction_from_a_box_plane_finds_its_sphere():
    """1/d overflows for a float64 subnormal component; from an origin on a box's plane the slab test would read
    0 · inf = NaN there and skip the box."""
    centers, radii = _cloud(200, seed=3)
    tree_scene, brute = _tree(centers, radii), _brute(centers, radii)
    origin = np.array([float(tree_scene.tree.bounds[0, 0, 0]), 0.25, -6.0])  # on the root's first box's low-x plane
    d = np.ldexp(centers - origin, -1070)  # towards every sphere's centre, every component subnormal
    assert np.all(np.abs(d) < 2.0**-1024)  # so 1/d overflows
    own = origin + np.random.default_rng(4).uniform(-0.01, 0.01, d.shape) * [0, 1, 1]  # x stays on the plane
    for o in (origin, own):
        for need in (("t", "index"), ("hit",)):
            a, b = tree_scene.intersect(o, d, need=need), brute.intersect(o, d, need=need)
            assert _same(a, b, need), (o.shape, need)
    assert np.mean(brute.intersect(origin, d).index >= 0) > 0.9


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_the_float32_slab_test_keeps_edge_rays_and_planes(dtype):
    """From a shared origin the slab test runs in float32: rays with a zero component, with 1/d just inside and
    outside INVERSE32, from an origin on a box's plane or within NEAR32 of one, windows beyond float32's range."""
    centers, radii = _cloud(400, seed=5)
    centers, radii = centers.astype(dtype), radii.astype(dtype)
    tree_scene, brute = _tree(centers, radii), _brute(centers, radii)
    low_x = float(tree_scene.tree.bounds[0, 0, 0])
    towards = centers - [low_x, 0.25, -6.0]
    d = np.vstack([towards * [0, 1, 1], towards * [1, 0, 1], towards * [1, 1, 0]])  # every zero-component case
    edge = towards[:, 2] / np.abs(towards[:, 2])
    for scale in (INVERSE32[0] / 2, INVERSE32[0] * 2, INVERSE32[1] / 2, INVERSE32[1] * 2):
        tilted = towards.copy()
        tilted[:, 0] = edge / scale  # 1/d_x = ±scale: outside INVERSE32 at either end for the first and last
        d = np.vstack([d, tilted])
    d = d.astype(dtype)
    for origin in ([low_x, 0.25, -6.0], [low_x + NEAR32 / 4, 0.25, -6.0], [low_x - NEAR32 / 4, 0.25, -6.0]):
        o = np.asarray(origin, dtype)
        for window in ({}, {"t_min": -3.0, "t_max": 9.0}, {"t_min": -1e300, "t_max": 1e300}):
            for need in (("t", "index"), ("hit",)):
                a, b = tree_scene.intersect(o, d, need=need, **window), brute.intersect(o, d, need=need, **window)
                assert _same(a, b, need), (origin, window, need)
    assert np.sum(brute.intersect(np.asarray([low_x, 0.25, -6.0], dtype), d).index >= 0) > 250  # of 2800 rays


def test_empty_batches():
    scene = Scene(*_cloud(100))
    for origins in (np.zeros(3), np.zeros((0, 3))):
        hits = scene.intersect(origins, np.zeros((0, 3)), need=("hit", "t", "index"))
        assert hits.hit.shape == hits.t.shape == hits.index.shape == (0,)


def test_every_sphere_is_in_one_leaf_or_the_huge_list_and_inside_its_box():
    centers, radii = _weekend()
    tree = Tree.build(centers, radii)
    assert list(tree.huge) == [0]  # the ground sphere stays out of the tree
    slots = np.argwhere(tree.count > 0)
    held = np.concatenate([tree.order[tree.child[n, s]:tree.child[n, s] + tree.count[n, s]] for n, s in slots])
    assert sorted(held) == list(range(1, len(radii)))
    for n, s in slots:
        low, high = tree.bounds[n, :3, s], tree.bounds[n, 3:, s]
        for j in tree.order[tree.child[n, s]:tree.child[n, s] + tree.count[n, s]]:
            assert np.all(low <= centers[j] - radii[j]) and np.all(centers[j] + radii[j] <= high)


def test_each_inner_node_is_reached_once_and_its_box_holds_its_children():
    tree = Tree.build(*_cloud(3000, seed=2))
    inner = np.argwhere((tree.count == 0) & (tree.child >= 0))
    assert sorted(tree.child[n, s] for n, s in inner) == list(range(1, len(tree.child)))
    for n, s in inner:
        node = tree.child[n, s]
        filled = tree.child[node] >= 0
        assert np.all(tree.bounds[n, :3, s, None] <= tree.bounds[node, :3][:, filled])
        assert np.all(tree.bounds[node, 3:][:, filled] <= tree.bounds[n, 3:, s, None])
    assert np.all(tree.bounds[:, :3][tree.child[:, None, :].repeat(3, 1) < 0] == np.inf)  # empty slots: no ray enters
    assert np.mean(tree.child >= 0) > 0.4  # the collapse fills its slots (a leaf holds up to MAX_LEAF spheres)


@pytest.mark.parametrize("tree", [True, False])
def test_every_thread_count_gives_the_same_hits(tree):
    import numba

    centers, radii = _cloud(40, seed=5)
    scene = _tree(centers, radii) if tree else _brute(centers, radii)
    origin, d, own = _rays(5000, seed=6)
    before = numba.get_num_threads()
    try:
        answers = []
        for threads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS), numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(threads)
            answers.append([getattr(scene.intersect(o, d, need=need), field) for o in (origin, own)
                            for need, field in ((("t", "index"), "t"), (("t", "index"), "index"), (("hit",), "hit"))])
    finally:
        numba.set_num_threads(before)
    for other in answers[1:]:
        assert all(np.array_equal(a, b) for a, b in zip(answers[0], other))


def test_the_tree_is_built_by_the_first_query_that_takes_it(monkeypatch):
    built = []
    build = Tree.build
    monkeypatch.setattr(Tree, "build", lambda centers, radii: built.append(len(radii)) or build(centers, radii))
    centers, radii = _cloud(200, 3)
    scene = Scene(centers, radii)
    d = np.random.default_rng(4).normal(size=(500, 3))
    scene.intersect(np.zeros(3), d)  # a small camera query sweeps
    assert built == []
    own = scene.intersect(np.zeros((500, 3)), d)  # rays with an origin each walk the tree
    assert built == [200] and scene.tree is not None
    assert np.array_equal(own.index, scene.intersect(np.zeros(3), d).index)
    scene.intersect(np.ones((500, 3)), d)
    assert built == [200]  # kept
    small = Scene(centers[:10], radii[:10])
    assert small.tree is None
    small.intersect(np.zeros(3), d, route=scene_module.BVH)
    assert built == [200, 10] and small.tree is not None
    assert Scene(centers, radii).tree is not None and built == [200, 10, 200]  # read: built
