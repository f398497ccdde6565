"""The benchmark's results as a text table, a Markdown report (docs/benchmarks.md) and a time-against-error plot."""

import os
from pathlib import Path

from ..answers.interpret import SUPERSCRIPTS
from ..measure.metrics import ROBUST_BOUND_ULPS
from ..measure.stress_table import cell, failures, format_matrix
from ..measure.tables import markdown as markdown_table
from ..measure.tables import plain

REGENERATE = "derivations bench --markdown docs/benchmarks.md --plot docs/benchmarks.png"


def _ulp(value):
    """A ULP figure, short."""
    return f"{value:.3g}" if value < 1e4 else f"{value:.2g}"


def _rows(result):
    """The throughput table as rows of strings, with a header."""
    lines = [("method", "backend", "dtype", "ns/ray", "Mrays/s", "× numpy textbook", "max ULP", "worst regime",
              "hit/miss", "sign", "nan/inf", "Pareto")]
    for row in result["throughput"]:
        lines.append((row["method"], row["backend"], row["dtype"], f"{row['ns_per_ray']:.2f}",
                      f"{row['rays_per_s'] / 1e6:.1f}", f"{row['vs_numpy_textbook']:.2f}", _ulp(row["max_ulp"]),
                      str(row["worst_regime"]), str(row["disagreements"]), str(row["sign_errors"]),
                      str(row["nonfinite"]), "yes" if row["pareto"] else ""))
    return lines


def _pairs(result):
    """The brute force's budget of ray–sphere pairs per query in this run, as 2·10⁸."""
    work = result["config"]["brute_work"]
    mantissa, exponent = f"{work:.0e}".split("e")
    return f"{mantissa}·10{str(int(exponent)).translate(SUPERSCRIPTS)}"


def _closest_rows(result):
    """The closest-hit table: ns/ray of each contender per sphere count."""
    names = list(dict.fromkeys(k for row in result["closest_hit"] for k in row["ns_per_ray"]))
    lines = [("spheres", "rays", "brute-force rays", *(f"{n} ns/ray" for n in names), "index agreement",
              "hit fraction")]
    for row in result["closest_hit"]:
        lines.append((str(row["spheres"]), str(row["rays"]), str(row["brute_force_rays"]),
                      *(f"{row['ns_per_ray'][n]:.2f}" for n in names),
                      f"{row['index_agreement']:.6f}", f"{row['hit_fraction']:.3f}"))
    return lines


def _front_door_rows(result):
    """The front-door table: ns/ray of roots() and the hand-written loops per thread count."""
    names = list(dict.fromkeys(k for row in result["front_door"] for k in row["ns_per_ray"]))
    lines = [("threads", *(f"{n} ns/ray" for n in names))]
    for row in result["front_door"]:
        lines.append((str(row["threads"]), *(f"{row['ns_per_ray'][n]:.2f}" for n in names)))
    return lines


def _growth_lines(result):
    """The growth target's own measurement: its two queries timed block by block in turn."""
    growth = result.get("growth")
    if not growth:
        return []
    low, high = growth["spheres"]
    times = {m: sorted(growth["rounds"][str(m)]) for m in (low, high)}
    return [f"Growth: ours at M = {high} and M = {low} on the same rays, timed again block by block in turn over "
            f"{len(times[low])} rounds: the median of the round-by-round ratios {growth['ratio']:.2f} (round "
            f"medians {1e3 * times[high][0]:.1f}–{1e3 * times[high][-1]:.1f} ms and "
            f"{1e3 * times[low][0]:.1f}–{1e3 * times[low][-1]:.1f} ms).", ""]


def _weekend_rows(result):
    """The One-Weekend-like scene: ns/ray of each contender, and the build time."""
    row = result["weekend"]
    return [("spheres", "rays", *(f"{n} ns/ray" for n in row["ns_per_ray"]), "build (s)"),
            (str(row["spheres"]), str(row["rays"]), *(f"{v:.2f}" for v in row["ns_per_ray"].values()),
             f"{row['build_seconds']:.4f}")]


def _secondary_rows(result):
    """Bounce and shadow rays from each scene's camera hits: ns/ray of each contender."""
    rows = result["secondary"]
    return [("scene", "spheres", "rays", *(f"{n} ns/ray" for n in rows[0]["ns_per_ray"])),
            *((row["scene"], str(row["spheres"]), str(row["rays"]), *(f"{v:.1f}" for v in row["ns_per_ray"].values()))
              for row in rows)]


def _spawn_rows(result):
    """Self-hits and lost far sides per regime, dtype and spawning strategy, and spawn's largest offset."""
    strategies = list(dict.fromkeys(r["strategy"] for r in result["spawn"]))
    lines = [("regime", "dtype", "hits", "refused", *(f"{s}: self-hits / lost" for s in strategies),
              "spawn max offset (ULPs)")]
    cells = {}
    for r in result["spawn"]:
        cells.setdefault((r["regime"], r["dtype"]), {})[r["strategy"]] = r
    for (regime, dtype), by in cells.items():
        spawn = by["spawn"]
        lines.append((regime, dtype, str(spawn["hits"]), str(spawn["refused"]),
                      *(f"{by[s]['self_hits']} / {by[s]['lost_far_sides']}" if s in by else "–" for s in strategies),
                      f"{spawn.get('max_offset_ulps', 0):.1f}"))
    return lines


def _spawn_verdict(result):
    """Whether spawned rays met their contract in every regime and dtype of the run."""
    rows = [r for r in result["spawn"] if r["strategy"] == "spawn"]
    bad = [f"{r['regime']} {r['dtype']}" for r in rows
           if r["self_hits"] or r["lost_far_sides"] or r.get("max_offset_ulps", 0) > 16]
    return ("spawned rays: 0 self-hits, 0 lost far sides, offsets ≤ 16 ULPs in every regime and dtype: "
            + ("yes" if not bad else "NO in " + ", ".join(bad)))


def _regime_cost_rows(result):
    """The cost-by-regime table: ns/ray of textbook, stable and robust (Numba) per regime and dtype."""
    names = list(result["regime_costs"][0]["ns_per_ray"])
    lines = [("regime", "dtype", *(f"{n} ns/ray" for n in names), "robust / stable")]
    for row in result["regime_costs"]:
        ns = row["ns_per_ray"]
        lines.append((row["regime"], row["dtype"], *(f"{ns[n]:.2f}" for n in names),
                      f"{ns['robust'] / ns['stable']:.2f}"))
    return lines


def _mitsuba_rows(result):
    """Mitsuba's and robust's first-hit error per regime, side by side."""
    lines = [("regime", "mitsuba max ULP", "mitsuba median", "mitsuba hit/miss", "robust max ULP", "robust median",
              "robust hit/miss", "ours ≤ theirs")]
    for row in result["mitsuba"].get("accuracy", []):
        theirs, ours = row["mitsuba"], row["robust"]
        lines.append((row["regime"], _ulp(theirs["t_first"]["max"] or 0),
                      _ulp(theirs["t_first"]["median"] or 0), str(theirs["disagreements"]),
                      _ulp(ours["t_first"]["max"] or 0), _ulp(ours["t_first"]["median"] or 0),
                      str(ours["disagreements"]), "yes" if _ours_no_worse(row) else "NO"))
    return lines


def _ours_no_worse(row):
    """Robust's first-hit error and hit/miss count are no worse than Mitsuba's in this regime."""
    theirs, ours = row["mitsuba"], row["robust"]
    return ((ours["t_first"]["max"] or 0) <= (theirs["t_first"]["max"] or 0)
            and ours["disagreements"] <= theirs["disagreements"])


def verdicts(result):
    """What the run shows, one line each: robust's bound, the Pareto front, the targets, Mitsuba."""
    broken = failures(result["stress"])
    where = "; ".join(f"{r['method']} {r['regime']} {r['dtype']}: {cell(r)}" for r in broken)
    lines = [f"robust within {ROBUST_BOUND_ULPS:g} ULP with no hit/miss, sign or NaN/inf errors in every regime: "
             + (f"NO (max ULP, h hit/miss, s sign, n NaN/inf): {where}" if broken else "yes")]
    for dtype in dict.fromkeys(row["dtype"] for row in result["throughput"]):
        on = [row["backend"] for row in result["throughput"]
              if row["dtype"] == dtype and row["method"] == "robust" and row["pareto"]]
        lines.append(f"robust on the Pareto front, {dtype}: " + (", ".join(on) if on else "NO"))
    for t in result["targets"]:
        beside = "" if t.get("beside") is None else f"; {t['beside_label']}: {t['beside']:.2f}"
        lines.append(f"{t['name']}: {t['value']:.2f} (target {t['comparison']} {t['bound']:g}: "
                     f"{'met' if t['met'] else 'NOT met'}{beside})")
    if "spawn" in result:
        lines.append(_spawn_verdict(result))
    if "accuracy" in result["mitsuba"]:
        worse = [row["regime"] for row in result["mitsuba"]["accuracy"] if not _ours_no_worse(row)]
        lines.append("robust's first-hit error ≤ Mitsuba 3's in every regime (float32): "
                     + ("yes" if not worse else "NO, worse in " + ", ".join(worse)))
    return lines


def _ratio_lines(result):
    """Every ratio of the run, one line each."""
    return [f"{name}: {value:.2f}" for name, value in result["ratios"].items()]


def text(result):
    """The report for a terminal."""
    m = result["machine"]
    parts = [f"machine: {m['cpu']}, {m['cores']} cores, {m['os']}, Python {m['python']}; {m['date']}",
             f"roots of {result['config']['rays']} rays (one sphere each), median of {result['config']['repeats']} "
             f"interleaved repeats; max ULP over every stress regime ({result['config']['stress_rays']} rays each)",
             plain(_rows(result), left=3), "", "verdicts:", *("  " + line for line in verdicts(result)), "",
             "ratios from this run:", *("  " + line for line in _ratio_lines(result)),
             "", "cost by regime (Numba):", plain(_regime_cost_rows(result), left=2), "",
             "closest hit from one camera origin, and from an origin per ray (float32):", plain(_closest_rows(result)),
             "", *(["One-Weekend-like scene (float32):", plain(_weekend_rows(result)), ""] if "weekend" in result
                   else []),
             *(["front door, roots() (float32):", plain(_front_door_rows(result)), ""] if "front_door" in result
               else []),
             *(["bounce and shadow rays from the One-Weekend camera's hits (float32):",
                plain(_secondary_rows(result)), ""] if "secondary" in result else []),
             *(["spawned rays, decided exactly (self-hits / lost far sides):", plain(_spawn_rows(result)), ""]
               if "spawn" in result else []),
             "max ULP per regime (Numba backend, baselines, robust closest hit):", format_matrix(result["stress"]), ""]
    if "skipped" in result["mitsuba"]:
        parts.append(result["mitsuba"]["skipped"])
    else:
        parts += [f"Mitsuba {result['mitsuba']['version']}: first-hit error on the same rays (float32)",
                  plain(_mitsuba_rows(result))]
    return "\n".join(parts)


def markdown(result, plot_path=None):
    """docs/benchmarks.md: machine, how to regenerate, the tables, the ratios and the plot."""
    m = result["machine"]
    packages = ", ".join(f"{k} {v}" for k, v in m["packages"].items() if v)
    out = ["# Benchmarks: run time against error", "",
           f"Regenerate with `{REGENERATE}` (on an idle machine; `--quick` for a smaller run).", "",
           f"Machine: {m['cpu']} ({m['simd']}), {m['cores']} cores, {m['os']}; "
           f"Python {m['python']}, {packages}. "
           f"Run {m['date']}. The machine is shared and noisy: compare ratios within this run, not absolute times.",
           "", "Ground truth (`derivations/measure/exact.py`): for the given floats, a = d·d, b = (o−c)·d, "
           "c = ‖o−c‖² − r² and Δ = b² − ac are computed exactly in integer arithmetic, so hit or miss is the exact "
           "sign of Δ; the roots are then bracketed with `math.isqrt` until both ends round to the same float "
           "(correct rounding). Errors are in ULPs of the output dtype. The regimes "
           "(`derivations/measure/regimes.py`) are named and seeded, with tilted random directions.", "",
           "## Verdicts of this run", "", *(f"- {line}" for line in verdicts(result)), "",
           "## Roots: time per ray against max error", "",
           f"{result['config']['rays']} rays, one sphere per ray (the `ordinary` regime), median of "
           f"{result['config']['repeats']} interleaved repeats. Max ULP: the larger of t_near and t_far over every "
           f"stress regime ({result['config']['stress_rays']} rays per regime and dtype), against exact roots of "
           "the same floats, counted where the exact root is a normal float. Hit/miss, sign and NaN/inf columns "
           "count rays over all regimes. Pareto: no entry of the same dtype is both faster and at most as wrong.",
           "", markdown_table(_rows(result)), ""]
    if plot_path:
        out += [f"![ns per ray against max ULP error]({os.path.basename(plot_path)})", ""]
    out += ["## Where each method fails", "",
            "Max ULP over both roots per regime and dtype (our methods on the Numba backend, the hand-written "
            "baselines, and robust's `Scene.intersect`: closest hit against the exact first root ≥ 0, and the "
            "hit-only query against whether that root exists). "
            "Flags count rays: h hit/miss disagreements with the exact discriminant sign, s sign errors, "
            "n NaN/inf where a finite root exists. `derivations stress` prints the full table (median, p99, max of "
            "each root).", "", "```", format_matrix(result["stress"]), "```", ""]
    out += ["## Ratios against their targets (this run)", "", *(f"- {line}" for line in _ratio_lines(result)), "",
            "## Cost by regime (Numba backend)", "",
            f"Median ns/ray on {result['regime_costs'][0]['rays']} rays of each regime: the lanes robust's error "
            "bound flags go on to more precise programs (float32: compensated float64, then exact), so its cost "
            "depends on the regime.", "",
            markdown_table(_regime_cost_rows(result)), "",
            "## Closest hit (float32): one camera origin, and an origin per ray", "",
            "Ours is `Scene.intersect` (method robust): from the one camera origin a grid over the rays' "
            "directions from 8 spheres (each cell's spheres tested nearest first against its rays together), "
            "built with the sphere table of that origin for the camera's first query and kept for its next ones "
            "whose rays it covers (the column *new camera* times every query as a camera's first), from an "
            "origin per ray from 64 spheres a tree walked ray by ray (a node's 8 boxes in one float32 vector "
            "step), else every "
            "sphere swept; the brute force tests every sphere for every ray of an even "
            f"sample of the rays ({_pairs(result)} ray–sphere pairs at most); the index agreement is ours against "
            "our own brute force (robust, every sphere) on that sample; Mitsuba "
            "traverses Embree's tree (`llvm_ad_rgb`). Each contender "
            "is timed in a block of its own after a pause (median of the repeats; the least of the rounds' medians "
            "here, and each ratio against Mitsuba the median of the round-by-round ratios): timed "
            "call by call in turn, one contender's thread pool still spins on the cores while the other runs. "
            "The columns *origin per ray* repeat ours and the brute force with the camera origin moved by up to "
            "±0.05 per axis for each ray (as from a thin lens): no per-sphere work can be shared then.",
            "", markdown_table(_closest_rows(result)), "", *_growth_lines(result)]
    if "weekend" in result:
        out += ["## Closest hit on a One-Weekend-like scene (float32)", "",
                "A ground sphere of radius 1000, ~480 spheres of radius 0.2 and three of radius 1, through its "
                "camera; ours through the query's direction grid (the ground listed in every cell its rays may reach, "
                "under each cell's own distance bound), by brute force, and Mitsuba.",
                "", markdown_table(_weekend_rows(result)), ""]
        if plot_path:
            out += [f"![closest hit: ns per ray against M]({_growth_path(plot_path).name})", ""]
    if "secondary" in result:
        out += ["## Bounce and shadow rays (float32)", "",
                "From each hit of a camera's rays (the One-Weekend scene's, and M spheres on a frustum as above): a "
                "diffuse bounce (closest hit) from the origin `Scene.spawn` gives, and a shadow ray toward a point "
                "light from `Scene.spawn_to` (hit-only, its t_max per ray); Mitsuba on the same rays "
                "(`ray_intersect_preliminary`, `ray_test`).",
                "", markdown_table(_secondary_rows(result)), ""]
    if "spawn" in result:
        out += ["## Spawned rays in every regime", "",
                "From each regime's hits, rays leave outward (a hemisphere about the normal, grazing ones included) "
                "and inward (reversed), decided in exact arithmetic: a *self-hit* is an outward ray that meets the "
                "sphere it leaves, a *lost far side* an inward ray whose origin is not strictly inside. *refused*: "
                "hits outside spawn's proof (a point not finite, or a sphere not wider than its error).",
                "", markdown_table(_spawn_rows(result)), ""]
    if "front_door" in result:
        out += ["## Front door: `roots()` as a user calls it (float32, unit directions)", "",
                "One camera origin and one sphere (shapes (3,), (3,), ()), or an origin and sphere per ray, against "
                "the hand-written Numba loop of the stable form on the same rays as full arrays. Each contender is "
                "timed in a block of its own, calls back to back as a user's loop makes them: timed call by call "
                "after `sympy.lambdify`'s single-threaded ~100 ms, each roots() call would first wake the idle "
                "threads. Each contender's blocks at the two thread counts follow one another (in turn first, round by "
                "round); the table keeps each count's least median, and the ratio between the counts is the "
                "median of the round-by-round ratios. The stream reads the directions and writes two floats per "
                "ray on every thread, and nothing else: roots()'s memory traffic, so its scaling is what this "
                "machine's memory allowed in the run (roots() computes too, and may scale further).", "",
                markdown_table(_front_door_rows(result)), ""]
    if "skipped" in result["mitsuba"]:
        out += ["## Mitsuba 3", "", result["mitsuba"]["skipped"], ""]
    else:
        out += [f"## Mitsuba {result['mitsuba']['version']}: first-hit error on the same rays (float32)", "",
                "Mitsuba returns the first root ≥ 0; ours is reduced to the same quantity. One sphere per ray "
                "(`scalar_rgb` variant).", "", markdown_table(_mitsuba_rows(result)), ""]
    return "\n".join(out)


def plot(result, path):
    """Write the time-against-error plot (the notebooks' ``figures.time_against_error``) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    from .figures import time_against_error

    time_against_error(result).savefig(path, dpi=110)
    if "weekend" in result:
        from .figures import closest_hit_growth

        closest_hit_growth(result).savefig(_growth_path(path), dpi=110)


def _growth_path(path):
    """Where ``plot`` puts the closest-hit growth plot: beside ``path``, ``_closest_hit`` added to its name."""
    path = Path(path)
    return path.with_name(f"{path.stem}_closest_hit{path.suffix}")
