"""The benchmark's instruments: Pareto front, interleaved medians, the camera scene, a tiny full run."""

from functools import partial

import numpy as np
import pytest

from derivations.measure import bench, frustum, secondary
from derivations.measure.timing import block_rounds, medians, paired_ratio

pytestmark = pytest.mark.numba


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


def test_block_rounds_keep_each_rounds_median_in_order():
    calls = []
    result = block_rounds({"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}, repeats=2, rounds=3,
                          pause=0)
    assert calls == (["a"] * 3 + ["b"] * 3) * 3
    assert set(result) == {"a", "b"} and all(len(v) == 3 and min(v) >= 0 for v in result.values())
    with pytest.raises(ValueError, match="repeats, rounds: expected positive integers"):
        block_rounds({}, 1, rounds=0)


def test_a_paired_ratio_is_the_median_of_the_rounds_ratios():
    assert paired_ratio([2.0, 9.0, 3.0], [1.0, 1.0, 3.0]) == 2.0  # a noisy round (9) counts once
    assert paired_ratio([4.0, 1.0], [2.0, 1.0]) == 1.5
    with pytest.raises(ValueError, match="numerator, denominator: expected round times of the same nonzero count"):
        paired_ratio([1.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="got 0 and 0"):
        paired_ratio([], [])


def test_robust_cost_targets_are_the_issues_and_judge_each_ratio():
    """≤ 1.5× textbook on Numba (both dtypes) and NumPy float32; ≤ 2.5× on NumPy float64 (no FMA there)."""
    bounds = {name: (comparison, bound) for name, comparison, bound in bench.TARGETS if "textbook cost" in name}
    assert bounds == {f"robust / textbook cost, {b} {d}": ("<=", 2.5 if (b, d) == ("numpy", "float64") else 1.5)
                      for b in bench.BACKENDS for d in bench.DTYPES}
    judged = {t["name"]: t["met"] for t in bench._targets({name: 2.0 for name in bounds})}
    assert judged == {name: name.endswith("numpy float64") for name in bounds}


def test_growth_times_its_two_queries_in_turn():
    calls = []
    queries = {m: (lambda m=m: calls.append(m)) for m in bench.GROWTH}
    growth = bench._growth(queries, TINY, lambda what: None)
    low, high = bench.GROWTH
    assert calls == ([low] * (TINY.repeats + 1) + [high] * (TINY.repeats + 1)) * (2 * TINY.rounds)
    assert growth["spheres"] == [low, high] and len(growth["rounds"][str(high)]) == 2 * TINY.rounds
    assert growth["ratio"] == paired_ratio(growth["rounds"][str(high)], growth["rounds"][str(low)])
    assert bench._growth({low: queries[low]}, TINY, lambda what: None) is None  # a run without both counts


def test_camera_rays_are_tilted_unit_and_see_the_spheres():
    origin, directions, centers, radii = frustum.camera(10_000, 16, np.float32)
    assert origin.shape == (3,) and directions.shape == (10_000, 3) and centers.shape == (16, 3)
    assert directions.dtype == np.float32 and np.count_nonzero(directions == 0) == 0
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1, rtol=1e-6)
    from derivations.measure.baselines import numba_closest_hit

    _, index = numba_closest_hit(origin, directions, centers, radii)
    assert 0.05 < np.mean(index >= 0) < 0.95 and len(set(index[index >= 0])) > 8
    light = frustum.light(origin, directions, centers)  # the shadow rays' light: outside every sphere, off the axis
    assert np.all(np.linalg.norm(centers - light, axis=1) > radii) and np.linalg.norm(light - origin) > 1


TINY = bench.Config(rays=2_000, repeats=1, stress_rays=30, camera_rays=2_000, spheres=(1, 4, 500), weekend_width=60,
                    rounds=1, spawn_rays=20, secondary_spheres=(500,), secondary_rays=2_000)


def _without_pauses(patch):
    """Time the blocks without the pause before each: a tiny run judges no time."""
    for module in (bench, secondary):
        patch.setattr(module, "block_rounds", partial(block_rounds, pause=0))


@pytest.fixture(scope="module")
def tiny_result():
    with pytest.MonkeyPatch.context() as patch:
        _without_pauses(patch)
        return bench.measure_all(TINY, quiet=True)


def test_tiny_run_measures_every_entry_on_every_dtype(tiny_result):
    table = tiny_result["throughput"]
    names = {(row["method"], row["backend"], row["dtype"]) for row in table}
    for dtype in ("float32", "float64"):
        for method in ("textbook", "half_b", "seed", "stable", "robust"):
            assert {(method, "numpy", dtype), (method, "numba", dtype)} <= names
        assert (bench.BASELINE_NUMBA, "baseline", dtype) in names
        assert any(row["pareto"] for row in table if row["dtype"] == dtype)
    for row in table:
        assert row["ns_per_ray"] > 0 and row["max_ulp"] >= 0 and row["worst_regime"] is not None
    textbook = next(r for r in table if r["method"] == bench.BASELINE_NUMPY and r["dtype"] == "float64")
    assert textbook["vs_numpy_textbook"] == 1.0 and textbook["max_ulp"] > 100  # it fails somewhere: the point


def test_tiny_run_reports_the_issue_ratios_and_closest_hits(tiny_result):
    ratios = tiny_result["ratios"]
    assert "robust numba / hand-written numba stable, float32 (throughput)" in ratios
    assert "closest hit M=4: hit-only / t query (cost)" in ratios
    assert all(value > 0 for value in ratios.values())
    for row in tiny_result["closest_hit"]:
        assert row["index_agreement"] > 0.99 and set(row["ns_per_ray"]) >= {"ours t+index", "ours hit only",
                                                                              bench.NEW_CAMERA}
        assert 1 <= row["brute_force_rays"] <= row["rays"] == TINY.camera_rays
    regimes = {(row["regime"], row["method"]) for row in tiny_result["stress"]}
    assert ("secondary", "robust closest hit") in regimes and ("grazing", "textbook") in regimes
    assert [row["tree"] for row in tiny_result["closest_hit"]] == [False, False, True]
    assert tiny_result["weekend"]["index_agreement"] == 1.0 and tiny_result["weekend"]["spheres"] > 400
    for row in tiny_result["front_door"]:
        assert set(row["ns_per_ray"]) >= {"roots() shared origin and sphere", "roots() per-ray origin and sphere",
                                          bench.STREAM}
        assert all(len(v) == TINY.rounds for v in row["rounds"].values())
    threads = "front door: roots() shared, all threads / 1 thread (throughput)"
    if threads in ratios:  # more than one thread: the target shows the bare stream's scaling beside it
        target = next(t for t in tiny_result["targets"] if t["name"] == threads)
        assert target["beside"] == ratios[bench.BESIDE[threads][0]] > 0
        assert target["beside_label"] == "a bare stream of the same traffic"
    assert "front door, 1 thread: roots() shared origin and sphere / hand-written numba stable (throughput)" in ratios
    mitsuba = tiny_result["mitsuba"]
    assert "skipped" in mitsuba or len(mitsuba["accuracy"]) == 10
    assert [row["scene"] for row in tiny_result["secondary"]] == ["One Weekend", "M=500"]
    assert all(set(row["ns_per_ray"]) >= {"ours bounce", "ours shadow"} and row["rays"] > 100
               for row in tiny_result["secondary"])
    spawned = [row for row in tiny_result["spawn"] if row["strategy"] == "spawn"]
    assert len(spawned) == 36 and not any(row["self_hits"] or row["lost_far_sides"] for row in spawned)


def test_report_json_markdown_and_plot(tiny_result, tmp_path):
    import json

    from derivations.present import bench_report

    json.dumps(tiny_result)  # the --json output is plain JSON
    plot = tmp_path / "bench.png"
    bench_report.plot(tiny_result, plot)
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = bench_report.markdown(tiny_result, str(plot))
    for heading in ("## Verdicts of this run", "## Cost by regime", "- robust within 2 ULP",
                    "robust on the Pareto front, float32",
                    "## Roots: time per ray", "## Where each method fails", "## Ratios against their targets",
                    "## Closest hit", "## Bounce and shadow rays", "## Spawned rays in every regime",
                    "- spawned rays: 0 self-hits", "![ns per ray against max ULP error](bench.png)",
                    bench_report.REGENERATE):
        assert heading in text
    machine = tiny_result["machine"]
    assert machine["cpu"] in text and machine["simd"] in text and "| robust | numba | float32 |" in text


def test_bench_command_writes_what_it_is_asked(monkeypatch, tmp_path, capsys):
    from derivations.cli import main

    monkeypatch.setattr(bench, "QUICK", TINY)
    _without_pauses(monkeypatch)
    monkeypatch.setattr(bench.mitsuba_peer, "unavailable", lambda: "mitsuba is not installed: peer skipped")
    assert main(["bench", "--quick", "--plot", str(tmp_path / "p.png"), "--markdown", str(tmp_path / "b.md")]) == 0
    out = capsys.readouterr().out
    assert "ratios from this run" in out and "peer skipped" in out
    assert (tmp_path / "p.png").exists() and "peer skipped" in (tmp_path / "b.md").read_text()
