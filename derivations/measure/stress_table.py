"""The stress table: every method's error in every regime and dtype, against the exact roots of the same rays."""

import sys
import time

import numpy as np

from .exact import exact_roots
from .metrics import ROBUST_BOUND_ULPS, compare, compare_first_hit, max_ulp, within_bound
from .regimes import REGIMES, generate
from .tables import plain

DTYPES = ("float32", "float64")


class Progress:
    """Progress lines on stderr for work that takes more than a few seconds (silent when ``quiet``)."""

    def __init__(self, label, total=None, quiet=False, stream=None):
        self.label, self.total, self.done, self.quiet = label, total, 0, quiet
        self.stream = sys.stderr if stream is None else stream
        self.start = time.perf_counter()

    def step(self, what):
        """Report that one more unit of work, named ``what``, is starting."""
        self.done += 1
        if not self.quiet:
            elapsed = time.perf_counter() - self.start
            count = f" {self.done}/{self.total}" if self.total else ""
            print(f"[{self.label}{count} {elapsed:5.1f}s] {what}", file=self.stream, flush=True)


def measure(methods, *, regimes=tuple(REGIMES), dtypes=DTYPES, rays=10_000, seed=0, quiet=False):
    """Rows {regime, dtype, method, **metrics} for each regime × dtype × method (methods: name → callable).

    Each callable takes (origins, directions, centers, radii) and returns (t_near, t_far). The exact roots
    are computed once per regime and dtype and shared by every method.
    """
    progress = Progress("stress", len(regimes) * len(dtypes), quiet)
    rows = []
    for dtype in dtypes:
        for regime in regimes:
            progress.step(f"{regime} {dtype}: exact roots of {rays} rays, then {len(methods)} methods")
            sample = generate(regime, rays, np.dtype(dtype), seed)
            exact = exact_roots(*sample)
            for name, method in methods.items():
                with np.errstate(all="ignore"):  # at the ends of the range, plain formulas overflow: measured
                    t_near, t_far = method(*sample)
                rows.append({"regime": regime, "dtype": dtype, "method": name, **compare(exact, t_near, t_far)})
    return rows


def measure_closest(*, method="robust", regimes=tuple(REGIMES), dtypes=DTYPES, rays=1_000, seed=0, quiet=False):
    """Rows for ``Scene.intersect``: "<method> closest hit" (t against the exact first root ≥ 0) and
    "<method> hit only" (need=("hit",) against whether that root exists), per regime and dtype.

    Each ray is intersected with its own one-sphere Scene (t_min = 0), so the rays are the stress regimes' own.
    """
    from ..scene import Scene

    progress = Progress("closest hit", len(regimes) * len(dtypes), quiet)
    rows = []
    for dtype in dtypes:
        for regime in regimes:
            progress.step(f"{regime} {dtype}: Scene.intersect of {rays} rays, one sphere each, t and hit only")
            o, d, c, r = generate(regime, rays, np.dtype(dtype), seed)
            scenes = [Scene(c[i:i + 1], r[i:i + 1]) for i in range(rays)]
            t = np.array([s.intersect(o[i], d[i:i + 1], need=("t",), method=method).t[0]
                          for i, s in enumerate(scenes)])
            hit = np.array([s.intersect(o[i], d[i:i + 1], need=("hit",), method=method).hit[0]
                            for i, s in enumerate(scenes)])
            exact = exact_roots(o, d, c, r)
            rows.append({"regime": regime, "dtype": dtype, "method": f"{method} closest hit",
                         **compare_first_hit(exact, t)})
            hit_only = compare_first_hit(exact, np.where(hit, 0.0, np.inf), hit)  # only hit or not is compared
            rows.append({"regime": regime, "dtype": dtype, "method": f"{method} hit only", **hit_only,
                         "t_first": {"median": None, "p99": None, "max": None}, "range_errors": 0})
    return rows


def failures(rows, methods=("robust", "robust closest hit", "robust hit only"), ulps=ROBUST_BOUND_ULPS):
    """The rows of ``methods`` that break robust's bound (≤ ulps, no hit/miss, sign, NaN/inf or range errors)."""
    return [row for row in rows if row["method"] in methods and not within_bound(row, ulps)]


def _number(value):
    """A ULP figure in a short fixed width: 0.49, 12.3, 4.1e+09; '-' when nothing was comparable."""
    if value is None:
        return "-"
    return f"{value:.3g}" if value < 1e4 else f"{value:.2g}"


def format_table(rows):
    """The long table: one line per regime × dtype × method, median/p99/max ULP of both roots and the counts.

    A closest-hit row has one root, the first ≥ 0: its figures stand in the near columns.
    """
    header = ("regime", "dtype", "method", "near med", "p99", "max", "far med", "p99", "max",
              "hit/miss", "sign", "nan/inf", "range")
    lines = [header]
    for row in rows:
        near, far = (row["t_near"], row["t_far"]) if "t_near" in row else (row["t_first"], {})
        lines.append((row["regime"], row["dtype"], row["method"],
                      *(_number(s.get(k)) for s in (near, far) for k in ("median", "p99", "max")),
                      str(row["disagreements"]), str(row["sign_errors"]), str(row["nonfinite"]),
                      str(row.get("range_errors", 0))))
    return plain(lines, left=3)


def cell(row):
    """One row in short: max ULP over its roots ('-' if none compared), then h/s/n/o counts where non-zero."""
    flags = "".join(f" {tag}{row.get(key, 0)}" for tag, key in (("h", "disagreements"), ("s", "sign_errors"),
                                                              ("n", "nonfinite"), ("o", "range_errors"))
                    if row.get(key, 0))
    compared = any(row[k]["max"] is not None for k in ("t_near", "t_far", "t_first") if k in row)
    return (_number(max_ulp(row)) if compared else "-") + flags


def format_matrix(rows):
    """The summary: regime × dtype down, methods across; each cell the max ULP over both roots and flags."""
    methods = list(dict.fromkeys(row["method"] for row in rows))
    cells = {((row["regime"], row["dtype"]), row["method"]): cell(row) for row in rows}
    keys = list(dict.fromkeys((row["regime"], row["dtype"]) for row in rows))
    lines = [("regime", "dtype", *methods)]
    lines += [(regime, dtype, *(cells.get(((regime, dtype), m), "") for m in methods)) for regime, dtype in keys]
    return plain(lines, left=2)
