"""A scene keeps the grid and sphere table of its last camera: a query from the same origin whose rays the grid
covers takes them again, any other gets its own, and every answer is brute force's."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.scene.grid.camera import covers

from .test_bvh import DTYPES, _brute, _cloud, _same, _weekend
from .test_direction_grid import _camera, _grid

pytestmark = pytest.mark.numba
NEEDS = (("t", "index"), ("hit",))


def _answers_as_brute_force(scene, brute, o, d):
    for need in NEEDS:
        assert _same(scene.intersect(o, d, need=need), brute.intersect(o, d, need=need), need), need


@pytest.mark.parametrize("cell_by_cell", [True, False])
@pytest.mark.parametrize("dtype", DTYPES)
def test_a_query_inside_the_last_view_takes_its_grid_and_table(dtype, cell_by_cell):
    centers, radii = (x.astype(dtype) for x in _weekend(seed=4))
    scene, brute = _grid(centers, radii, cell_by_cell), _brute(centers, radii)
    o, wide = (x.astype(dtype) for x in _camera(3000, seed=1, origin=(0.0, 1.5, -12.0), spread=0.35))
    _, narrow = (x.astype(dtype) for x in _camera(5000, seed=2, origin=(0.0, 1.5, -12.0), spread=0.3))
    _answers_as_brute_force(scene, brute, o, wide)
    camera = scene.camera
    assert camera.grid is not None and camera.table.shape[0] == len(radii)
    _answers_as_brute_force(scene, brute, o, narrow)
    assert scene.camera.grid is camera.grid and scene.camera.table is camera.table


@pytest.mark.parametrize("dtype", DTYPES)
def test_rays_past_the_last_view_another_origin_or_dtype_get_their_own(dtype):
    centers, radii = (x.astype(dtype) for x in _weekend(seed=5))
    scene, brute = _grid(centers, radii, False), _brute(centers, radii)
    o, narrow = (x.astype(dtype) for x in _camera(3000, seed=1, origin=(0.0, 1.5, -12.0), spread=0.2))
    _answers_as_brute_force(scene, brute, o, narrow)
    first = scene.camera
    _, wide = (x.astype(dtype) for x in _camera(3000, seed=2, origin=(0.0, 1.5, -12.0), spread=0.3))
    _answers_as_brute_force(scene, brute, o, wide)
    assert scene.camera.grid is not first.grid
    second = scene.camera
    moved = o + dtype(1e-3)
    _answers_as_brute_force(scene, brute, moved, wide)
    assert scene.camera.grid is not second.grid and scene.camera.key != second.key
    if dtype == np.float32:  # float64 rays make the query float64
        _answers_as_brute_force(scene, brute, moved.astype(np.float64), wide.astype(np.float64))
        assert scene.camera.key[0] == np.dtype(np.float64).str and scene.camera.grid is not second.grid


def test_a_lazy_camera_gets_its_table_when_a_query_needs_one():
    """A first query with LAZY_FROM spheres per ray or more keeps no table; a later one with many rays in the same
    view, cell by cell, makes it."""
    centers, radii = _cloud(4200, seed=7)
    centers[:, 2] += 12.0
    scene, brute = _grid(centers, radii, True), _brute(centers, radii)
    o, few = _camera(1050, seed=3, spread=0.35)
    _, many = _camera(20000, seed=4, spread=0.3)
    _answers_as_brute_force(scene, brute, o, few)
    grid = scene.camera.grid
    assert grid is not None and scene.camera.table.shape[0] == 0
    _answers_as_brute_force(scene, brute, o, many)
    assert scene.camera.grid is grid and scene.camera.table.shape[0] == len(radii)


@pytest.mark.parametrize("bad, message", [(np.nan, "finite"), (0.0, "nonzero")])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_a_query_that_would_take_the_last_grid_still_checks_its_directions(bad, message, dtype):
    centers, radii = (x.astype(dtype) for x in _weekend(seed=6))  # float64 spheres would make every query float64
    scene = _grid(centers, radii, False)
    o, d = (x.astype(dtype) for x in _camera(3000, seed=1, origin=(0.0, 1.5, -12.0)))
    scene.intersect(o, d)
    d[17] = bad
    with pytest.raises(ValueError, match=f"directions: expected {message}"):
        scene.intersect(o, d)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**16), spreads=st.tuples(st.floats(0.05, 0.5), st.floats(0.05, 0.5)),
       turn=st.floats(0.0, 0.4))
def test_any_second_camera_from_the_origin_gets_brute_forces_hits(seed, spreads, turn):
    """The second query's rays turned and spread at random against the first's: taken again where covered,
    else a grid of its own; either way brute force's hits."""
    centers, radii = _cloud(200, seed=seed)
    centers[:, 2] += 10.0
    centers, radii = centers.astype(np.float32), radii.astype(np.float32)  # a float32 query, as a camera's
    scene, brute = _grid(centers, radii, False), _brute(centers, radii)
    o, first = _camera(1500, seed=seed, origin=(0.0, 0.0, 0.0), spread=spreads[0])
    _, second = _camera(1500, seed=seed + 1, origin=(0.0, 0.0, 0.0), towards=(np.sin(turn), 0.0, np.cos(turn)),
                        spread=spreads[1])
    first, second = first.astype(np.float32), second.astype(np.float32)
    scene.intersect(o, first)
    kept = scene.camera
    _answers_as_brute_force(scene, brute, o, second)
    if kept is not None and scene.camera is not None and scene.camera.grid is kept.grid:
        assert covers(kept.grid, second)
