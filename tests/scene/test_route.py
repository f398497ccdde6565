"""route.choose: the one place a query's route is decided, by its thresholds, and forced where a query can take it;
route.coherent: which queries walk packets of near rays first."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations.scene import Scene
from derivations.scene import route as r

QUERIES = st.fixed_dictionaries({"rays": st.integers(1, 10**6), "spheres": st.integers(1, 10**5),
                                 "shared": st.booleans(), "tree": st.booleans(),
                                 "cells": st.none() | st.integers(1, 10**4)})


def test_brute_force_takes_one_sphere_ray_by_ray_and_sweeps_more():
    assert r.choose(5000, r.SWEEP_FROM - 1, shared=True) == r.BRUTE_FORCE
    assert r.choose(5000, r.SWEEP_FROM, shared=True) == r.SWEEP
    assert r.choose(5000, 1, shared=False) == r.SWEEP  # rays with an origin each always sweep


def test_a_tree_is_built_from_bvh_from_spheres_and_taken_without_a_grid():
    assert not r.builds_tree(r.BVH_FROM - 1) and r.builds_tree(r.BVH_FROM)
    assert r.builds_tree(2, route=r.BVH) and not r.builds_tree(2, route=r.SWEEP) and r.builds_tree(10**6, route=r.SWEEP)
    assert r.choose(10, 1000, shared=False, tree=True) == r.BVH
    enough = -(-r.GRID_PAIRS // 1000)
    assert r.choose(enough, 1000, shared=True, tree=True) == r.BVH


def test_a_small_query_from_one_origin_sweeps_tree_or_not_and_tries_no_grid():
    camera = {"shared": True, "robust": True, "t_min": 0.0}
    enough = -(-r.GRID_PAIRS // 1000)
    assert r.small(enough - 1, 1000, True) and not r.small(enough, 1000, True) and not r.small(1, 1, False)
    for tree in (True, False):
        assert r.choose(enough - 1, 1000, shared=True, tree=tree) == r.SWEEP
    assert not r.tries_grid(enough - 1, 1000, **camera) and r.tries_grid(enough, 1000, **camera)
    assert r.tries_grid(enough - 1, 1000, route=r.GRID, **camera)
    assert r.choose(enough - 1, 1000, shared=True, tree=True, route=r.BVH) == r.BVH


def test_a_grid_goes_cell_by_cell_from_packet_from_rays_per_cell_with_a_whole_table():
    cells, spheres = 100, 50
    assert r.choose(r.PACKET_FROM * cells - 1, spheres, shared=True, tree=True, cells=cells) == r.GRID
    assert r.choose(r.PACKET_FROM * cells, spheres, shared=True, tree=True, cells=cells) == r.CELLS
    rays = spheres * 10  # many rays per cell, but as many spheres per ray as make the table lazy
    assert r.lazy_table(rays, r.LAZY_FROM * rays)
    assert r.choose(rays, r.LAZY_FROM * rays, shared=True, cells=1) == r.GRID


def test_a_camera_tries_a_grid_from_grid_from_spheres_and_grid_pairs():
    camera = {"shared": True, "robust": True, "t_min": 0.0}
    enough = -(-r.GRID_PAIRS // r.GRID_FROM)
    assert r.tries_grid(enough, r.GRID_FROM, **camera)
    assert not r.tries_grid(10**7, r.GRID_FROM - 1, **camera)
    assert not r.tries_grid(enough - 1, r.GRID_FROM, **camera)
    rays = r.GRID_RAYS_FROM
    assert r.grid_declines(rays - 1, r.GRID_FROM) and not r.tries_grid(rays - 1, 10**6, **camera)
    spheres = rays * r.SPHERES_PER_RAY + 1
    assert r.grid_declines(rays, spheres) and not r.tries_grid(rays, spheres, **camera)


@pytest.mark.parametrize("other", [{"shared": False}, {"robust": False}, {"t_min": -1.0}])
@pytest.mark.parametrize("route", [None, r.GRID, r.CELLS])
def test_no_grid_for_rays_with_an_origin_each_a_plain_method_or_a_negative_t_min(other, route):
    query = {"shared": True, "robust": True, "t_min": 0.0, **other}
    assert not r.tries_grid(10**6, 1000, route=route, **query)


@given(QUERIES, st.sampled_from(r.ROUTES))
def test_a_forced_route_is_taken_where_the_query_can_take_it_else_the_next(query, route):
    """Forced: CELLS where a grid was built (GRID where its table is lazy), GRID where one was, BVH where there is
    a tree, then brute force (ray by ray only from one origin); a grid or a tree is tried only if forced."""
    taken = r.choose(**query, route=route)
    grid, tree = query["cells"] is not None, query["tree"]
    if route in (r.GRID, r.CELLS) and grid:
        whole = not r.lazy_table(query["rays"], query["spheres"])
        assert taken == (r.CELLS if route == r.CELLS and whole else r.GRID)
    elif route in (r.BVH, r.GRID, r.CELLS) and tree:
        assert taken == r.BVH
    else:
        assert taken == (r.BRUTE_FORCE if route == r.BRUTE_FORCE and query["shared"] else r.SWEEP)
    assert r.tries_grid(query["rays"], query["spheres"], shared=True, robust=True, t_min=0.0,
                        route=route) == (route in (r.GRID, r.CELLS))


@given(QUERIES)
def test_unforced_the_route_follows_the_thresholds(query):
    taken = r.choose(**query)
    if query["cells"] is not None:
        assert taken in (r.GRID, r.CELLS)
    elif query["tree"] and not r.small(query["rays"], query["spheres"], query["shared"]):
        assert taken == r.BVH
    else:
        assert taken in (r.BRUTE_FORCE, r.SWEEP) and (taken == r.SWEEP) == (
            not query["shared"] or query["spheres"] >= r.SWEEP_FROM)


def test_an_unknown_route_is_refused_by_name():
    with pytest.raises(ValueError, match="route: expected one of brute force, sweep, bvh, grid, cells"):
        r.choose(10, 10, shared=True, route="fastest")
    with pytest.raises(ValueError, match="route: expected one of"):
        Scene([[0.0, 0.0, 5.0], [1.0, 0.0, 5.0]], [1.0, 1.0]).intersect([0.0, 0.0, 0.0], [[0.0, 0.0, 1.0]],
                                                                       route="bvh tree")


def test_a_query_takes_packets_from_coherent_from_rays():
    assert r.coherent(r.COHERENT_FROM)
    assert not r.coherent(r.COHERENT_FROM - 1)
    assert r.ORDERED_FROM < r.COHERENT_FROM  # a query in its origins' order gains from fewer rays
    assert r.coherent(r.ORDERED_FROM, ordered=True)
    assert not r.coherent(r.ORDERED_FROM - 1, ordered=True)
