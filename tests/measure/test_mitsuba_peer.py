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
