"""The notebooks' figures: every plot is drawn here, from the package's results, so notebooks only call.

Each function returns a closed matplotlib Figure: Jupyter shows it once, and no pyplot state is left behind.
"""

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

COLORS = {"secant": "tab:green", "tangent": "tab:orange", "miss": "tab:red"}


def _closed(fig):
    plt.close(fig)
    return fig


def _planar(case):
    """A case drawn in the plane z = 0: its origin, direction and center as float pairs."""
    vectors = (case.origin, case.direction, case.center)
    if any(v[2] != 0 for v in vectors):
        raise ValueError("case: expected a ray and a sphere in the plane z = 0 (third entries 0) to draw it")
    return [np.array([float(v[0]), float(v[1])]) for v in vectors]


def three_cases(cases):
    """Secant, tangent and miss side by side: the ray, the sphere's section, D to the line, the points found."""
    if not cases:
        raise ValueError("cases: expected at least one RaySphere")
    fig, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 4.0), squeeze=False)
    for ax, case in zip(axes[0], cases):
        o, d, c = _planar(case)
        r = float(case.radius)
        a = float(d @ (c - o))
        foot = o + a * d
        reach = max([float(t) for t in case.roots] + [np.linalg.norm(c - o) + r]) * 1.1
        ax.add_patch(plt.Circle(c, r, fill=False, lw=2, color="tab:blue"))
        ax.annotate("", xy=o + reach * d, xytext=o, arrowprops=dict(arrowstyle="->", lw=1.5, color="black"))
        ax.plot(*zip(c, foot), ls="--", color="gray")
        ax.text(*(c + foot) / 2, "  D", color="gray", va="center")
        ax.plot(*c, "+", color="tab:blue", ms=10)
        ax.plot(*o, "ko", ms=4)
        ax.text(*o, " o", va="top")
        for n, p in enumerate(case.points, 1):
            ax.plot(float(p[0]), float(p[1]), "o", color=COLORS[case.case], ms=8)
            ax.text(float(p[0]), float(p[1]), f"  p{n}" if len(case.points) > 1 else "  p", color=COLORS[case.case])
        ax.set_title(f"{case.case}: D {case.relation} r", color=COLORS[case.case])
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
        corners = np.array([o, o + reach * d, c - r, c + r])
        ax.set_xlim(corners[:, 0].min() - 0.5, corners[:, 0].max() + 0.5)
        ax.set_ylim(corners[:, 1].min() - 0.5, corners[:, 1].max() + 0.5)
    fig.tight_layout()
    return _closed(fig)


# --- Notebook 03: distant unit spheres in float32, in the spirit of Ray Tracing Gems ch. 7, fig. 3 ---

DISTANCES = (100, 200, 2000, 4100)
LIGHT = np.array([-0.5, 0.6, -1.0]) / np.linalg.norm([-0.5, 0.6, -1.0])


def camera_rays(distance, pixels=96, dtype=np.float32, fill=0.8):
    """A pinhole camera at 0 looking down +z at a unit sphere ``distance`` away that fills ``fill`` of the frame.

    Returns (origin (3,), directions (pixels², 3), centers (1, 3), radii (1,)) in ``dtype``; directions are
    normalised in float64 and then rounded, as a renderer storing float32 rays would.
    """
    if not distance > 1:
        raise ValueError(f"distance: expected a number > 1 (the camera outside the unit sphere), got {distance!r}")
    if not (isinstance(pixels, (int, np.integer)) and pixels >= 2):
        raise ValueError(f"pixels: expected an integer ≥ 2, got {pixels!r}")
    half_width = np.tan(np.arcsin(1.0 / distance) / fill)
    u = ((np.arange(pixels) + 0.5) / pixels * 2 - 1) * half_width
    x, y = np.meshgrid(u, -u)
    directions = np.stack([x, y, np.ones_like(x)], axis=-1).reshape(-1, 3)
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return (np.zeros(3, dtype), directions.astype(dtype), np.array([[0.0, 0.0, distance]], dtype),
            np.array([1.0], dtype))


def _rows(origin, directions, centers, radii):
    """The camera's shared origin and its one sphere as a row per ray: ``roots`` then takes the per-row kernels
    the notebook's race (measure/race.py) compiles too, not kernels of their own for a shared origin and sphere."""
    rows = len(directions)
    return np.tile(origin, (rows, 1)), directions, np.tile(centers, (rows, 1)), np.repeat(radii, rows)


def shaded(method, distance, pixels=96, dtype=np.float32):
    """One distant sphere as ``roots`` sees it: Lambert shading of the normal at the first root ≥ 0 (point and
    normal rounded to ``dtype``, as a renderer storing them would), NaN for a miss."""
    from ..kernels.roots import roots
    from ..measure.metrics import first_hit

    origin, directions, centers, radii = camera_rays(distance, pixels, dtype)
    t = first_hit(*roots(*_rows(origin, directions, centers, radii), method=method))
    hit = np.isfinite(t)
    with np.errstate(invalid="ignore"):
        point = (origin + np.where(hit, t, 0).astype(dtype)[:, None] * directions).astype(dtype)
        normal = ((point - centers[0]) / radii[0]).astype(dtype)
    lambert = np.clip(normal.astype(np.float64) @ LIGHT, 0.0, 1.0)
    return np.where(hit, 0.1 + 0.9 * lambert, np.nan).reshape(pixels, pixels)


def _errors(methods, distance, pixels, dtype):
    """Per method, per pixel: the ULP error of ``roots(...)``'s t_near against the exact root of the same float rays.

    NaN where the exact line misses and the method agrees; inf where the method gets hit or miss wrong.
    """
    from ..kernels.roots import roots
    from ..measure.exact import exact_roots

    origin, directions, centers, radii = camera_rays(distance, pixels, dtype)
    exact = exact_roots(origin, directions, centers[0], radii[0])
    out = {}
    for method in methods:
        t_near, t_far = roots(*_rows(origin, directions, centers, radii), method=method)
        error, _ = exact.ulp_error(t_near, t_far)
        wrong = exact.hit != ~np.isnan(t_near)
        out[method] = np.where(wrong, np.inf, error).reshape(pixels, pixels)
    return out


@dataclass(frozen=True)
class PixelErrors:
    """The ULP error of t_near per pixel for each method and distance; shows as a summary table in notebooks."""

    methods: tuple
    distances: tuple
    dtype: str
    errors: dict  # (method, distance) -> (pixels, pixels) array

    def rows(self):
        """(method, distance, median ULP, max ULP, hit/miss wrong) over the pixels where the sphere is."""
        out = []
        for method in self.methods:
            for distance in self.distances:
                e = self.errors[method, distance]
                finite = e[np.isfinite(e)]
                out.append((method, distance, float(np.median(finite)), float(finite.max()), int(np.isinf(e).sum())))
        return out

    def _lines(self):
        header = ("method", "distance", "median ULP", "max ULP", "hit/miss wrong")
        return [header] + [(m, str(d), f"{med:.3g}", f"{mx:.3g}", str(w)) for m, d, med, mx, w in self.rows()]

    def _repr_markdown_(self):
        lines = self._lines()
        return "\n".join(["| " + " | ".join(lines[0]) + " |", "|" + " --- |" * len(lines[0])]
                         + ["| " + " | ".join(row) + " |" for row in lines[1:]])

    def __repr__(self):
        lines = self._lines()
        widths = [max(len(row[i]) for row in lines) for i in range(len(lines[0]))]
        return "\n".join("  ".join(cell.rjust(w) for cell, w in zip(row, widths)) for row in lines)


def pixel_errors(methods=("textbook", "robust"), distances=DISTANCES, pixels=64, dtype=np.float32):
    """The per-pixel ULP errors of each method on each distant sphere, against exact roots of the same rays."""
    errors = {}
    for distance in distances:
        for method, e in _errors(methods, distance, pixels, dtype).items():
            errors[method, distance] = e
    return PixelErrors(tuple(methods), tuple(distances), np.dtype(dtype).name, errors)


def distant_spheres(methods=("textbook", "robust"), distances=DISTANCES, pixels=96, dtype=np.float32):
    """One row per method, one column per distance: each unit sphere framed to the same size, shaded by its normals."""
    fig, axes = plt.subplots(len(methods), len(distances), figsize=(2.4 * len(distances), 2.5 * len(methods)),
                             squeeze=False)
    background = plt.get_cmap("gray").with_extremes(bad="midnightblue")
    for row, method in zip(axes, methods):
        for ax, distance in zip(row, distances):
            ax.imshow(shaded(method, distance, pixels, dtype), cmap=background, vmin=0, vmax=1,
                      interpolation="nearest")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"{method}, distance {distance}", fontsize=9)
    fig.suptitle(f"unit spheres seen in {np.dtype(dtype).name}", fontsize=11)
    fig.tight_layout()
    return _closed(fig)


def error_heatmap(errors):
    """``pixel_errors(...)`` as images: the ULP error of t_near per pixel (log colours); red where hit/miss is wrong."""
    from matplotlib.colors import LogNorm

    methods, distances = errors.methods, errors.distances
    fig, axes = plt.subplots(len(methods), len(distances), figsize=(2.2 * len(distances) + 1.2, 2.3 * len(methods)),
                             squeeze=False, layout="constrained")
    cmap = plt.get_cmap("viridis").with_extremes(bad="white", over="red")
    norm = LogNorm(vmin=0.5, vmax=1e5)
    for column, distance in enumerate(distances):
        for row, method in enumerate(methods):
            ax = axes[row][column]
            shown = np.clip(errors.errors[method, distance], 0.5, 1e9)  # inf (hit/miss wrong) -> over: red
            image = ax.imshow(shown, cmap=cmap, norm=norm, interpolation="nearest")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"{method}, distance {distance}", fontsize=9)
    fig.colorbar(image, ax=axes, extend="max", shrink=0.9,
                 label=f"ULP error of t_near ({errors.dtype})\nred: hit or miss wrong")
    return _closed(fig)


def time_against_error(result):
    """Run time per ray against the max ULP error over every stress regime, one panel per dtype, from ``bench``.

    Colour is the method (grey for the hand-written baselines), the marker the backend; the green steps are
    the Pareto front (nothing else is both faster and more accurate).
    """
    rows = result["throughput"]
    dtypes = list(dict.fromkeys(row["dtype"] for row in rows))
    names = list(dict.fromkeys(row["method"] for row in rows if row["backend"] != "baseline"))
    colours = {name: plt.get_cmap("tab10")(i) for i, name in enumerate(names)}
    markers = {"numpy": "s", "numba": "o"}
    baselines = list(dict.fromkeys(row["method"] for row in rows if row["backend"] == "baseline"))
    markers.update({name: "^vDP"[i % 4] for i, name in enumerate(baselines)})
    fig, axes = plt.subplots(1, len(dtypes), figsize=(5.2 * len(dtypes) + 2.8, 4.4), squeeze=False,
                             layout="constrained")
    for ax, dtype in zip(axes[0], dtypes):
        mine = [row for row in rows if row["dtype"] == dtype]
        for row in mine:
            baseline = row["backend"] == "baseline"
            ax.scatter(max(row["max_ulp"], 0.1), row["ns_per_ray"], s=45, zorder=3,
                       color="0.5" if baseline else colours[row["method"]],
                       marker=markers[row["method"] if baseline else row["backend"]],
                       edgecolors="black" if baseline else "none",
                       label=row["method"] if baseline else f"{row['method']} [{row['backend']}]")
        front = sorted((max(row["max_ulp"], 0.1), row["ns_per_ray"]) for row in mine if row["pareto"])
        if front:
            ax.step(*zip(*front), where="post", color="tab:green", lw=1.5, zorder=2, label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"max error over all stress regimes (ULP of {dtype})")
        ax.set_ylabel("time per ray (ns)")
        ax.set_title(f"{dtype}: lower left is better", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize=8)
    return _closed(fig)


def closest_hit_growth(result):
    """ns/ray of the closest hit against the number of spheres M (log–log) on the camera frustum, from ``bench``:
    ours (from ``scene.GRID_FROM`` spheres the camera's direction grid), the brute force and Mitsuba 3 where it
    ran; the One-Weekend-like scene as single points at its M."""
    rows = result["closest_hit"]
    names = [n for n in ("ours t+index", "numba brute force (hand-written)", "mitsuba 3 llvm")
             if all(n in row["ns_per_ray"] for row in rows)]
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    for i, name in enumerate(names):
        colour = plt.get_cmap("tab10")(i)
        ax.plot([row["spheres"] for row in rows], [row["ns_per_ray"][name] for row in rows], "o-", color=colour,
                label=name)
        weekend = result.get("weekend")
        if weekend and name in weekend["ns_per_ray"]:
            ax.scatter(weekend["spheres"], weekend["ns_per_ray"][name], marker="*", s=140, color=colour,
                       edgecolors="black", zorder=3, label=f"{name}, One Weekend")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("spheres M")
    ax.set_ylabel("time per ray (ns)")
    ax.set_title("closest hit, float32, all threads: lower is better", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return _closed(fig)


def one_weekend(width=300, shading="normals", dtype=np.float32, brute_force=False):
    """The One-Weekend-like scene rendered through ``Scene.intersect``: (image (H, W, 3) in [0, 1], seconds of the
    intersect call). ``shading``: "normals" (n/2 + 1/2) or "diffuse" (Lambert under a sky light); misses show the
    sky's gradient. ``brute_force``: every sphere for every ray (the route that compiles least), not the camera's
    direction grid."""
    from time import perf_counter

    from ..measure import weekend
    from ..scene import Scene
    from ..scene.route import SWEEP

    if shading not in ("normals", "diffuse"):
        raise ValueError(f"shading: expected 'normals' or 'diffuse', got {shading!r}")
    centers, radii = (x.astype(dtype) for x in weekend.spheres())
    origin, directions = weekend.camera(width, dtype=dtype)
    scene, route = Scene(centers, radii), SWEEP if brute_force else None
    # The very query once before timing, so that what it compiles (or loads) is not timed: a smaller one may take
    # another route (a grid only from enough rays) or the one-thread loops.
    scene.intersect(origin, directions, need=("hit", "normal"), route=route)
    start = perf_counter()
    hits = scene.intersect(origin, directions, need=("hit", "normal"), route=route)
    seconds = perf_counter() - start
    up = 0.5 * (directions[:, 1:2].astype(np.float64) + 1)
    sky = (1 - up) * np.ones(3) + up * np.array([0.5, 0.7, 1.0])
    normal = np.nan_to_num(hits.normal.astype(np.float64))
    if shading == "normals":
        colour = 0.5 * (normal + 1)
    else:
        light = np.array([0.3, 1.0, 0.2]) / np.linalg.norm([0.3, 1.0, 0.2])
        colour = (0.15 + 0.85 * np.clip(normal @ light, 0, 1))[:, None] * np.array([0.8, 0.75, 0.7])
    image = np.where(hits.hit[:, None], colour, sky)
    return image.reshape(-1, width, 3).clip(0, 1), seconds
