"""Stress regimes: reproducible, of the requested dtype, and really the geometry they are named after."""

import json
from fractions import Fraction

import numpy as np
import pytest

from derivations.measure.exact import exact_roots
from derivations.measure.regimes import RANGE_REGIMES, REGIMES, SCALES, STRESS_REGIMES, generate
from derivations.measure.stress_table import failures, format_matrix, format_table, measure, measure_closest

N = 400


@pytest.mark.parametrize("name", REGIMES)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_regimes_are_seeded_valid_and_tilted(name, dtype):
    rays = generate(name, N, dtype)
    again = generate(name, N, dtype)
    other = generate(name, N, dtype, seed=1)
    for a, b, c in zip(rays, again, other):
        assert a.dtype == dtype and np.all(np.isfinite(a))
        np.testing.assert_array_equal(a, b)
        assert not np.array_equal(a, c)
    assert rays.origins.shape == rays.directions.shape == rays.centers.shape == (N, 3)
    assert rays.radii.shape == (N,) and np.all(rays.radii > 0)
    assert np.count_nonzero(rays.directions == 0) == 0  # tilted: no axis-aligned component
    exact = exact_roots(*rays)
    assert 0 < np.count_nonzero(exact.hit)


def _distance_ratio(rays):
    return np.linalg.norm(rays.centers.astype(float) - rays.origins, axis=1) / rays.radii


def _line_gap(rays):
    """Centre-to-line distance over r − 1, in float64 (the rays are float32 or float64)."""
    o, d, c, r = (a.astype(np.float64) for a in rays)
    f = c - o
    along = np.sum(f * d, axis=1) / np.sum(d * d, axis=1)
    return np.linalg.norm(f - along[:, None] * d, axis=1) / r - 1


def test_far_small_distances_depend_on_dtype():
    assert 1e2 * 0.99 < _distance_ratio(generate("far_small", N, np.float32)).min()
    assert _distance_ratio(generate("far_small", N, np.float32)).max() < 1e5 * 1.01
    assert 1e6 * 0.99 < _distance_ratio(generate("far_small", N, np.float64)).min()


def test_grazing_gaps_span_the_stated_range():
    gap = np.abs(_line_gap(generate("grazing", N, np.float64)))
    assert gap.max() < 0.11 and gap.min() < 1e-6


def test_ground_plane_origin_is_just_above_a_huge_sphere():
    rays = generate("ground_plane", N, np.float64)
    height = np.linalg.norm(rays.origins - rays.centers, axis=1) - rays.radii
    assert rays.radii.min() >= 1e3 * 0.99 and rays.radii.max() <= 6.4e6 * 1.01
    assert height.min() > 1e-2 * 0.9 and height.max() < 1.1


def test_inside_secondary_tiny_large_unnormalised():
    assert np.all(_distance_ratio(generate("inside", N, np.float64)) < 1)
    secondary = generate("secondary", N, np.float64)
    assert np.all(np.abs(_distance_ratio(secondary) - 1) < 1e-12)
    assert np.all(generate("tiny_spheres", N, np.float32).radii <= 1e-2 * 1.001)
    assert np.all(np.abs(generate("large_coordinates", N, np.float64).centers).max(axis=1) > 1e5)
    norms = np.linalg.norm(generate("unnormalised", N, np.float64).directions, axis=1)
    assert norms.min() < 1e-2 and norms.max() > 1e2


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_b_zero_is_exactly_zero(dtype):
    rays = generate("b_zero", N, dtype)
    for o, d, c in zip(rays.origins[:50], rays.directions[:50], rays.centers[:50]):
        assert sum((Fraction(float(oi)) - Fraction(float(ci))) * Fraction(float(di))
                   for oi, ci, di in zip(o, c, d)) == 0
    hit = exact_roots(*rays).hit
    assert 0 < hit.mean() < 1


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="name: expected one of"):
        generate("nowhere", 10)
    with pytest.raises(TypeError, match="dtype: expected float32 or float64"):
        generate("ordinary", 10, np.float16)
    with pytest.raises(ValueError, match="n: expected a positive integer"):
        generate("ordinary", 0)


def _exact_method(*rays):
    exact = exact_roots(*rays)
    return exact.t_near, exact.t_far


def _textbook_method(o, d, c, r):
    from derivations.measure.baselines import numpy_textbook

    return numpy_textbook(o, d, c, r)


def test_measure_rows_and_failures_single_out_a_broken_robust():
    rows = measure({"robust": _textbook_method, "exact": _exact_method}, regimes=("ordinary", "far_small"),
                   dtypes=("float32",), rays=300, quiet=True)
    assert [(r["regime"], r["method"]) for r in rows] == [("ordinary", "robust"), ("ordinary", "exact"),
                                                          ("far_small", "robust"), ("far_small", "exact")]
    exact_rows = [r for r in rows if r["method"] == "exact"]
    assert all(r["t_near"]["max"] <= 0.5 and r["t_far"]["max"] <= 0.5 for r in exact_rows)
    assert failures(rows, methods=("exact",)) == []
    assert [r["regime"] for r in failures(rows)] == ["ordinary", "far_small"]  # textbook is ≫ 2 ULP there
    assert "far_small" in format_table(rows) and "h" in format_matrix(rows).splitlines()[2]


@pytest.mark.parametrize("robust, status", [(_exact_method, 0), (_textbook_method, 1)])
def test_stress_command_exit_status_follows_robust(monkeypatch, capsys, robust, status):
    from derivations.cli import main
    from derivations.measure import contenders

    monkeypatch.setattr(contenders, "ours", lambda: {"robust": robust})
    assert main(["stress", "--rays", "200", "--closest-rays", "0", "--json"]) == status
    data = json.loads(capsys.readouterr().out)
    assert data["robust_within_bound"] is (status == 0)
    assert {row["regime"] for row in data["rows"]} == set(STRESS_REGIMES)  # human scales and the range ends
    assert main(["stress", "--rays", "200", "--closest-rays", "0"]) == status
    out = capsys.readouterr().out
    assert ("within its bound" if status == 0 else "breaks its bound") in out


def test_closest_hit_rows_compare_scene_intersect_with_the_exact_first_root():
    rows = measure_closest(regimes=("ordinary", "inside"), dtypes=("float64",), rays=100, quiet=True)
    assert [(r["regime"], r["method"]) for r in rows] == [
        ("ordinary", "robust closest hit"), ("ordinary", "robust hit only"),
        ("inside", "robust closest hit"), ("inside", "robust hit only")]
    inside = rows[2]
    assert inside["hits"] == inside["rays"] == 100  # from inside, the far root is always ahead
    assert inside["t_first"]["max"] is not None and "t_near" not in inside
    assert rows[3]["hits"] == 100 and rows[3]["disagreements"] == 0 and rows[3]["t_first"]["max"] is None
    assert "robust closest hit" in format_table(rows) and "robust hit only" in format_matrix(rows)


@pytest.mark.slow
def test_full_stress_command_reports_consistently(capsys):
    from derivations.cli import main

    status = main(["stress", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert status == (0 if data["robust_within_bound"] else 1)
    assert len(data["rows"]) == len(REGIMES) * 2 * (5 + 2)  # five methods, robust's closest hit and hit only
    textbook = [row for row in data["rows"] if row["method"] == "textbook"]
    assert max(max(row["t_near"]["max"], row["t_far"]["max"]) for row in textbook) > 1e6  # it does fail


@pytest.mark.parametrize("name", RANGE_REGIMES)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_range_regimes_are_seeded_finite_and_reach_the_ends_of_the_range(name, dtype):
    rays = generate(name, N, dtype)
    for a, b in zip(rays, generate(name, N, dtype)):
        assert a.dtype == dtype and np.all(np.isfinite(a))
        np.testing.assert_array_equal(a, b)
    assert np.all(rays.radii > 0) and np.all(np.abs(rays.directions).max(axis=1) > 0)
    exact = exact_roots(*rays)
    assert 0 < np.count_nonzero(exact.hit)
    low, high = SCALES[dtype]["tiny"][1], SCALES[dtype]["huge"][0]
    if name.startswith("huge"):  # radii 0.5–3 times the scale
        assert np.all(rays.radii > 10.0 ** (high - 1))
    if name.startswith("tiny"):
        assert np.all(rays.radii < 10.0 ** (low + 1))
    with np.errstate(invalid="ignore"):
        roots = np.abs(np.concatenate([exact.t_near[exact.hit], exact.t_far[exact.hit]]))
    if name in ("huge_inverse", "subnormal_direction"):
        assert np.mean(np.isinf(roots)) > 0.5  # the roots overflow
    if name == "tiny_inverse":
        assert np.mean(roots < np.finfo(dtype).tiny) > 0.5  # the roots underflow
    assert set(STRESS_REGIMES) == set(REGIMES) | set(RANGE_REGIMES)
