"""The optional Mitsuba 3 peer: skipped with a reason when absent, right on simple rays when present."""

import sys

import numpy as np
import pytest

from derivations.measure import mitsuba_peer


def test_absent_mitsuba_is_a_reason_not_an_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "mitsuba", None)  # import mitsuba now raises ImportError
    assert "not installed" in mitsuba_peer.unavailable()


@pytest.mark.skipif(mitsuba_peer.unavailable() is not None, reason="Mitsuba 3 is not installed")
def test_first_hit_distances_and_closest_hit_query():
    origins = np.zeros((3, 3), dtype=np.float32)
    directions = np.array([[1, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float32)
    centers = np.array([[5, 0, 0], [0.5, 0, 0], [5, 0, 0]], dtype=np.float32)
    radii = np.array([1, 1, 1], dtype=np.float32)
    np.testing.assert_array_equal(mitsuba_peer.first_hit_distances(origins, directions, centers, radii),
                                  [4.0, 1.5, np.inf])  # in front; from inside, the far root; a miss
    query = mitsuba_peer.closest_hit_timer(np.zeros(3), directions, centers[:1], radii[:1])
    np.testing.assert_allclose(query(), [4.0, 4.0, np.inf])


@pytest.mark.skipif(mitsuba_peer.unavailable() is not None, reason="Mitsuba 3 is not installed")
def test_timers_of_the_same_spheres_share_one_scene_and_others_do_not():
    directions = np.array([[1, 0, 0], [0, 1, 0]], dtype=np.float32)
    centers, radii = np.array([[5, 0, 0]], dtype=np.float32), np.array([1], dtype=np.float32)
    closest = mitsuba_peer.closest_hit_timer(np.zeros(3), directions, centers, radii)
    loads = mitsuba_peer._loaded.cache_info().misses
    shadow = mitsuba_peer.shadow_timer(np.zeros((2, 3), np.float32), directions, np.array([3.0, 9.0], np.float32),
                                       centers.astype(np.float64), radii)
    assert mitsuba_peer._loaded.cache_info().misses == loads  # the same float32 spheres: loaded once
    np.testing.assert_array_equal(closest(), [4.0, np.inf])
    np.testing.assert_array_equal(shadow(), [False, False])  # t_max 3 stops the first short of its sphere at 4
    moved = mitsuba_peer.closest_hit_timer(np.zeros(3), directions, centers + np.float32([1, 0, 0]), radii)
    assert mitsuba_peer._loaded.cache_info().misses == loads + 1
    np.testing.assert_array_equal(moved(), [5.0, np.inf])
