"""A small race for a notebook: a handful of kernels of one dtype beside the NumPy and lambdify baselines, and the
One-Weekend-like scene's closest hit asked for less, timed and measured in one short run that compiles little.

It feeds the same displays and figures as ``bench.measure_all`` (its rows and ratios have the same names); the full
benchmark, every method × backend × dtype, is ``derivations bench`` (docs/benchmarks.md).
"""

from dataclasses import dataclass
from functools import partial

import numpy as np

from . import contenders, weekend
from .bench import BASELINE_LAMBDIFY, BASELINE_NUMBA, BASELINE_NUMPY, by_brute_force, throughput_table
from .contenders import Entry
from .stress_table import Progress
from .timing import block_rounds, paired_ratio

METHODS = ("textbook", "stable", "robust")
BACKENDS = ("numba", "numpy")  # NumPy's kernels compile nothing; Numba's three are the small ones of one dtype
# The baselines and how a ratio to them is named (the benchmark's names); the Numba loop compiles in about a second.
BASELINES = {BASELINE_NUMPY: "hand-written numpy textbook", BASELINE_LAMBDIFY: "sympy.lambdify textbook",
             BASELINE_NUMBA: "hand-written numba stable"}
WEEKEND_QUERIES = ("ours t+index", "ours hit only")


@dataclass(frozen=True)
class Config:
    """Sizes of one race."""

    rays: int = 16_000  # rays (one sphere each) for the roots throughput: below generate.PARALLEL_FROM, so on one
    # thread, and the kernels compiled are only the one-thread loops, which the stress regimes need too
    repeats: int = 5
    stress_rays: int = 200  # rays per stress regime for the error
    weekend_width: int = 200  # pixels across the One-Weekend-like scene's image (3:2) for the closest hit
    rounds: int = 3  # rounds of blocks for the closest hit: its ratio is the median of the rounds' ratios


def entries(dtype="float32", methods=METHODS, backends=BACKENDS):
    """Our methods on each backend in one dtype, then the baselines."""
    out = [Entry(method, backend, dtype, f) for backend in backends
           for method, f in contenders.ours(methods, backend=backend).items()]
    chosen = contenders.baselines()
    return out + [Entry(name, "baseline", dtype, chosen[name]) for name in BASELINES]


def _weekend(config, dtype, progress):
    """The One-Weekend-like scene's camera query for t and index, and for hit only, by brute force (the route that
    compiles least: one closest-hit loop), each in blocks of its own: {"spheres", "rays", "rounds", "ns_per_ray"}
    (ns/ray from the least of each query's round medians)."""
    centers, radii = (x.astype(dtype) for x in weekend.spheres())
    origin, directions = weekend.camera(config.weekend_width, dtype=dtype)
    scene = by_brute_force(centers, radii)
    functions = dict(zip(WEEKEND_QUERIES, (partial(scene.intersect, origin, directions, need=("t", "index")),
                                           partial(scene.intersect, origin, directions, need=("hit",)))))
    rounds = block_rounds(functions, config.repeats, lambda what: progress(f"One Weekend: {what}"),
                          rounds=config.rounds)
    return {"spheres": len(radii), "rays": len(directions), "rounds": rounds,
            "ns_per_ray": {name: min(values) / len(directions) * 1e9 for name, values in rounds.items()}}


def _ratios(seconds, weekend_row, dtype, backends):
    """The race's ratios, named as the benchmark names them: robust's cost against textbook's on each backend,
    robust (Numba) against the baselines, and the closest hit's hit-only query against its t query."""
    def at(method, backend):
        return seconds[f"{method} [{backend}] {dtype}"]

    out = {f"robust / textbook cost, {backend} {dtype}": at("robust", backend) / at("textbook", backend)
           for backend in backends}
    if "numba" in backends:
        for name, label in BASELINES.items():
            out[f"robust numba / {label}, {dtype} (throughput)"] = at(name, "baseline") / at("robust", "numba")
    t_query, hit_only = (weekend_row["rounds"][name] for name in WEEKEND_QUERIES)
    out["closest hit, One Weekend: hit-only / t query (cost)"] = paired_ratio(hit_only, t_query)
    return out


def run(config=Config(), dtype="float32", methods=METHODS, backends=BACKENDS, quiet=True):
    """The race as a JSON-ready dict with the benchmark's keys: ``throughput`` (its rows: ns/ray, × NumPy
    textbook, max ULP over every stress regime, Pareto front), ``ratios``, ``weekend`` and ``config``.

    Compiles only ``methods`` on Numba in ``dtype`` (the fast tiers; the stress regimes are the ordinary ones) and
    the scene's camera query; progress lines go to stderr unless ``quiet``.
    """
    if np.dtype(dtype).name not in ("float32", "float64"):
        raise TypeError(f"dtype: expected float32 or float64, got {dtype}")
    dtype = np.dtype(dtype).name
    if "robust" not in methods or "textbook" not in methods:
        raise ValueError(f"methods: the race compares robust with textbook; expected both among {methods!r}")
    progress = Progress("race", quiet=quiet).step
    table, seconds, _ = throughput_table(entries(dtype, methods, backends), config, progress, quiet)
    weekend_row = _weekend(config, dtype, progress)
    return {"config": {**config.__dict__, "dtype": dtype}, "throughput": table,
            "ratios": _ratios(seconds, weekend_row, dtype, backends), "weekend": weekend_row}
