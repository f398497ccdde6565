"""The notebooks' figures: every plot is drawn here, from the package's results, so notebooks only call.

Each function returns a closed matplotlib Figure: Jupyter shows it once, and no pyplot state is left behind.
"""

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
        ax.set_title(f"{case.case}: D {case._relation} r", color=COLORS[case.case])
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


def shaded(method, distance, pixels=96, dtype=np.float32):
    """The image of one distant sphere as ``Scene.intersect`` sees it: Lambert shading of the normals, NaN for a miss."""
    from .scene import Scene

    origin, directions, centers, radii = camera_rays(distance, pixels, dtype)
    hits = Scene(centers, radii).intersect(origin, directions, need=("hit", "normal"), method=method)
    lambert = np.clip(hits.normal.astype(np.float64) @ LIGHT, 0.0, 1.0)
    return np.where(hits.hit, 0.1 + 0.9 * lambert, np.nan).reshape(pixels, pixels)


def ulp_errors(method, distance, pixels=64, dtype=np.float32):
    """Per pixel, the ULP error of ``roots(...)``'s t_near against the exact root of the same float rays.

    NaN where the exact line misses and the method agrees; inf where the method gets hit or miss wrong.
    """
    from .exact import exact_roots
    from .scene import roots

    origin, directions, centers, radii = camera_rays(distance, pixels, dtype)
    t_near, t_far = roots(origin, directions, centers[0], radii[0], method=method)
    exact = exact_roots(origin, directions, centers[0], radii[0])
    error, _ = exact.ulp_error(t_near, t_far)
    wrong = exact.hit != ~np.isnan(t_near)
    return np.where(wrong, np.inf, error).reshape(pixels, pixels)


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


def error_heatmap(methods=("textbook", "robust"), distances=DISTANCES, pixels=64, dtype=np.float32):
    """The ULP error of t_near per pixel (log colour scale); red where the method gets hit or miss wrong."""
    from matplotlib.colors import LogNorm

    fig, axes = plt.subplots(len(methods), len(distances), figsize=(2.4 * len(distances) + 1, 2.5 * len(methods)),
                             squeeze=False)
    cmap = plt.get_cmap("viridis").with_extremes(bad="white", over="red")
    norm = LogNorm(vmin=0.5, vmax=1e6, clip=False)
    for row, method in zip(axes, methods):
        for ax, distance in zip(row, distances):
            errors = ulp_errors(method, distance, pixels, dtype)
            image = ax.imshow(np.where(errors == 0, 0.5, errors), cmap=cmap, norm=norm, interpolation="nearest")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"{method}, distance {distance}", fontsize=9)
    fig.colorbar(image, ax=axes, label=f"ULP error of t_near ({np.dtype(dtype).name}); red: hit/miss wrong",
                 extend="max")
    return _closed(fig)
