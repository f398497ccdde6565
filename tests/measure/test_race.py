"""The notebook's small race: a handful of kernels of one dtype, rows and ratios as the benchmark names them."""

import pytest

from derivations.measure import bench, race
from derivations.present import display, figures

pytestmark = pytest.mark.numba

TINY = race.Config(rays=2_000, repeats=1, stress_rays=30, weekend_width=60, rounds=2)


@pytest.fixture(scope="module")
def tiny_race():
    return race.run(TINY)


def test_the_race_has_each_method_on_each_backend_and_the_baselines_in_one_dtype(tiny_race):
    rows = tiny_race["throughput"]
    assert {(row["method"], row["backend"]) for row in rows} == {
        *((m, b) for m in race.METHODS for b in race.BACKENDS), *((name, "baseline") for name in race.BASELINES)}
    assert {row["dtype"] for row in rows} == {"float32"}
    assert all(row["ns_per_ray"] > 0 and row["worst_regime"] is not None for row in rows)
    assert any(row["pareto"] for row in rows)
    by = {(row["method"], row["backend"]): row for row in rows}
    assert by[bench.BASELINE_NUMPY, "baseline"]["vs_numpy_textbook"] == 1.0
    assert by["robust", "numba"]["max_ulp"] <= 0.5 < by["textbook", "numba"]["max_ulp"]
    assert by["robust", "numpy"]["max_ulp"] <= 0.5


def test_the_race_names_its_ratios_as_the_benchmark_does(tiny_race):
    ratios = tiny_race["ratios"]
    assert set(ratios) == {"robust / textbook cost, numba float32", "robust / textbook cost, numpy float32",
                           "robust numba / hand-written numpy textbook, float32 (throughput)",
                           "robust numba / sympy.lambdify textbook, float32 (throughput)",
                           "robust numba / hand-written numba stable, float32 (throughput)",
                           "closest hit, One Weekend: hit-only / t query (cost)"}
    assert all(value > 0 for value in ratios.values())
    assert {name for name, *_ in bench.TARGETS} >= {"robust / textbook cost, numba float32",
                                                   "robust numba / sympy.lambdify textbook, float32 (throughput)",
                                                   "robust numba / hand-written numba stable, float32 (throughput)"}
    weekend = tiny_race["weekend"]
    assert weekend["spheres"] > 400 and weekend["rays"] == 60 * 40
    assert all(len(values) == TINY.rounds for values in weekend["rounds"].values())


def test_the_race_feeds_the_benchmarks_displays_and_figure(tiny_race):
    shown = repr(display.speed_summary(tiny_race)).splitlines()
    assert [line.split()[0] for line in shown[1:]] == ["textbook", "stable", "robust", "numpy", "sympy.lambdify",
                                                       "numba"]
    assert len(display.ratios(tiny_race)._repr_markdown_().splitlines()) == 2 + len(tiny_race["ratios"])
    (ax,) = figures.time_against_error(tiny_race).axes
    assert len(ax.collections) == len(tiny_race["throughput"])


@pytest.mark.parametrize("kwargs, message", [({"dtype": "float16"}, "dtype: expected float32 or float64"),
                                             ({"methods": ("stable", "robust")}, "methods: the race compares")])
def test_the_race_refuses_what_it_cannot_compare(kwargs, message):
    with pytest.raises((TypeError, ValueError), match=message):
        race.run(TINY, **kwargs)


def test_the_race_runs_on_one_thread_so_it_compiles_only_the_one_thread_loops():
    from derivations.kernels.generate import PARALLEL_FROM

    assert race.Config().rays < PARALLEL_FROM
