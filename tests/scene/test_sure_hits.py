"""A hit-only query stops at a sphere whose root lies certainly inside a ray's own [t_min, t_max]
(sphere_test.root_inside) without taking the root: its hits must be the t query's with the same bounds, for bounds
a hair inside or outside a near or a far root, by every route that takes rays with their own origins (packets,
rays alone through the tree, the sweep)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.scene import Scene
from derivations.scene import route as routes
from derivations.scene.bvh.packet_lanes import LANES

pytestmark = pytest.mark.numba

NUDGES = np.array([-2.0**-18, -2.0**-21, -2.0**-24, -2.0**-30, -2.0**-45, 0.0, 2.0**-45, 2.0**-30, 2.0**-24,
                   2.0**-21, 2.0**-18])  # relative moves of a bound off a root
WALKS = {"packets": 0, "alone": 1 << 62}  # route.COHERENT_FROM for the tree's route


def _rays(rng, centers, radii, groups, dtype):
    """LANES rays per group from one point (jittered), toward random points of one sphere: from outside every
    sphere it heads for in even groups, from inside it in odd ones."""
    j = np.repeat(rng.integers(len(radii), size=groups), LANES)
    away = rng.normal(size=(groups, 3))
    away = np.repeat(away / np.linalg.norm(away, axis=1, keepdims=True), LANES, axis=0)
    start = np.where((np.arange(groups * LANES) // LANES % 2 == 0)[:, None], 3.0 * away, 0.4 * away)
    origins = centers[j] + radii[j, None] * (start + rng.uniform(-1e-3, 1e-3, (groups * LANES, 3)))
    toward = centers[j] + radii[j, None] * rng.normal(size=(groups * LANES, 3)) / 3
    return origins.astype(dtype), (toward - origins).astype(dtype)


@settings(max_examples=16, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), dtype=st.sampled_from(["float32", "float64"]),
       route=st.sampled_from(["packets", "alone", routes.SWEEP]))
def test_hit_only_with_bounds_at_a_root_gives_the_t_querys_hits(seed, dtype, route):
    rng = np.random.default_rng(seed)
    centers, radii = rng.uniform(-20, 20, (80, 3)), rng.uniform(0.2, 3.0, 80)
    scene = Scene(centers.astype(dtype), radii.astype(dtype))
    origins, directions = _rays(rng, centers, radii, 128, dtype)
    forced = routes.BVH if route in WALKS else route
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(routes, "COHERENT_FROM", WALKS.get(route, routes.COHERENT_FROM))
        first = scene.intersect(origins, directions, need=("t", "index"), route=forced)
        assert np.mean(first.index >= 0) > 0.9
        root = np.where(first.index >= 0, first.t, 1.0).astype(np.float64)  # a near root, or (inside) a far one
        at = [root * (1 + rng.choice(NUDGES, size=len(root))) for _ in range(2)]
        for lo, hi in ((np.zeros_like(root), at[0]), (at[0], np.full_like(root, np.inf)),
                       (np.minimum(at[0], at[1]) / 2, np.maximum(at[0], at[1]))):
            t_query = scene.intersect(origins, directions, need=("t", "index"), t_min=lo, t_max=hi, route=forced)
            hit = scene.intersect(origins, directions, need="hit", t_min=lo, t_max=hi, route=forced).hit
            assert np.array_equal(hit, t_query.index >= 0)
            assert 0.05 < np.mean(hit) < 0.995
