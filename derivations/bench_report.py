"""The benchmark's results as a text table, a Markdown report (docs/benchmarks.md) and a time-against-error plot."""

import os

from .accuracy import format_matrix

REGENERATE = "derivations bench --markdown docs/benchmarks.md --plot docs/benchmarks.png"


def _ulp(value):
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


def _closest_rows(result):
    names = list(dict.fromkeys(k for row in result["closest_hit"] for k in row["ns_per_ray"]))
    lines = [("spheres", "rays", *(f"{n} ns/ray" for n in names), "index agreement", "hit fraction")]
    for row in result["closest_hit"]:
        lines.append((str(row["spheres"]), str(row["rays"]), *(f"{row['ns_per_ray'][n]:.2f}" for n in names),
                      f"{row['index_agreement']:.6f}", f"{row['hit_fraction']:.3f}"))
    return lines


def _mitsuba_rows(result):
    lines = [("regime", "mitsuba max ULP", "mitsuba median", "mitsuba hit/miss", "robust max ULP", "robust median",
              "robust hit/miss", "ours ≤ theirs")]
    for row in result["mitsuba"].get("accuracy", []):
        theirs, ours = row["mitsuba"], row["robust"]
        lines.append((row["regime"], *(_ulp(x["t_first"]["max"] or 0) for x in (theirs,)),
                      _ulp(theirs["t_first"]["median"] or 0), str(theirs["disagreements"]),
                      _ulp(ours["t_first"]["max"] or 0), _ulp(ours["t_first"]["median"] or 0),
                      str(ours["disagreements"]), "yes" if _ours_no_worse(row) else "NO"))
    return lines


def _ours_no_worse(row):
    """Robust's first-hit error and hit/miss count are no worse than Mitsuba's in this regime."""
    theirs, ours = row["mitsuba"], row["robust"]
    return ((ours["t_first"]["max"] or 0) <= (theirs["t_first"]["max"] or 0)
            and ours["disagreements"] <= theirs["disagreements"])


def _plain(lines):
    widths = [max(len(line[i]) for line in lines) for i in range(len(lines[0]))]
    return "\n".join("  ".join(c.rjust(w) if i >= 3 else c.ljust(w) for i, (c, w) in enumerate(zip(line, widths)))
                     .rstrip() for line in lines)


def _markdown_table(lines):
    return "\n".join(["| " + " | ".join(lines[0]) + " |", "|" + " --- |" * len(lines[0])]
                     + ["| " + " | ".join(line) + " |" for line in lines[1:]])


def _ratio_lines(result):
    return [f"{name}: {value:.2f}" for name, value in result["ratios"].items()]


def text(result):
    """The report for a terminal."""
    m = result["machine"]
    parts = [f"machine: {m['cpu']}, {m['cores']} cores, {m['os']}, Python {m['python']}; {m['date']}",
             f"roots of {result['config']['rays']} rays (one sphere each), median of {result['config']['repeats']} "
             f"interleaved repeats; max ULP over every stress regime ({result['config']['stress_rays']} rays each)",
             _plain(_rows(result)), "", "ratios from this run:", *("  " + line for line in _ratio_lines(result)),
             "", "closest hit from one camera origin (float32):", _plain(_closest_rows(result)), "",
             "max ULP per regime (Numba backend, baselines, robust closest hit):", format_matrix(result["stress"]), ""]
    if "skipped" in result["mitsuba"]:
        parts.append(result["mitsuba"]["skipped"])
    else:
        parts += [f"Mitsuba {result['mitsuba']['version']}: first-hit error on the same rays (float32)",
                  _plain(_mitsuba_rows(result))]
    return "\n".join(parts)


def markdown(result, plot_path=None):
    """docs/benchmarks.md: machine, how to regenerate, the tables, the ratios and the plot."""
    m = result["machine"]
    packages = ", ".join(f"{k} {v}" for k, v in m["packages"].items() if v)
    out = ["# Benchmarks: run time against error", "",
           f"Regenerate with `{REGENERATE}` (about ten minutes; `--quick` for a smoke run).", "",
           f"Machine: {m['cpu']}, {m['cores']} cores, {m['os']}; Python {m['python']}, {packages}. "
           f"Run {m['date']}. The machine is shared and noisy: compare ratios within this run, not absolute times.",
           "", "## Roots: time per ray against max error", "",
           f"{result['config']['rays']} rays, one sphere per ray (the `ordinary` regime), median of "
           f"{result['config']['repeats']} interleaved repeats. Max ULP: the larger of t_near and t_far over every "
           f"stress regime ({result['config']['stress_rays']} rays per regime and dtype), against exact roots of "
           "the same floats, counted where the exact root is a normal float. Hit/miss, sign and NaN/inf columns "
           "count rays over all regimes. Pareto: no entry of the same dtype is both faster and at most as wrong.",
           "", _markdown_table(_rows(result)), ""]
    if plot_path:
        out += [f"![ns per ray against max ULP error]({os.path.basename(plot_path)})", ""]
    out += ["## Where each method fails", "",
            "Max ULP over both roots per regime and dtype (our methods on the Numba backend, the hand-written "
            "baselines, and robust's `Scene.intersect` closest hit against the exact first root ≥ 0). "
            "Flags count rays: h hit/miss disagreements with the exact discriminant sign, s sign errors, "
            "n NaN/inf where a finite root exists. `derivations stress` prints the full table (median, p99, max of "
            "each root).", "", "```", format_matrix(result["stress"]), "```", ""]
    out += ["## Ratios asked for by issue 3 (this run)", "", *(f"- {line}" for line in _ratio_lines(result)), "",
            "## Closest hit from one camera origin (float32)", "", _markdown_table(_closest_rows(result)), ""]
    if "skipped" in result["mitsuba"]:
        out += ["## Mitsuba 3", "", result["mitsuba"]["skipped"], ""]
    else:
        out += [f"## Mitsuba {result['mitsuba']['version']}: first-hit error on the same rays (float32)", "",
                "Mitsuba returns the first root ≥ 0; ours is reduced to the same quantity. One sphere per ray "
                "(`scalar_rgb` variant).", "", _markdown_table(_mitsuba_rows(result)), ""]
    return "\n".join(out)


def plot(result, path):
    """Write the plot: ns/ray against max ULP error (log-log), one point per entry, the Pareto front per dtype."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    legend = [Line2D([], [], color="tab:green", label="Pareto front"),
              *(Line2D([], [], color=colour, marker=marker, linestyle="", label=label) for colour, marker, label in (
                  ("tab:red", "o", "robust (numba)"), ("tab:red", "s", "robust (numpy)"),
                  ("tab:blue", "o", "other methods (numba)"), ("tab:blue", "s", "other methods (numpy)"),
                  ("tab:gray", "o", "hand-written baselines")))]

    dtypes = list(dict.fromkeys(row["dtype"] for row in result["throughput"]))
    figure, axes = plt.subplots(1, len(dtypes), figsize=(7 * len(dtypes), 5.5), squeeze=False)
    for ax, dtype in zip(axes[0], dtypes):
        rows = [row for row in result["throughput"] if row["dtype"] == dtype]
        for row in rows:
            error = max(row["max_ulp"], 0.1)
            colour = "tab:red" if row["method"] == "robust" else ("tab:gray" if row["backend"] == "baseline"
                                                                  else "tab:blue")
            ax.scatter(error, row["ns_per_ray"], color=colour, marker="o" if row["backend"] != "numpy" else "s",
                       zorder=3)
            ax.annotate(f"{row['method']} [{row['backend']}]", (error, row["ns_per_ray"]), fontsize=7,
                        xytext=(4, 3), textcoords="offset points")
        front = sorted((max(r["max_ulp"], 0.1), r["ns_per_ray"]) for r in rows if r["pareto"])
        xs, ys = zip(*front)
        ax.step(xs, ys, where="post", color="tab:green", linewidth=1.5, label="Pareto front", zorder=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"max error over all stress regimes (ULP of {dtype}, log)")
        ax.set_ylabel("time per ray (ns, log)")
        ax.set_title(f"{dtype}: lower left is better")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(handles=legend, loc="upper right", fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
