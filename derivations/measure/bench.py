"""Run time against error: every method × backend × dtype beside hand-written baselines and Mitsuba 3.

Speed is the median of interleaved repeats on the same rays (for the closest hit, where contenders run their own
thread pools, and the front door's thread counts, of repeats in blocks after a pause), reported as ns/ray and as
ratios to the baselines measured in the same run (between blocks, the median of the round-by-round ratios); error
is the max ULP over every stress regime against exact roots.
"""

import operator
import time
from dataclasses import dataclass
from functools import partial
from types import SimpleNamespace

import numpy as np

from ..kernels.generate import BACKENDS
from . import baselines, contenders, frustum, machine, mitsuba_peer, secondary, weekend
from .exact import exact_roots
from .metrics import compare_first_hit, first_hit, max_ulp
from .regimes import REGIMES, generate
from .spawn_table import spawn_rows
from .stress_table import DTYPES, Progress, measure, measure_closest
from .timing import block_rounds, medians, paired_ratio


@dataclass(frozen=True)
class Config:
    """Sizes of one benchmark run."""

    rays: int  # rays (one sphere each) for the roots throughput
    repeats: int
    stress_rays: int  # rays per regime and dtype for the error
    camera_rays: int  # rays for the closest-hit query
    spheres: tuple = (1, 16, 256, 4096, 65536)
    weekend_width: int = 600  # pixels across the One-Weekend-like scene's image (3:2)
    rounds: int = 4  # rounds of blocks (closest hit, front door): a ratio between blocks is their rounds' median
    spawn_rays: int = 500  # rays per regime and dtype for the spawn table (decided in exact arithmetic)
    brute_rays: int = 10_000  # the fewest rays of the brute force's sample at any M (else brute_work pairs)
    brute_work: float = 2e8  # ray-sphere pairs at most per brute-force query: its rays are cut to this over M
    secondary_spheres: tuple = (4096, 65536)  # spheres on a frustum whose camera's hits spawn secondary rays too
    secondary_rays: int = 200_000  # camera rays of those scenes


FULL = Config(rays=2_000_000, repeats=7, stress_rays=5_000, camera_rays=1_000_000)
QUICK = Config(rays=200_000, repeats=3, stress_rays=500, camera_rays=100_000, weekend_width=300, rounds=2,
               spawn_rays=100, brute_rays=1_000, brute_work=2e7, secondary_rays=30_000)
GROWTH = (256, 65536)  # the sphere counts whose ns/ray the growth target compares
BASELINE_NUMPY = "numpy textbook (hand-written)"
BASELINE_LAMBDIFY = "sympy.lambdify textbook"
BASELINE_NUMBA = "numba stable (hand-written)"
STREAM = "stream (read d, write two floats; hand-written numba)"
NEW_CAMERA = "ours t+index, new camera"  # each query as its camera's first: the scene's grid and table built again
_COMPARE = {">=": operator.ge, "<=": operator.le, "<": operator.lt}
# The targets for the ratios of _ratios(): (name, comparison, bound).
TARGETS = (
    ("robust numba / hand-written numba stable, float32 (throughput)", ">=", 0.8),
    ("robust numba / sympy.lambdify textbook, float32 (throughput)", ">=", 5.0),
    *((f"robust / textbook cost, {backend} {dtype}", "<=", 2.5 if (backend, dtype) == ("numpy", "float64") else 1.5)
      for backend in BACKENDS for dtype in DTYPES),  # NumPy float64 has no FMA: Dekker's split for every product
    ("closest hit M=16: ours / numba brute force (throughput)", ">=", 0.8),
    ("closest hit M=16: hit-only / t query (cost)", "<", 1.0),
    ("front door, 1 thread: roots() shared origin and sphere / hand-written numba stable (throughput)", ">=", 1.0),
    ("front door, 1 thread: roots() per-ray origin and sphere / hand-written numba stable (throughput)", ">=", 0.8),
    ("front door: roots() shared, all threads / 1 thread (throughput)", ">=", 1.5),
    ("closest hit M=4096: ours / mitsuba 3 (throughput)", ">=", 1.0),
    ("closest hit M=65536: ours / mitsuba 3 (throughput)", ">=", 1.0),
    ("closest hit, One Weekend: ours / mitsuba 3 (throughput)", ">=", 1.0),
    ("closest hit: ns/ray at M=65536 / at M=256 (growth)", "<=", 4.0),
    ("Scene of 65536 spheres and its tree (seconds)", "<=", 2.0),
    *((name, ">=", 1.0) for name in secondary.RATIOS),
)
# A ratio shown beside a target, and what it is: what this machine allowed in the same run (a bare stream of the
# same memory traffic scales as far as the memory lets it; roots() computes too, so it may scale further), or the
# same target for each query as its camera's first (the scene keeps a camera's grid and table for its next ones).
BESIDE = {"front door: roots() shared, all threads / 1 thread (throughput)":
          ("front door: bare stream, all threads / 1 thread (throughput)", "a bare stream of the same traffic"),
          "closest hit: ns/ray at M=65536 / at M=256 (growth)":
          ("closest hit, new camera: ns/ray at M=65536 / at M=256 (growth)", "each query as a new camera's"),
          "closest hit, One Weekend: ours / mitsuba 3 (throughput)":
          ("closest hit, One Weekend: ours as a new camera / mitsuba 3 (throughput)", "each query as a new camera's")}


def pareto(points):
    """Names of the points (name → (seconds, error)) that no other point beats on both without losing on either."""
    front = set()
    for name, (time_, error) in points.items():
        if not any(t <= time_ and e <= error and (t < time_ or e < error)
                   for other, (t, e) in points.items() if other != name):
            front.add(name)
    return front


def _throughput(all_entries, config, progress):
    """Median seconds per call of each entry on the same ordinary rays (one sphere per ray), by name."""
    samples = {dtype: generate("ordinary", config.rays, dtype) for dtype in {e.dtype for e in all_entries}}
    functions = {e.name: partial(e.function, *samples[e.dtype]) for e in all_entries}
    return medians(functions, config.repeats, progress)


def _regime_costs(config, progress):
    """ns/ray of robust, stable and textbook (Numba) in every regime: what the adaptive precise path costs where."""
    chosen = {"textbook": contenders.ours(("textbook",), backend="numba")["textbook"],
              "stable": contenders.ours(("stable",), backend="numba")["stable"],
              "robust": contenders.ours(("robust",), backend="numba")["robust"]}
    rays = max(config.rays // 10, 1)
    rows = []
    for dtype in DTYPES:
        for regime in REGIMES:
            sample = generate(regime, rays, dtype)
            times = medians({name: partial(f, *sample) for name, f in chosen.items()}, config.repeats)
            rows.append({"regime": regime, "dtype": dtype, "rays": rays,
                         "ns_per_ray": {name: t / rays * 1e9 for name, t in times.items()}})
        progress(f"cost of each regime, {dtype}")
    return rows


def _errors(all_entries, config, quiet):
    """Max ULP (both roots, every regime) and the summed counts of each entry by name, and all the stress rows."""
    rows = []
    for dtype in dict.fromkeys(e.dtype for e in all_entries):
        chosen = {e.name: e.function for e in all_entries if e.dtype == dtype}
        rows += measure(chosen, dtypes=(dtype,), rays=config.stress_rays, quiet=quiet)
    out = {}
    for row in rows:
        mine = out.setdefault(row["method"], {"max_ulp": 0.0, "worst_regime": None, "disagreements": 0,
                                              "sign_errors": 0, "nonfinite": 0})
        if max_ulp(row) >= mine["max_ulp"]:
            mine["max_ulp"], mine["worst_regime"] = max_ulp(row), row["regime"]
        for key in ("disagreements", "sign_errors", "nonfinite"):
            mine[key] += row[key]
    return out, rows


def by_brute_force(centers, radii):
    """The scene of these spheres answered by brute force (robust, every sphere): what ours must give."""
    from ..scene import Scene
    from ..scene.route import SWEEP

    return SimpleNamespace(intersect=partial(Scene(centers, radii).intersect, route=SWEEP))


def _built(centers, radii):
    """(a Scene of the spheres, whether it has a tree, the seconds it took with that tree): the tree built here, as
    the first query that takes it would build it."""
    from ..scene import Scene

    start = time.perf_counter()
    scene = Scene(centers, radii)
    tree = scene.tree is not None
    return scene, tree, time.perf_counter() - start


def _new_camera(scene, origin, directions):
    """The query as its camera's first: the scene's grid and sphere table of the last camera dropped."""
    scene.camera = None
    return scene.intersect(origin, directions, need=("t", "index"))


def _jittered(origin, rays, spread=0.05, seed=1):
    """An origin per ray: the camera origin moved by up to ±spread per axis, as a thin lens's rays start."""
    rng = np.random.default_rng(seed)
    return (origin + rng.uniform(-spread, spread, (rays, 3))).astype(origin.dtype)


def _closest_hit(config, progress, mitsuba_missing):
    """Rows for M spheres on the camera frustum: ours (t+index, hit only, t+index as a new camera's first query; all
    threads) and Mitsuba on the same camera_rays rays at every M, the Numba brute force on an even sample of them
    (brute_work pairs, at least brute_rays rays), seconds per query (the least of the rounds' medians, and each
    round's); ours and the brute force again with an origin per ray; the scene's build time with its tree; on the
    sample, how often ours names the sphere our own brute force names. And ours (t+index) at the GROWTH sphere
    counts, to be timed again side by side."""
    rows, growth = [], {}
    for spheres in config.spheres:
        origin, directions, centers, radii = frustum.camera(config.camera_rays, spheres, np.float32)
        own = _jittered(origin, len(directions))
        step = int(np.ceil(config.camera_rays / max(config.brute_rays, config.brute_work / spheres)))
        sample, own_sample = directions[::step].copy(), own[::step].copy()  # the brute force's rays
        scene, tree, build = _built(centers, radii)
        functions = {
            "ours t+index": partial(scene.intersect, origin, directions, need=("t", "index")),
            "ours hit only": partial(scene.intersect, origin, directions, need=("hit",)),
            NEW_CAMERA: partial(_new_camera, scene, origin, directions),
            "numba brute force (hand-written)": partial(baselines.numba_closest_hit, origin, sample, centers, radii),
            "ours t+index, origin per ray": partial(scene.intersect, own, directions, need=("t", "index")),
            "numba brute force, origin per ray": partial(baselines.numba_closest_hit, own_sample, sample, centers,
                                                         radii),
        }
        if mitsuba_missing is None:
            functions["mitsuba 3 llvm"] = mitsuba_peer.closest_hit_timer(origin, directions, centers, radii)
        rounds = block_rounds(functions, config.repeats, lambda what, m=spheres: progress(f"closest hit M={m}: {what}"),
                              rounds=config.rounds)
        times = {name: min(values) for name, values in rounds.items()}
        if spheres in GROWTH:
            growth[spheres] = functions["ours t+index"]
        ours = scene.intersect(origin, directions, need=("t", "index")).index[::step]
        index_ref = by_brute_force(centers, radii).intersect(origin, sample, need=("index",)).index
        rows.append({"spheres": spheres, "rays": config.camera_rays, "brute_force_rays": len(sample),
                     "build_seconds": build, "tree": tree, "seconds": times, "rounds": rounds,
                     "ns_per_ray": {k: v / (len(sample) if "brute" in k else config.camera_rays) * 1e9
                                    for k, v in times.items()},
                     "index_agreement": float(np.mean(ours == index_ref)),
                     "hit_fraction": float(np.mean(index_ref >= 0))})
    return rows, growth


def _growth(queries, config, progress):
    """The GROWTH sphere counts' queries (the same camera rays) timed again, block by block in turn: their round
    times, and the median of the round-by-round ratios, last over first."""
    if set(queries) != set(GROWTH):
        return None
    rounds = block_rounds({str(m): queries[m] for m in GROWTH}, config.repeats,
                          lambda what: progress(f"growth: {what}"), rounds=2 * config.rounds)
    return {"spheres": list(GROWTH), "rounds": rounds,
            "ratio": paired_ratio(rounds[str(GROWTH[1])], rounds[str(GROWTH[0])])}


def _weekend(config, progress, mitsuba_missing):
    """The One-Weekend-like scene through its camera: ours (the camera's grid; and as a new camera's first
    query), ours by brute force, the hand-written brute force and Mitsuba, seconds per query, and the build time."""
    centers, radii = (x.astype(np.float32) for x in weekend.spheres())
    origin, directions = weekend.camera(config.weekend_width)
    scene, _, build = _built(centers, radii)
    brute = by_brute_force(centers, radii)
    functions = {"ours t+index": partial(scene.intersect, origin, directions),
                 "ours hit only": partial(scene.intersect, origin, directions, need=("hit",)),
                 NEW_CAMERA: partial(_new_camera, scene, origin, directions),
                 "ours by brute force": partial(brute.intersect, origin, directions),
                 "numba brute force (hand-written)": partial(baselines.numba_closest_hit, origin, directions,
                                                             centers, radii)}
    if mitsuba_missing is None:
        functions["mitsuba 3 llvm"] = mitsuba_peer.closest_hit_timer(origin, directions, centers, radii)
    rounds = block_rounds(functions, config.repeats, lambda what: progress(f"One Weekend: {what}"),
                          rounds=config.rounds)
    times = {name: min(values) for name, values in rounds.items()}
    rays = len(directions)
    agree = np.mean(scene.intersect(origin, directions).index == brute.intersect(origin, directions).index)
    return {"spheres": len(radii), "rays": rays, "build_seconds": build, "seconds": times, "rounds": rounds,
            "ns_per_ray": {k: v / rays * 1e9 for k, v in times.items()}, "index_agreement": float(agree)}


def _front_door(config, progress):
    """roots() as a user calls it (float32 unit directions; one camera origin and sphere, or one each per ray)
    against the hand-written Numba stable loop on the same rays as full arrays, and the bare stream of the same
    memory traffic (baselines.stream), at 1 thread and all threads, each in a block of its own (a call after a long
    single-threaded one finds the other threads asleep). Each contender's blocks at the two thread counts follow
    one another, in turn first, round by round: a row per count with the least of its round medians, and each
    round's."""
    import numba

    from ..kernels.roots import roots

    rng = np.random.default_rng(7)
    n = config.rays
    d = rng.normal(size=(n, 3)) * [0.3, 0.3, 1.0] + [0.0, 0.0, 1.0]
    d = (d / np.linalg.norm(d, axis=1, keepdims=True)).astype(np.float32)
    o, c, r = np.array([0.1, -0.2, -5.0], np.float32), np.array([0.3, 0.2, 0.1], np.float32), np.float32(1.5)
    full_o, full_c, full_r = np.tile(o, (n, 1)), np.tile(c, (n, 1)), np.full(n, r)
    own_o = (full_o + rng.uniform(-0.1, 0.1, (n, 3))).astype(np.float32)
    own_c = (full_c + rng.uniform(-0.1, 0.1, (n, 3))).astype(np.float32)
    own_r = (full_r * rng.uniform(0.9, 1.1, n)).astype(np.float32)
    functions = {"roots() shared origin and sphere": partial(roots, o, d, c, r),
                 "roots() per-ray origin and sphere": partial(roots, own_o, d, own_c, own_r),
                 "numba stable (hand-written), full arrays": partial(baselines.numba_stable, full_o, d, full_c,
                                                                     full_r),
                 "numba stable (hand-written), per ray": partial(baselines.numba_stable, own_o, d, own_c, own_r),
                 "sympy.lambdify textbook, full arrays": partial(baselines.lambdify_textbook, full_o, d, full_c,
                                                                 full_r),
                 STREAM: partial(baselines.stream, d)}
    counts, before = sorted({1, numba.config.NUMBA_NUM_THREADS}), numba.get_num_threads()
    rounds = {threads: {name: [] for name in functions} for threads in counts}
    try:
        for round_ in range(config.rounds):
            for name, function in functions.items():
                for threads in counts if round_ % 2 == 0 else counts[::-1]:
                    numba.set_num_threads(threads)
                    (seconds,) = block_rounds({name: function}, config.repeats, rounds=1)[name]
                    rounds[threads][name].append(seconds)
                progress(f"front door round {round_ + 1}/{config.rounds}: {name}")
    finally:
        numba.set_num_threads(before)
    best = {threads: {name: min(values) for name, values in rounds[threads].items()} for threads in counts}
    return [{"threads": threads, "rays": n, "seconds": best[threads], "rounds": rounds[threads],
             "ns_per_ray": {k: v / n * 1e9 for k, v in best[threads].items()}} for threads in counts]


def _mitsuba_accuracy(config, robust):
    """First-hit error of Mitsuba and of our robust per regime (float32), on the same rays."""
    rows = []
    for regime in REGIMES:
        sample = generate(regime, config.stress_rays, np.float32)
        exact = exact_roots(*sample)
        theirs = compare_first_hit(exact, mitsuba_peer.first_hit_distances(*sample))
        ours = compare_first_hit(exact, first_hit(*robust(*sample)))
        rows.append({"regime": regime, "mitsuba": theirs, "robust": ours})
    return rows


def _ratios(seconds, closest, front=(), weekend_row=None, growth=None):
    """The ratios that have targets, from this run: throughput ratios (>1: ours faster) and cost ratios; those
    between contenders timed in blocks (Mitsuba, thread counts, sphere counts) are medians of round-by-round
    ratios."""
    def at(method, backend, dtype):
        return seconds[f"{method} [{backend}] {dtype}"]

    robust32 = at("robust", "numba", "float32")
    out = {"robust numba / hand-written numba stable, float32 (throughput)":
               at(BASELINE_NUMBA, "baseline", "float32") / robust32,
           "robust numba / sympy.lambdify textbook, float32 (throughput)":
               at(BASELINE_LAMBDIFY, "baseline", "float32") / robust32}
    for backend in BACKENDS:
        for dtype in DTYPES:
            out[f"robust / textbook cost, {backend} {dtype}"] = at("robust", backend, dtype) / at("textbook", backend,
                                                                                                  dtype)
    for row in closest:
        s, per_ray = row["seconds"], row["ns_per_ray"]  # the brute force takes a sample of the rays: per ray
        out[f"closest hit M={row['spheres']}: ours / numba brute force (throughput)"] = (
            per_ray["numba brute force (hand-written)"] / per_ray["ours t+index"])
        out[f"closest hit M={row['spheres']}: hit-only / t query (cost)"] = paired_ratio(
            row["rounds"]["ours hit only"], row["rounds"]["ours t+index"])
        if "mitsuba 3 llvm" in s:
            name = f"closest hit M={row['spheres']}: ours / mitsuba 3 (throughput)"
            out[name] = paired_ratio(row["rounds"]["mitsuba 3 llvm"], row["rounds"]["ours t+index"])
        if row["spheres"] == 65536:
            out["Scene of 65536 spheres and its tree (seconds)"] = row["build_seconds"]
    if growth is not None:
        out["closest hit: ns/ray at M=65536 / at M=256 (growth)"] = growth["ratio"]
    new = {row["spheres"]: row["seconds"][NEW_CAMERA] for row in closest if NEW_CAMERA in row["seconds"]}
    if set(GROWTH) <= set(new):  # beside the growth (least medians: their blocks are minutes apart)
        out["closest hit, new camera: ns/ray at M=65536 / at M=256 (growth)"] = new[GROWTH[1]] / new[GROWTH[0]]
    if weekend_row and "mitsuba 3 llvm" in weekend_row["seconds"]:
        s = weekend_row["rounds"]
        out["closest hit, One Weekend: ours / mitsuba 3 (throughput)"] = paired_ratio(s["mitsuba 3 llvm"],
                                                                                        s["ours t+index"])
        out["closest hit, One Weekend: ours as a new camera / mitsuba 3 (throughput)"] = paired_ratio(
            s["mitsuba 3 llvm"], s[NEW_CAMERA])
    by_threads = {row["threads"]: row["seconds"] for row in front}
    rounds = {row["threads"]: row["rounds"] for row in front}
    if 1 in by_threads:
        one = by_threads[1]
        hand = one["numba stable (hand-written), full arrays"]
        out["front door, 1 thread: roots() shared origin and sphere / hand-written numba stable (throughput)"] = (
            hand / one["roots() shared origin and sphere"])
        out["front door, 1 thread: roots() per-ray origin and sphere / hand-written numba stable (throughput)"] = (
            one["numba stable (hand-written), per ray"] / one["roots() per-ray origin and sphere"])
        if max(by_threads) > 1:
            for name, label in (("roots() shared origin and sphere", "roots() shared"), (STREAM, "bare stream")):
                out[f"front door: {label}, all threads / 1 thread (throughput)"] = paired_ratio(
                    rounds[1][name], rounds[max(rounds)][name])
    return out


def _targets(ratios):
    """Each target with this run's value, whether it is met, and the value of the ratio BESIDE it and what that is
    (or None)."""
    targets = []
    for name, comparison, bound in TARGETS:
        if name in ratios:
            beside, label = BESIDE.get(name, (None, None))
            targets.append({"name": name, "value": ratios[name], "comparison": comparison, "bound": bound,
                            "met": bool(_COMPARE[comparison](ratios[name], bound)), "beside": ratios.get(beside),
                            "beside_label": label})
    return targets


def throughput_table(all_entries, config, progress, quiet=False):
    """Each entry timed on the same ordinary rays (config.rays, config.repeats) and its max ULP over every stress
    regime (config.stress_rays a regime), as rows with the Pareto front of its dtype: (rows, seconds by name,
    stress rows). The entries must include the NumPy textbook baseline of each dtype (the rows' yardstick)."""
    seconds = _throughput(all_entries, config, progress)
    progress("error of every entry in every regime")
    errors, stress_rows = _errors(all_entries, config, quiet)
    points = {}
    for e in all_entries:
        points.setdefault(e.dtype, {})[e.name] = (seconds[e.name], errors[e.name]["max_ulp"])
    front = set().union(*(pareto(p) for p in points.values()))
    table = [{"name": e.name, "method": e.method, "backend": e.backend, "dtype": e.dtype,
              "ns_per_ray": seconds[e.name] / config.rays * 1e9, "rays_per_s": config.rays / seconds[e.name],
              "vs_numpy_textbook": seconds[f"{BASELINE_NUMPY} [baseline] {e.dtype}"] / seconds[e.name],
              "pareto": e.name in front, **errors[e.name]} for e in all_entries]
    return table, seconds, stress_rows


def measure_all(config, quiet=False):
    """The whole benchmark as a JSON-ready dict; progress lines go to stderr unless ``quiet``."""
    missing = mitsuba_peer.unavailable()
    all_entries = contenders.entries(DTYPES, BACKENDS)
    progress = Progress("bench", quiet=quiet).step
    table, seconds, stress_rows = throughput_table(all_entries, config, progress, quiet)
    regime_costs = _regime_costs(config, progress)
    closest, growth_queries = _closest_hit(config, progress, missing)
    growth = _growth(growth_queries, config, progress)
    del growth_queries
    weekend_row = _weekend(config, progress, missing)
    progress("secondary rays: a diffuse bounce and a shadow ray from each hit of the One-Weekend camera and others")
    secondary_rows = secondary.rows(config, progress, missing)
    progress("spawned rays in every regime: self-hits and lost far sides, decided exactly")
    spawn = spawn_rows(n=config.spawn_rays, mitsuba=missing is None)
    front = _front_door(config, progress)
    shown = {e.name: e.method for e in all_entries if e.backend in ("numba", "baseline")}
    stress = [{**row, "method": shown[row["method"]]} for row in stress_rows if row["method"] in shown]
    progress("robust's closest hit (Scene.intersect) in every regime")
    stress += measure_closest(rays=config.stress_rays, quiet=quiet)
    ratios = {**_ratios(seconds, closest, front, weekend_row, growth), **secondary.ratios(secondary_rows)}
    result = {"machine": machine.describe(), "config": config.__dict__, "throughput": table,
              "ratios": ratios, "targets": _targets(ratios), "closest_hit": closest, "growth": growth,
              "weekend": weekend_row, "secondary": secondary_rows, "spawn": spawn,
              "front_door": front, "stress": stress, "regime_costs": regime_costs}
    if missing is None:
        progress("Mitsuba 3 first-hit accuracy, one sphere per ray")
        robust = contenders.ours(("robust",), backend="numba")["robust"]
        result["mitsuba"] = {"version": mitsuba_peer.version(), "accuracy": _mitsuba_accuracy(config, robust)}
    else:
        result["mitsuba"] = {"skipped": missing}
    return result

