"""From a shared origin the direction grid gives brute force's closest hits (same index, same t) on random and
degenerate scenes, in every query; it declines the queries it would serve badly."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.scene import Scene
from derivations.scene import route as scene_module
from derivations.scene.grid import build as direction_grid
from derivations.scene.grid import cells as grid_packets
from derivations.scene.grid import frame as F

from .test_bvh import DTYPES, SCENES, Routed, _brute, _cloud, _same, _weekend

pytestmark = pytest.mark.numba


def _grid(centers, radii, cell_by_cell):
    """The scene whose every query from one origin takes a grid, of any size, cell by cell or ray by ray."""
    return Routed(centers, radii, scene_module.CELLS if cell_by_cell else scene_module.GRID)


def _camera(n, seed=0, origin=(0.0, 0.5, -12.0), towards=(0.0, 0.0, 1.0), spread=0.3):
    """n directions from origin within a cone around ``towards`` (a pinhole camera's, jittered), tilted at random."""
    rng = np.random.default_rng(seed)
    axis = np.asarray(towards, float) / np.linalg.norm(towards)
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    e1 = np.cross(axis, helper) / np.linalg.norm(np.cross(axis, helper))
    lateral = rng.uniform(-spread, spread, (n, 2))
    d = axis + lateral[:, :1] * e1 + lateral[:, 1:] * np.cross(axis, e1)
    return np.asarray(origin, float), d * rng.uniform(0.5, 2.0, (n, 1))  # not unit: the grid must not care


def _agree(grid_scene, brute, o, d, windows=((0.0, np.inf), (11.0, 13.5), (0.0, 12.0))):
    """The grid is built for this query, and every query agrees with brute force."""
    assert direction_grid.build(o, d, grid_scene.centers.astype(d.dtype), grid_scene.radii.astype(d.dtype))
    for need in (("t", "index"), ("hit",)):
        for t_min, t_max in windows:
            a = grid_scene.intersect(o, d, need=need, t_min=t_min, t_max=t_max)
            b = brute.intersect(o, d, need=need, t_min=t_min, t_max=t_max)
            assert _same(a, b, need), (need, t_min, t_max)


def _around(m=120, seed=2):
    """Spheres on every side of the origin (0, 0.5, −12): behind it, beside it across the plane through it, and
    holding it."""
    rng = np.random.default_rng(seed)
    centers = np.asarray([0.0, 0.5, -12.0]) + rng.uniform(-6, 6, (m, 3))
    radii = rng.uniform(0.1, 1.5, m)
    radii[:5] = np.linalg.norm(centers[:5] - [0.0, 0.5, -12.0], axis=1) + rng.uniform(0.1, 2.0, 5)  # origin inside
    return centers, radii


GRID_SCENES = {**SCENES, "around the origin": _around}


@pytest.mark.parametrize("name", GRID_SCENES)
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("cell_by_cell", [False, True])
def test_the_grid_gives_brute_forces_hits(name, dtype, cell_by_cell):
    centers, radii = (x.astype(dtype) for x in GRID_SCENES[name]())
    grid_scene, brute = _grid(centers, radii, cell_by_cell), _brute(centers, radii)
    o, d = (x.astype(dtype) for x in _camera(3000, origin=(0.0, 1.5, -12.0) if name == "one huge sphere"
                                             else (0.0, 0.5, -12.0)))
    _agree(grid_scene, brute, o, d)
    assert 0.01 < np.mean(grid_scene.intersect(o, d).index >= 0)  # the scene is in view


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(64, 400), spread=st.floats(0.01, 2.0),
       dtype=st.sampled_from([np.float32, np.float64]), cell_by_cell=st.booleans())
def test_random_cameras_on_random_clouds(seed, m, spread, dtype, cell_by_cell):
    """Any camera (origin, axis, field of view up to about 127°, directions of any length) on any cloud, ray by ray
    or cell by cell."""
    rng = np.random.default_rng(seed)
    centers, radii = rng.uniform(-4, 4, (m, 3)), rng.uniform(0.01, 0.8, m) ** 2
    brute = _brute(centers.astype(dtype), radii.astype(dtype))
    o, d = _camera(1100, seed=seed % 1000, origin=rng.uniform(-6, 6, 3), towards=rng.normal(size=3), spread=spread)
    _agree(_grid(centers.astype(dtype), radii.astype(dtype), cell_by_cell), brute, o.astype(dtype), d.astype(dtype),
           windows=((0.0, np.inf), (1.0, 4.0)))


def _edge_and_centre_rays(o, centers, radii, per_sphere=24, seed=0):
    """Per sphere: rays at its silhouette (just inside it, all round) and one at its centre, where the grid's
    boxes and distance bounds are tight."""
    rng = np.random.default_rng(seed)
    f = centers - o
    helper = np.where(np.abs(f[:, :1]) < np.abs(f[:, 1:2]), [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = np.cross(f, helper)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(f / np.linalg.norm(f, axis=1, keepdims=True), e1)
    angle = rng.uniform(0, 2 * np.pi, (len(f), per_sphere, 1))
    norm = np.linalg.norm(f, axis=1)[:, None, None]
    r = radii[:, None, None]
    # the tangent point seen from o lies r²/‖f‖ nearer than the centre, r√(‖f‖² − r²)/‖f‖ off the axis
    along, off = norm - r * r / norm, r * np.sqrt(norm**2 - r * r) / norm * (1 - 1e-7)
    unit_f = (f / np.linalg.norm(f, axis=1, keepdims=True))[:, None, :]
    edge = unit_f * along + off * (np.cos(angle) * e1[:, None, :] + np.sin(angle) * e2[:, None, :])
    return np.vstack([edge.reshape(-1, 3), f])


@pytest.mark.parametrize("dtype", DTYPES)
def test_every_sphere_a_ray_hits_is_listed_in_its_cell_below_its_distance(dtype):
    """The grid's promise, pair by pair: a sphere a ray meets at t ≥ 0 is in that ray's cell (as the kernel takes
    it: in float32 for float32 rays), with a distance bound ≤ t·‖d‖, for rays grazing every silhouette and rays at
    every centre."""
    from derivations.kernels.roots import roots
    from derivations.scene.closest import scene_kernel

    cells_of = scene_kernel("robust", dtype.__name__).module.cells_of
    centers, radii = (x.astype(dtype) for x in _cloud(150, seed=9))
    o = np.array([0.3, 0.2, -9.0], dtype)
    d = _edge_and_centre_rays(o.astype(np.float64), centers.astype(np.float64), radii.astype(np.float64))
    d = d.astype(dtype)
    grid = direction_grid.build(o, d, centers, radii)
    assert grid is not None
    t_near, t_far = roots(o, d[:, None, :], centers[None], radii[None])
    t = np.where(t_near >= 0, t_near, t_far)
    met = np.argwhere(t >= 0)
    assert len(met) > len(d) // 2  # most silhouette rays meet their sphere (in float32 some round outside it)
    ray_cells = np.empty(len(d), np.int32)
    cells_of(d.reshape(-1), grid.frame, ray_cells)
    norm = np.linalg.norm(d.astype(np.float64), axis=1)
    for i, j in met:
        cell = ray_cells[i]
        listed = grid.sphere[grid.start[cell]:grid.start[cell + 1]]
        assert j in listed, (i, j)
        assert grid.near[grid.start[cell] + np.flatnonzero(listed == j)[0]] <= t[i, j] * norm[i], (i, j)


def test_a_sphere_in_every_cell_is_bounded_cell_by_cell():
    """A sphere too wide to box (a ground of radius 1000 under the camera) is listed in every cell with that cell's
    own distance bound: rays just inside every corner of every cell meet it no nearer than their cell's bound."""
    from derivations.kernels.roots import roots
    from derivations.scene.grid.frame import cell_of

    centers, radii = _weekend()
    o, d = _camera(3000, origin=(0.0, 1.5, -12.0), towards=(0.0, -0.3, 1.0))
    grid = direction_grid.build(o, d, centers, radii)
    frame = grid.frame
    gu, gv = int(frame[F.CELLS_U]), int(frame[F.CELLS_V])
    cells = np.arange(gu * gv)
    ground = np.flatnonzero(grid.sphere == 0)
    assert np.array_equal(np.searchsorted(grid.start, ground, side="right") - 1, cells)  # in every cell, once
    nearest = np.linalg.norm(centers[0] - o) - radii[0]
    assert np.sum(grid.near[ground] > 2 * nearest) > len(cells) / 2  # its bounds are the cells' own
    corners = []
    for du, dv in ((1e-9, 1e-9), (1 - 1e-9, 1e-9), (1e-9, 1 - 1e-9), (1 - 1e-9, 1 - 1e-9)):
        u = frame[F.U0] + (cells % gu + du) / frame[F.PER_U]
        v = frame[F.V0] + (cells // gu + dv) / frame[F.PER_V]
        corners.append(frame[F.WX:F.WZ + 1] + u[:, None] * frame[F.E1X:F.E1Z + 1] + v[:, None] * frame[F.E2X:F.E2Z + 1])
    rays = np.vstack(corners)
    t_near, t_far = roots(o, rays, centers[0], radii[0])
    met = np.flatnonzero(t_near >= 0)
    assert len(met) > len(rays) / 4
    for i in met:
        cell = cell_of(frame, *rays[i])
        assert cell == cells[i % len(cells)]
        assert grid.near[ground[cell]] <= t_near[i] * np.linalg.norm(rays[i]), i


@pytest.mark.parametrize("dtype", DTYPES)
def test_a_cameras_rays_over_several_blocks_get_brute_forces_hits(dtype):
    """A camera's rays row by row over more than two blocks, the last one partial: cell by cell, each block sorted
    on its own (block boundaries split cells across blocks), gives brute force's hits."""
    centers, radii = (x.astype(dtype) for x in _weekend())
    width = 211
    height = (2 * grid_packets.SORT_BLOCK + 999) // width + 1
    v, u = np.meshgrid(np.linspace(0.15, -0.35, height), np.linspace(-0.4, 0.4, width), indexing="ij")
    o = np.array([0.0, 1.5, -12.0], dtype)
    d = np.stack([u.ravel(), v.ravel(), np.ones(u.size)], axis=1).astype(dtype)
    assert len(d) > 2 * grid_packets.SORT_BLOCK and len(d) % grid_packets.SORT_BLOCK
    scene, brute = _grid(centers, radii, True), _brute(centers, radii)
    grid = direction_grid.build(o, d, centers, radii)
    assert scene_module.choose(len(d), len(radii), shared=True, cells=len(grid.start) - 1) == scene_module.CELLS
    a, b = scene.intersect(o, d), brute.intersect(o, d)
    assert _same(a, b, ("t", "index"))
    assert np.array_equal(scene.intersect(o, d, need=("hit",)).hit, b.index >= 0)
    assert 0.2 < np.mean(a.index == 0) < 0.9 and np.mean(a.index > 0) > 0.05  # the ground and spheres in view


@pytest.mark.parametrize("dtype", DTYPES)
def test_a_block_sorted_by_cell_lists_the_cells_it_meets_each_with_its_rays_in_order(dtype):
    """by_cell lists the cells a block of rays meets, ascending and each once, each holding exactly its rays in
    their order: for a band of a tilted camera's image rows, which crosses the grid's rows (the band's range of
    cell indices far exceeds the cells it meets, and only those are listed); a cell whose list is empty is left
    out, and so are its rays."""
    from derivations.scene.closest import scene_kernel
    from derivations.scene.grid.frame import cell_of

    module = scene_kernel("robust", dtype.__name__).module
    by_cell, cells_of = module.by_cell, module.cells_of
    centers, radii = (x.astype(dtype) for x in _weekend())
    o = np.array([0.0, 1.5, -12.0], dtype)
    v, u = np.meshgrid(np.linspace(0.1, -0.3, 200), np.linspace(-0.4, 0.4, 256), indexing="ij")
    spans = []
    for tilt in (0.0, 0.6):
        d = np.stack([u.ravel() * np.cos(tilt) - v.ravel() * np.sin(tilt),
                      u.ravel() * np.sin(tilt) + v.ravel() * np.cos(tilt), np.ones(u.size)], axis=1).astype(dtype)
        grid = direction_grid.build(o, d, centers, radii)
        band = d[:12 * 256]  # the block: the image's first 12 rows
        k = len(band)
        cell, run, count = np.empty(k, np.int32), np.empty(k + 1, np.int32), np.empty(len(grid.start), np.int64)
        cells, begin, order = np.empty(k, np.int32), np.empty(k + 1, np.int64), np.empty(k, np.int32)
        expected = np.empty(k, np.int32)
        cells_of(band.reshape(-1), grid.frame, expected)
        assert np.mean(expected == [cell_of(grid.frame, *ray) for ray in band.astype(np.float64)]) > 0.99
        none_empty = np.arange(len(grid.start))  # by_cell reads a cell's list only to see whether it is empty
        every_third_empty = np.concatenate([[0], np.cumsum(np.arange(len(grid.start) - 1) % 3 != 0)])
        for start in (none_empty, every_third_empty):
            m = by_cell(band.reshape(-1), grid.frame, start, cell, run, count, cells, begin, order)
            met = np.unique(expected)
            met = met[start[met + 1] > start[met]]
            assert np.array_equal(cells[:m], met) and len(met) > 10
            for g, c in enumerate(met):
                assert np.array_equal(order[begin[g]:begin[g + 1]], np.flatnonzero(expected == c))
            assert begin[m] == np.isin(expected, met).sum()
            spans.append((met[-1] - met[0] + 1) / m)
    assert min(spans) > 4  # the bands cross the grid's rows


@pytest.mark.parametrize("dtype, scale", [*((np.float32, scale) for scale in (1.0, 1e-20, 1e18)), (np.float64, 1e-20),
                                          (np.float64, 1e18), pytest.param(np.float64, 1.0, marks=pytest.mark.slow)])
def test_the_view_holds_every_rays_cell_coordinates(dtype, scale):
    """The grid's rectangle of directions holds every ray's (u, v) as the traversal computes them (in float64, and
    for float32 rays in float32 too), for float32 rays (measured in float32, widened) of lengths in [2⁻⁴⁸, 2⁴⁸]
    and float64 ones of every length; a float32 query of rays longer or shorter gets no grid. The answers are brute
    force's."""
    from derivations.scene.grid.frame import projected

    centers, radii = (x.astype(dtype) for x in _cloud(300))
    o, d = (x.astype(dtype) for x in _camera(3000, seed=4, spread=0.4))
    d = d * dtype(scale)
    grid = direction_grid.build(o, d, centers, radii)
    if dtype == np.float32 and scale != 1.0:
        assert grid is None
    else:
        frame = grid.frame
        inside = [frame[F.U0], frame[F.U0] + frame[F.CELLS_U] / frame[F.PER_U],
                  frame[F.V0], frame[F.V0] + frame[F.CELLS_V] / frame[F.PER_V]]
        for x, y, z in d.astype(np.float64):
            u, v, _ = projected(frame, x, y, z)
            assert inside[0] <= u <= inside[1] and inside[2] <= v <= inside[3]
        if dtype == np.float32:
            f = frame.astype(np.float32)
            x, y, z = d.T
            inverse = np.float32(1.0) / (x * f[F.WX] + y * f[F.WY] + z * f[F.WZ])
            u = (x * f[F.E1X] + y * f[F.E1Y] + z * f[F.E1Z]) * inverse
            v = (x * f[F.E2X] + y * f[F.E2Y] + z * f[F.E2Z]) * inverse
            assert np.all((inside[0] <= u) & (u <= inside[1]) & (inside[2] <= v) & (v <= inside[3]))
    if grid is not None:
        _agree(Scene(centers, radii), _brute(centers, radii), o, d, windows=((0.0, np.inf),))
        return
    with np.errstate(over="ignore", under="ignore"):  # the tree takes it
        hits, brute = Scene(centers, radii).intersect(o, d), _brute(centers, radii).intersect(o, d)
    assert _same(hits, brute, ("t", "index"))


def test_ties_go_to_the_lowest_index():
    """Two copies of one sphere among others: the lower index, as brute force, whichever the grid lists first."""
    centers, radii = _cloud(200, seed=4)
    centers[150], radii[150] = centers[7], radii[7]
    o = np.array([0.0, 0.5, -12.0])
    d = (centers[7] - o) + np.random.default_rng(1).uniform(-0.05, 0.05, (1100, 3))
    hits = Scene(centers, radii).intersect(o, d)
    assert direction_grid.build(o, d, centers, radii) and not np.any(hits.index == 150)
    assert np.mean(hits.index == 7) > 0.5


@pytest.mark.parametrize("cell_by_cell", [False, True])
@pytest.mark.parametrize("dtype", DTYPES)
def test_a_tie_behind_a_nearer_bound_goes_to_the_lower_index(cell_by_cell, dtype):
    """Sphere 1 lists first (its bound ‖f‖ − r = √153 − 5 < 8) but the ray along z meets both at t = 8 exactly:
    sphere 0's, as brute force gives it."""
    centers, radii = np.array([[0.0, 0.0, 10.0], [0.0, 3.0, 12.0]], dtype), np.array([2.0, 5.0], dtype)
    rng = np.random.default_rng(2)
    d = np.vstack([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0] + rng.uniform(-0.3, 0.3, (2000, 3))]).astype(dtype)
    o = np.zeros(3, dtype)
    assert direction_grid.build(o, d, centers, radii)
    hits = _grid(centers, radii, cell_by_cell).intersect(o, d)
    assert hits.index[0] == 0 and hits.t[0] == 8.0
    assert _same(hits, _brute(centers, radii).intersect(o, d), ("t", "index"))


def test_queries_it_would_serve_badly_get_no_grid():
    """Rays all around the origin, lists a ray would read whole (many wide spheres in front), too few rays to pay
    for the build: the tree."""
    centers, radii = _cloud(300)
    rng = np.random.default_rng(3)
    o = np.array([0.0, 0.5, -12.0])
    assert direction_grid.build(o, rng.normal(size=(2000, 3)), centers, radii) is None
    _, d = _camera(2000, origin=o)
    assert direction_grid.build(o, d, centers, radii) is not None
    assert scene_module.grid_declines(1000, len(radii))
    many = _cloud(16 * 2000, seed=5)
    assert direction_grid.build(o, d, *many) is None
    wide = np.tile([0.0, 0.5, 0.0], (300, 1)) + rng.uniform(-1e-3, 1e-3, (300, 3)), np.full(300, 6.0)
    assert direction_grid.build(o, d, *wide) is None


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("bad, message", [(np.nan, "expected finite"), (np.inf, "expected finite"),
                                          (0.0, "expected nonzero"), (1e-30, None), (1e19, None)])
@pytest.mark.parametrize("row", [0, 4999])
def test_a_camera_query_checks_its_directions_as_it_builds_its_grid(dtype, bad, message, row):
    """A query large enough for a grid names a NaN, infinite or zero direction as any query does (its float32
    view pass vouches for rays, else the exact scans decide), and takes a ray too short or too long to square."""
    centers, radii = (x.astype(dtype) for x in _weekend())
    o, d = _camera(5000, seed=2, origin=(0.0, 1.5, -12.0))
    o, d = o.astype(dtype), d.astype(dtype)
    assert direction_grid.build(o, d, centers, radii) is not None
    d[row] = d[row] * bad if bad in (0.0, 1e-30, 1e19) else (1.0, bad, 1.0)
    scene = Scene(centers, radii)
    if message is None:
        with np.errstate(over="ignore", under="ignore"):
            hits = scene.intersect(o, d)
        assert np.array_equal(hits.index, _brute(centers, radii).intersect(o, d).index)
    else:
        with pytest.raises(ValueError, match=f"directions: {message}"):
            scene.intersect(o, d)


@pytest.mark.parametrize("spheres", [8, 16, 63, 200])
def test_a_camera_query_takes_the_grid_from_grid_pairs_tree_or_not(spheres, monkeypatch):
    """A camera's query takes the grid from GRID_FROM spheres and GRID_PAIRS rays × spheres, with brute force's
    hits, whether the scene has a tree (from BVH_FROM spheres) or not; fewer rays sweep every sphere."""
    built = []
    build = direction_grid.build
    monkeypatch.setattr(direction_grid, "build", lambda *args, **kw: built.append(build(*args, **kw)) or built[-1])
    centers, radii = _cloud(spheres, seed=spheres)
    scene = Scene(centers, radii)
    assert (scene.tree is not None) == (spheres >= scene_module.BVH_FROM)
    enough = -(-scene_module.GRID_PAIRS // spheres)
    for n, grid in ((enough - 1, False), (enough, True)):
        o, d = _camera(n, seed=3)
        built.clear()
        hits = scene.intersect(o, d)
        assert (len(built) == 1 and built[0] is not None) == grid
        assert _same(hits, _brute(centers, radii).intersect(o, d), ("t", "index"))


@pytest.mark.parametrize("rays, by_bound", [(20000, True), (1100, False)])
def test_a_grid_is_the_same_on_any_thread_count_and_lists_each_cell_nearest_first(rays, by_bound):
    """A grid of more spheres than a parallel block (a ground in the cells it reaches, spheres behind the camera)
    has the same arrays whichever tasks count and write its entries, each cell's nearest first, ties by index; with
    more entries than SORTED_UPTO per ray, each by index, every bound 0."""
    import numba

    rng = np.random.default_rng(5)
    depth = rng.uniform(-3, 40, 2 * F.PASS_BLOCK + 800)
    centers = np.column_stack([rng.uniform(-0.4, 0.4, (len(depth), 2)) * np.abs(depth)[:, None], depth])
    centers = np.vstack([_weekend()[0][:1], centers + [0.0, 1.5, -12.0]])
    radii = np.concatenate([[1000.0], rng.uniform(0.001, 0.05, len(depth))])
    o, d = _camera(rays, seed=1, origin=(0.0, 1.5, -12.0), towards=(0.0, -0.3, 1.0))
    before = numba.get_num_threads()
    try:
        grids = []
        for threads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS), numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(threads)
            grids.append(direction_grid.build(o, d, centers, radii))
    finally:
        numba.set_num_threads(before)
    for other in grids[1:]:
        assert all(np.array_equal(a, b) for a, b in zip(grids[0], other))
    grid = grids[0]
    assert grid.near.any() == by_bound and 0 < np.sum(grid.sphere == 0) < len(grid.start)  # the ground, once a cell
    cell = np.searchsorted(grid.start, np.arange(len(grid.sphere)), side="right") - 1
    assert np.array_equal(np.lexsort((grid.sphere, grid.near, cell)), np.arange(len(grid.sphere)))


def test_every_thread_count_gives_the_same_hits():
    import numba

    centers, radii = _weekend(seed=3)
    scene = Scene(centers, radii)
    o, d = _camera(20000, seed=6, origin=(0.0, 1.5, -12.0))
    grid = direction_grid.build(o, d, centers, radii)
    cells = len(grid.start) - 1
    assert scene_module.choose(len(d), len(radii), shared=True, cells=cells) == scene_module.CELLS  # cell by cell
    before = numba.get_num_threads()
    try:
        answers = []
        for threads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS), numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(threads)
            answers.append([getattr(scene.intersect(o, d, need=need), field)
                            for need, field in ((("t", "index"), "t"), (("t", "index"), "index"), (("hit",), "hit"))])
    finally:
        numba.set_num_threads(before)
    for other in answers[1:]:
        assert all(np.array_equal(a, b) for a, b in zip(answers[0], other))
