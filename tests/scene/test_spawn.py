"""Scene.spawn and spawn_to: outward rays never meet the sphere they leave, inward ones start strictly inside it,
offsets within 16 ULPs of the scale at the point; Hits.point_error bounds the point's error; bad input named."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations import Scene
from derivations.measure.exact import exact_roots
from derivations.measure.spawn_table import failures, leaving, offset_ulps
from derivations.scene.spawn import hit_offsets, sides

pytestmark = pytest.mark.numba

NEED = ("t", "index", "point", "normal", "point_error")
RAYS = 64


def _scene_and_hits(dtype, center, radius, distance, seed):
    """One sphere seen from RAYS origins at ``distance`` radii, aimed within its disc: its Hits (all hit)."""
    rng = np.random.default_rng(seed)
    c = np.asarray(center, np.float64)
    v = rng.normal(size=(RAYS, 3))
    origins = c + distance * radius * v / np.linalg.norm(v, axis=1, keepdims=True)
    aim = c + 0.9 * radius * rng.uniform(-1, 1, (RAYS, 3)) / np.sqrt(3)
    scene = Scene(c[None].astype(dtype), np.array([radius], dtype))
    origins, directions = origins.astype(dtype), (aim - origins).astype(dtype)
    hits = scene.intersect(origins, directions, need=NEED, route="brute force")
    keep = hits.index == 0
    return scene, type(hits)(*(None if f is None else f[keep] for f in hits)), origins[keep], directions[keep]


geometry = st.tuples(
    st.sampled_from(["float32", "float64"]),
    st.tuples(*[st.floats(-1e6, 1e6) for _ in range(3)]),
    st.floats(-12, 6).map(lambda e: 10.0**e),  # radius, relative to the centre's coordinates: tiny to huge
    st.floats(1.001, 1e3),  # the origins' distance from the centre, in radii
    st.integers(0, 2**16),
)


@settings(max_examples=40)
@given(geometry)
def test_spawned_rays_never_self_hit_and_always_find_the_far_side(case):
    dtype, center, ratio, distance, seed = case
    radius = ratio * max(1.0, *map(abs, center))
    scene, hits, camera, _ = _scene_and_hits(dtype, center, radius, distance, seed)
    if not len(hits.index):
        return
    _, delta = hit_offsets(hits.point, hits.index, hits.point_error, scene.centers, scene.radii)
    if np.isnan(delta).any():  # outside the proof's domain: a sphere not many ULPs across
        assert ratio < 2.0**-12 if dtype == "float32" else ratio < 2.0**-40
        with pytest.raises(ValueError, match="too small for its error bound"):
            scene.spawn(hits, hits.normal)
        return
    out = leaving(hits.normal.astype(np.float64), np.random.default_rng(seed)).astype(dtype)
    c, r = scene.centers[hits.index], scene.radii[hits.index]
    for d in (out, -out):
        origins = scene.spawn(hits, d)
        self_hits, lost = failures(origins, d, c, r, sides(d, hits.normal) > 0)
        assert not self_hits.any() and not lost.any()
        assert offset_ulps(origins, hits.point, camera, c, r).max() <= 16


@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_point_error_bounds_the_distance_to_the_exact_point(dtype):
    scene, hits, origins, directions = _scene_and_hits(dtype, (3.0, -2.0, 40.0), 2.5, 20.0, seed=4)
    exact = exact_roots(origins, directions, scene.centers[0], scene.radii[0], dtype=np.float64)
    t_star = np.where(exact.near_sign >= 0, exact.t_near, exact.t_far)  # float64 rounding of the exact root
    p_star = origins.astype(np.float64) + t_star[:, None] * directions.astype(np.float64)
    slack = 4 * np.spacing(np.abs(p_star)) if dtype == "float32" else 0  # p_star's own float64 rounding
    assert np.all(np.abs(hits.point - p_star) <= hits.point_error + slack)
    assert np.all(hits.point_error > 0)


def test_spawn_to_aims_at_each_target_and_stops_short():
    scene, hits, _, _ = _scene_and_hits("float64", (0.0, 0.0, 0.0), 1.0, 5.0, seed=2)
    light = np.array([0.0, 30.0, 0.0])
    origins, directions, t_max = scene.spawn_to(hits, light)
    np.testing.assert_allclose(origins + directions, np.broadcast_to(light, origins.shape), rtol=1e-12)
    assert np.all(t_max < 1) and np.all(t_max > 1 - 1e-12)
    lit = scene.intersect(origins, directions, need="hit", t_max=t_max).hit
    facing = np.sum(hits.normal * (light - hits.point), axis=1) > 0
    assert np.array_equal(~lit, facing)  # only the sphere itself can shadow: lit exactly where it faces the light


@pytest.mark.parametrize("call, message", [
    (lambda s, h: s.spawn(s.intersect([0, 0, -5], [[0, 0, 1]]), [[0, 0, 1]]), "hits: expected the Hits"),
    (lambda s, h: s.spawn(h, np.zeros((2, 3))), r"directions: expected shape \(1, 3\)"),
    (lambda s, h: s.spawn(h, [[np.nan, 0, 1]]), "directions: expected finite"),
    (lambda s, h: s.spawn_to(h, np.zeros((4, 3))), "targets: expected shape"),
    (lambda s, h: s.spawn_to(h, [np.inf, 0, 0]), "targets: expected finite"),
    (lambda s, h: s.spawn(h._replace(point_error=np.zeros((2, 3))), [[0, 0, 1]]), "hits: expected point"),
])
def test_each_bad_spawn_input_gets_its_error(call, message):
    scene = Scene(np.zeros((1, 3)), [1.0])
    hits = scene.intersect([0, 0, -5], [[0, 0, 1]], need=NEED)
    with pytest.raises(ValueError, match=message):
        call(scene, hits)


def test_missed_rays_spawn_nan():
    scene = Scene(np.zeros((1, 3)), [1.0])
    hits = scene.intersect([0, 0, -5], [[0, 0, 1], [0, 1, 0]], need=NEED)
    origins = scene.spawn(hits, [[0, 0, -1], [0, 0, 1]])
    assert np.all(origins[0, :2] == 0) and origins[0, 2] < -1 and np.isnan(origins[1]).all()
    assert np.isnan(hits.point_error[1]).all()
