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
