"""Rays taken in their origins' order (bvh/ray_order.py): the order sorts by the Morton code of each origin's cell,
stable within a cell; a hit-only query whose origins lie apart in its own order and whose directions agree in the
origins' takes it, and gets brute force's hits back at its own rays, with bounds per ray; others keep their own."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.scene import Scene
from derivations.scene import route as routes
from derivations.scene.bvh import ray_order
from derivations.scene.bvh.packet_lanes import LANES

from .test_bvh import DTYPES, _weekend
from .test_hybrid import _bounces, _shadow_rays

pytestmark = pytest.mark.numba


def _code(o, i):
    """The Morton code of ray i's origin cell, as the module's docstring defines it, in Python."""
    low, high = o.min(axis=0).astype(np.float64), o.max(axis=0).astype(np.float64)
    cells = [0 if high[a] == low[a] else min(int((float(o[i, a]) - low[a]) * (ray_order.CELLS / (high[a] - low[a]))),
                                             ray_order.CELLS - 1) for a in range(3)]
    return sum(((cells[a] >> b) & 1) << (3 * b + a) for b in range(ray_order.CELL_BITS) for a in range(3))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 300), flat=st.sampled_from([None, 0, 1, 2]),
       repeats=st.booleans(), dtype=st.sampled_from([np.float32, np.float64]))
def test_the_order_sorts_by_cell_and_keeps_each_cells_own_order(seed, n, flat, repeats, dtype):
    rng = np.random.default_rng(seed)
    o = rng.uniform(-50, 50, (n, 3)) * rng.uniform(1e-3, 1e3, 3)
    if flat is not None:  # an axis the origins do not spread along
        o[:, flat] = 7.0
    if repeats:  # origins that coincide
        o = o[rng.integers(0, max(1, n // 4), n)]
    o = o.astype(dtype)
    order = ray_order.origin_order(o)
    assert order.dtype == np.int64 and sorted(order.tolist()) == list(range(n))
    codes = [_code(o, i) for i in order]
    assert all(a < b or (a == b and i < j) for a, b, i, j in zip(codes, codes[1:], order, order[1:]))


def test_the_rays_go_to_the_order_and_their_answers_come_back():
    rng = np.random.default_rng(3)
    n = 257
    o, d = rng.normal(size=(n, 3)).astype(np.float32), rng.normal(size=(n, 3)).astype(np.float32)
    lo, hi = np.zeros(1), rng.uniform(1, 2, n)
    order = rng.permutation(n)
    o2, d2, lo2, hi2 = ray_order.in_order(o, d, lo, hi, order)
    assert np.array_equal(o2, o[order]) and np.array_equal(d2, d[order]) and np.array_equal(hi2, hi[order])
    assert np.array_equal(lo2, lo)  # one bound for every ray stays one
    t, index, deferred = ray_order.put_back(hi2, np.arange(n)[order], -np.arange(n)[order], order)
    assert np.array_equal(t, hi) and np.array_equal(index, np.arange(n)) and np.array_equal(deferred, -np.arange(n))
    t, index, deferred = ray_order.put_back(np.empty(0), np.arange(n)[order], -np.arange(n)[order], order)
    assert t.shape == (0,) and np.array_equal(index, np.arange(n))  # a hit-only query's t: none to put back


def test_apart_and_agree_tell_scattered_shadow_rays_from_near_ones_and_from_bounces():
    scene = Scene(*_weekend())
    spread = ray_order.packet_spread(scene.tree.bounds, scene.tree.slots, ray_order.APART)
    o, d, _ = _shadow_rays(scene)
    assert not ray_order.apart(o, spread)  # a camera's neighbouring hits: near together already
    shuffled = np.random.default_rng(0).permutation(len(d))
    assert ray_order.apart(o[shuffled], spread)
    assert ray_order.agree(d[shuffled], ray_order.origin_order(o[shuffled]))  # toward one light from near points
    bo, bd = _bounces(scene)
    assert not ray_order.agree(bd, ray_order.origin_order(bo))  # diffuse: near points, directions apart
    assert not ray_order.apart(o[:2 * LANES - 1], 0.0) and not ray_order.agree(d[:2 * LANES - 1], np.arange(31))


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("rays", ["shadow", "bounce"])
def test_scattered_hit_only_queries_get_brute_forces_hits_in_either_order(dtype, rays, monkeypatch):
    scene = Scene(*(x.astype(dtype) for x in _weekend()))
    if rays == "shadow":
        o, d, t_max = _shadow_rays(scene)
    else:
        (o, d), t_max = _bounces(scene), np.inf
    shuffled = np.random.default_rng(1).permutation(len(d))
    o, d = o[shuffled], d[shuffled]
    t_max = t_max if np.isscalar(t_max) else t_max[shuffled]
    monkeypatch.setattr(routes, "ORDERED_FROM", 0)
    ordered = []
    origin_order = ray_order.origin_order
    monkeypatch.setattr(ray_order, "origin_order", lambda rows: ordered.append(len(rows)) or origin_order(rows))
    hits = scene.intersect(o, d, need="hit", t_max=t_max)
    assert ordered == [len(d)]  # apart: sorted, then taken in that order only where the directions agree
    expected = scene.intersect(o, d, need="hit", t_max=t_max, route=routes.SWEEP)
    assert np.array_equal(hits.hit, expected.hit) and 0.02 < np.mean(hits.hit) < 0.98


def test_origins_that_are_not_finite_still_get_a_cell():
    # The walk checks the rays it leaves only after the sort, so the sort must order any origins.
    o = np.random.default_rng(3).normal(size=(200, 3))
    o[[5, 17, 90]] = [[np.nan, 0, 0], [np.inf, -np.inf, 1], [np.nan, np.nan, np.nan]]
    assert sorted(ray_order.origin_order(o)) == list(range(len(o)))
    assert sorted(ray_order.origin_order(np.full((40, 3), np.nan))) == list(range(40))
