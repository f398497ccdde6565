"""The benchmark's instruments: Pareto front, interleaved medians, the camera scene, a tiny full run."""

import numpy as np
import pytest

from derivations import bench
from derivations.timing import medians


def test_pareto_front_keeps_exactly_the_undominated():
    points = {"fast wrong": (1.0, 100.0), "slow right": (10.0, 0.5), "dominated": (10.0, 100.0),
              "middle": (5.0, 2.0), "tie in time, worse": (5.0, 3.0)}
    assert bench.pareto(points) == {"fast wrong", "slow right", "middle"}
    assert bench.pareto({"a": (1.0, 1.0), "b": (1.0, 1.0)}) == {"a", "b"}  # equal points do not dominate


def test_medians_warm_up_once_and_interleave():
    calls = []
    result = medians({"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}, repeats=3)
    assert calls == ["a", "b"] * 4
    assert set(result) == {"a", "b"} and all(v >= 0 for v in result.values())
    with pytest.raises(ValueError, match="repeats: expected a positive integer"):
        medians({}, 0)


def test_camera_rays_are_tilted_unit_and_see_the_spheres():
    origin, directions, centers, radii = bench._camera(10_000, 16, np.float32)
    assert origin.shape == (3,) and directions.shape == (10_000, 3) and centers.shape == (16, 3)
    assert directions.dtype == np.float32 and np.count_nonzero(directions == 0) == 0
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1, rtol=1e-6)
    from derivations.baselines import numba_closest_hit

    _, index = numba_closest_hit(origin, directions, centers, radii)
    assert 0.05 < np.mean(index >= 0) < 0.95 and len(set(index[index >= 0])) > 8
