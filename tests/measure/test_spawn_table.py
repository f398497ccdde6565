"""The spawn table over every stress regime and dtype: spawned rays never self-hit nor lose the far side, offsets
stay within 16 ULPs; a bare point does fail (the table can tell)."""

import pytest

from derivations.measure.regimes import STRESS_REGIMES
from derivations.measure.spawn_table import spawn_rows

pytestmark = pytest.mark.numba


@pytest.fixture(scope="module")
def rows():
    return spawn_rows(n=120, seed=3)


def test_every_regime_and_dtype_is_swept(rows):
    assert {(r["regime"], r["dtype"]) for r in rows} == {(n, d) for n in STRESS_REGIMES for d in ("float32", "float64")}
    assert sum(r["hits"] for r in rows if r["strategy"] == "spawn") > 1500


def test_spawned_rays_never_self_hit_nor_lose_the_far_side(rows):
    for row in rows:
        if row["strategy"] == "spawn":
            assert (row["self_hits"], row["lost_far_sides"]) == (0, 0), row
            assert row.get("max_offset_ulps", 0.0) <= 16, row


def test_a_bare_point_self_hits_in_every_regime_with_hits(rows):
    for row in rows:
        if row["strategy"] == "bare point" and row["hits"] >= 20:
            assert row["self_hits"] + row["lost_far_sides"] > 0, row


def test_spheres_a_few_ulps_wide_far_out_are_refused_not_lost():
    """float32 spheres of radius ~0.5 at coordinates ~10⁶ (ULPs of 0.125): where the offset or the origin's rounding
    passes a quarter of the radius an inward move could leave through the far side; such hits are refused."""
    rows = spawn_rows(n=3000, dtypes=("float32",), regimes=("large_coordinates",), seed=0)
    row = next(r for r in rows if r["strategy"] == "spawn")
    assert row["refused"] > 0 and row["hits"] > 1500
    assert (row["self_hits"], row["lost_far_sides"]) == (0, 0)
