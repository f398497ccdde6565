"""A grid over the directions of a query's rays from one shared origin, listing per cell the spheres a ray through
it can hit, nearest first.

Directions are mapped by the gnomonic projection onto the plane one unit along the rays' mean direction w:
d ↦ (u, v) = (d·e₁, d·e₂) / (d·w), which keeps a pinhole camera's image plane uniform. A sphere with f = c − o at
depth Z = f·w > r/GLOBAL projects onto an ellipse whose bounding box is exact: the planes through o that hold e₂
and touch the sphere are u = (XZ ± r√(X² + Z² − r²)) / (Z² − r²) (and likewise v with Y), widened past their
rounding. A sphere the origin is inside, or too wide or too near the plane Z = 0 for that box, is listed in every
cell; one wholly behind it in none. Each entry carries a lower bound of its sphere's distance ‖f‖ − r (for a
sphere in every cell, of the nearest root over the cell's directions: a ground seen ahead lies far off), and the
lists are ordered by it (sorted cell by cell), so a ray stops at the first entry beyond its best t. The cell
size minimises a cost model (entries built, entries read by a register of rays, cells); a query whose rays
spread too wide, or whose rays would read more than READS entries each, gets no grid (the tree takes it), and so
does a query too small to pay for the grid's build (route.py)."""

import math
from typing import NamedTuple

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ..float_keys import value32
from .cells import REGISTER
from .entries import TINY, any_nonzero, below32, entries, nearest_first
from .frame import (
    CELLS_U,
    CELLS_V,
    E1X,
    E1Y,
    E1Z,
    E2X,
    E2Y,
    E2Z,
    LEAST_U,
    PASS_BLOCK,
    PER_U,
    PER_V,
    PROJECTION_PAD,
    SPREAD,
    U0,
    V0,
    WX,
    WY,
    WZ,
    column,
    mean_frame,
    view_pass,
    view_pass32,
)

GLOBAL = 0.9  # a sphere with r ≥ GLOBAL·Z is listed in every cell
KEY_SLACK = 2.0**-40  # relative lowering of a sphere's distance bound ‖f‖ − r, past its rounding
READS = 256  # entries a ray may read on average (a list ends where its spheres lie beyond the hit) before the
# grid is judged worse than the tree
MAX_CELLS = 1 << 22
SORTED_UPTO = 4  # entries per ray up to which the lists are sorted; past it sorting costs more than it saves
BUILD, READ, CELL = 1.0, 2.0, 4.0  # the cost model's weights: an entry built, an entry read by a register of
# lanes, a cell (its packets' call, gather and scatter); fitted to the query's measured time over cell sizes
ENTRIES = 8  # entries a grid may hold per ray and sphere of its query
PARALLEL_FROM = 2 * PASS_BLOCK  # spheres from which a build's passes run on Numba's threads: fewer make one run


class Grid(NamedTuple):
    """The frame row (``FRAME`` values), the cells' first entries (cells + 1) and the entries' spheres and
    distance bounds (float32, rounded down)."""

    frame: np.ndarray
    start: np.ndarray
    sphere: np.ndarray
    near: np.ndarray


@numba.njit(cache=True, inline="always")
def _interval(X, Z, r, q, inverse_q, pad):
    """The widened [lo, hi] of X/Z over the sphere's tangent planes through o (q = Z² − r² > 0)."""
    root = r * math.sqrt(X * X + q)
    lo, hi = (X * Z - root) * inverse_q, (X * Z + root) * inverse_q
    pad += PROJECTION_PAD * (abs(lo) + abs(hi))
    return lo - pad, hi + pad


def _boxes(o, centers, radii, frame, view, tasks):
    """Per sphere: its kind (0 listed nowhere, 1 in every cell, 2 in its box), its box (u lo, u hi, v lo, v hi)
    and the float32 lower bound of its distance from o; and ``_statistics`` of them in the view, block by block;
    ``tasks`` tasks (on Numba's threads where more than one)."""
    m = centers.shape[0]
    kind, box, near = np.empty(m, np.int8), np.empty((4, m)), np.empty(m, np.float32)
    flat, blocks = np.ascontiguousarray(centers).reshape(-1), (m + PASS_BLOCK - 1) // PASS_BLOCK
    sums = np.empty((blocks, 5))
    if tasks > 1:
        _boxes_parallel(tasks, o, flat, radii, frame, view, kind, box, near, sums)
    else:
        _boxes_task(0, 1, o, flat, radii, frame, view, kind, box, near, sums)
    return (kind, box, near, *_totals(sums))


@numba.njit(cache=True, parallel=True)
def _boxes_parallel(tasks, o, flat, radii, frame, view, kind, box, near, sums):
    """``_boxes_task`` t for every t < tasks, on Numba's threads."""
    for t in numba.prange(tasks):
        _boxes_task(t, tasks, o, flat, radii, frame, view, kind, box, near, sums)


@numba.njit(cache=True)
def _boxes_task(t, tasks, o, flat, radii, frame, view, kind, box, near, sums):
    """Task t of ``_boxes``: every tasks-th block of PASS_BLOCK spheres from block t, its statistics into sums[b]."""
    m = radii.shape[0]
    for b in range(t, sums.shape[0], tasks):
        lo, hi = b * PASS_BLOCK, min(m, b * PASS_BLOCK + PASS_BLOCK)
        _box_block(o, flat[3 * lo:3 * hi], radii[lo:hi], frame, kind[lo:hi], box[0, lo:hi], box[1, lo:hi],
                   box[2, lo:hi], box[3, lo:hi], near[lo:hi])
        sums[b, 0], sums[b, 1], sums[b, 2], sums[b, 3], sums[b, 4] = _statistics(
            kind[lo:hi], box[0, lo:hi], box[1, lo:hi], box[2, lo:hi], box[3, lo:hi], view)


@numba.njit(cache=True)
def _totals(sums):
    """The blocks' statistics (rows of ``_statistics``) summed column by column, block by block in order (not the
    tasks' order): the same sums for any number of tasks."""
    listed = boxed = width = height = area = 0.0
    for b in range(sums.shape[0]):
        listed, boxed, width = listed + sums[b, 0], boxed + sums[b, 1], width + sums[b, 2]
        height, area = height + sums[b, 3], area + sums[b, 4]
    return listed, boxed, width, height, area


@numba.njit(cache=True)
def _box_block(o, flat, radii, frame, kind, u_lo, u_hi, v_lo, v_hi, near):
    """``_boxes`` of a block of spheres (centres as flat rows (3k,)), branch-free and every stride a constant, so
    that it vectorises."""
    prefer_512()
    ox, oy, oz = np.float64(o[0]), np.float64(o[1]), np.float64(o[2])
    w0, w1, w2 = frame[WX], frame[WY], frame[WZ]  # locals: the stores below cannot alias them
    a0, a1, a2, b0, b1, b2 = frame[E1X], frame[E1Y], frame[E1Z], frame[E2X], frame[E2Y], frame[E2Z]
    for j in range(radii.shape[0]):
        fx, fy, fz = np.float64(flat[3 * j]) - ox, np.float64(flat[3 * j + 1]) - oy, np.float64(flat[3 * j + 2]) - oz
        r = np.float64(radii[j])
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        bound = norm - r - KEY_SLACK * (norm + r)
        near[j] = below32(bound)
        Z, X, Y = fx * w0 + fy * w1 + fz * w2, fx * a0 + fy * a1 + fz * a2, fx * b0 + fy * b1 + fz * b2
        everywhere = norm <= r * (1.0 + PROJECTION_PAD) or r >= GLOBAL * Z
        kind[j] = 0 if Z < -r * (1.0 + PROJECTION_PAD) - PROJECTION_PAD * norm else 1 if everywhere else 2
        q = max(Z * Z - r * r, TINY)
        inverse_q = 1.0 / q
        pad = PROJECTION_PAD * (abs(X) + abs(Y) + abs(Z) + r) * Z * inverse_q  # ≥ that over Z
        u_lo[j], u_hi[j] = _interval(X, Z, r, q, inverse_q, pad)
        v_lo[j], v_hi[j] = _interval(Y, Z, r, q, inverse_q, pad)


@numba.njit(cache=True)
def _statistics(kind, u_lo, u_hi, v_lo, v_hi, view):
    """Of a block of spheres: those listed everywhere, those boxed in view, and their clipped widths summed along
    u, along v and as products: what the entries of any cell size follow from."""
    listed = boxed = 0
    width = height = area = 0.0
    for j in range(kind.shape[0]):
        w = min(u_hi[j], view[2]) - max(u_lo[j], view[0])
        h = min(v_hi[j], view[3]) - max(v_lo[j], view[1])
        seen = kind[j] == 2 and w >= 0.0 and h >= 0.0
        listed += kind[j] == 1
        boxed += seen
        width += w if seen else 0.0
        height += h if seen else 0.0
        area += w * h if seen else 0.0
    return listed, boxed, width, height, area


@numba.njit(cache=True)
def _cells(rays, listed, boxed, width, height, area, extent):
    """(cells along u, along v) minimising the cost model over cell sizes in steps of √2, and the entries a ray
    reads on average. A cell's rays are tested REGISTER lanes at a time, its last register about half full."""
    best, shape = np.inf, (1, 1, np.inf)
    for k in range(-24, 5):
        per_unit = math.sqrt(rays * 2.0 ** (k / 2) / (extent[0] * extent[1]))
        gu = max(1, min(MAX_CELLS, math.ceil(extent[0] * per_unit)))
        gv = max(1, min(MAX_CELLS, math.ceil(extent[1] * per_unit)))
        if gu * gv > MAX_CELLS:
            continue
        su, sv = gu / extent[0], gv / extent[1]
        entries = area * su * sv + width * su + height * sv + boxed + listed * gu * gv
        reads = entries / (gu * gv)
        registers = (rays + min(gu * gv, rays) * REGISTER / 2) / REGISTER
        cost = BUILD * entries + READ * registers * reads + CELL * gu * gv
        if cost < best:
            best, shape = cost, (gu, gv, reads)
    return shape


def _spans(kind, box, frame, view, tasks):
    """Per sphere its cells' columns [u₀, u₁) and rows [v₀, v₁) (all 0 where it is listed nowhere or everywhere,
    or lies out of the view); ``tasks`` tasks (on Numba's threads where more than one)."""
    span = np.empty((4, kind.shape[0]), np.int32)
    if tasks > 1:
        _spans_parallel(tasks, kind, box, frame, view, span)
    else:
        _spans_task(0, 1, kind, box, frame, view, span)
    return span


@numba.njit(cache=True, parallel=True)
def _spans_parallel(tasks, kind, box, frame, view, span):
    """``_spans_task`` t for every t < tasks, on Numba's threads."""
    for t in numba.prange(tasks):
        _spans_task(t, tasks, kind, box, frame, view, span)


@numba.njit(cache=True)
def _spans_task(t, tasks, kind, box, frame, view, span):
    """Task t of ``_spans``: every tasks-th block of PASS_BLOCK spheres from block t, each by ``_span_block``."""
    m = kind.shape[0]
    for b in range(t, (m + PASS_BLOCK - 1) // PASS_BLOCK, tasks):
        lo, hi = b * PASS_BLOCK, min(m, b * PASS_BLOCK + PASS_BLOCK)
        _span_block(kind[lo:hi], box[0, lo:hi], box[1, lo:hi], box[2, lo:hi], box[3, lo:hi], frame, view,
                    span[0, lo:hi], span[1, lo:hi], span[2, lo:hi], span[3, lo:hi])


@numba.njit(cache=True)
def _span_block(kind, u_lo, u_hi, v_lo, v_hi, frame, view, u0, u1, v0, v1):
    """``_spans`` of a block of spheres, branch-free, so that it vectorises."""
    prefer_512()
    gu, gv, ou, ov, su, sv = int(frame[CELLS_U]), int(frame[CELLS_V]), frame[U0], frame[V0], frame[PER_U], frame[PER_V]
    least_u, least_v, most_u, most_v = view[0], view[1], view[2], view[3]  # locals: the stores cannot alias them
    for j in range(kind.shape[0]):
        seen = (kind[j] == 2) & (u_lo[j] <= most_u) & (u_hi[j] >= least_u) & (v_lo[j] <= most_v) & \
            (v_hi[j] >= least_v)
        a, b = column(u_lo[j], ou, su, gu), column(u_hi[j], ou, su, gu) + 1
        c, d = column(v_lo[j], ov, sv, gv), column(v_hi[j], ov, sv, gv) + 1
        u0[j], u1[j], v0[j], v1[j] = a if seen else 0, b if seen else 0, c if seen else 0, d if seen else 0


@numba.njit(cache=True)
def _split(keys, by_bound):
    """The spheres and bounds of the entry keys (every bound 0 unless ``by_bound``)."""
    sphere, bound = np.empty(keys.shape[0], np.int32), np.empty(keys.shape[0], np.float32)
    for e in range(keys.shape[0]):
        sphere[e] = np.int32(keys[e] & 0x7FFFFFFF)
        bound[e] = value32(np.int32(keys[e] >> 32)) if by_bound else np.float32(0.0)
    return sphere, bound


def _checked(check, d):
    """None, after check(d) where given."""
    if check is not None:
        check(d)


def build(o, d, centers, radii, check=None):
    """The grid of rays d (N, 3) from the shared origin o (3,) over the spheres, or None where the tree is the
    better choice (rays spreading past SPREAD, an expected READS entries per ray or more, float32 rays the float32
    view pass does not vouch for; a query too small for a grid is route.py's to decline). ``check(d)``, when
    given, is called unless that pass vouches for every ray (‖d‖² within [2⁻⁹⁶, 2⁹⁶]: finite and nonzero), before
    any pass that needs them so."""
    frame, length = mean_frame(d)
    if d.dtype == np.float32:  # its cells are taken in float32 (cells.cells_of), on this pass's view alone
        view, vouched = view_pass32(np.ascontiguousarray(d).reshape(-1), frame) if length > SPREAD else (None, False)
        if not vouched:
            return _checked(check, d)
    else:
        _checked(check, d)
        if not length > SPREAD:
            return None
        view, narrow = view_pass(d, frame)
        if not narrow:
            return None
    made, start, sphere, near = _lists(o, centers, radii, frame, view, len(d))
    return Grid(frame, start, sphere, near) if made else None


def _lists(o, centers, radii, frame, view, rays):
    """(whether the grid pays, then its cells' first entries, the entries' spheres and bounds) for rays in the
    view (least u, v, most u, v), the frame's cells filled in; each pass on Numba's threads from PARALLEL_FROM
    spheres, else on this one."""
    m = radii.shape[0]
    threads = numba.get_num_threads() if m >= PARALLEL_FROM else 1
    extent = np.array([max(view[q + 2] - view[q], PROJECTION_PAD * (1.0 + abs(view[q]) + abs(view[q + 2])))
                       for q in range(2)])
    kind, box, near, listed, boxed, width, height, area = _boxes(o, centers, radii, frame, view,
                                                                 min(threads, (m + PASS_BLOCK - 1) // PASS_BLOCK))
    gu, gv, reads = _cells(rays, listed, boxed, width, height, area, extent)
    if reads >= READS or reads * gu * gv > ENTRIES * (rays + m):
        return False, None, None, None
    frame[U0], frame[V0], frame[PER_U], frame[PER_V] = view[0], view[1], gu / extent[0], gv / extent[1]
    frame[CELLS_U], frame[CELLS_V] = gu, gv
    frame[LEAST_U:LEAST_U + 4] = view
    span = _spans(kind, box, frame, view, min(threads, (m + PASS_BLOCK - 1) // PASS_BLOCK))
    start, keys = entries(o, centers, radii, kind, span, near, frame, max(1, min(threads, m // PASS_BLOCK)))
    by_bound = start[-1] <= SORTED_UPTO * rays  # else unsorted, every bound 0: a ray reads its whole list
    if by_bound and any_nonzero(near):
        nearest_first(start, keys, threads)
    sphere, bound = _split(keys, by_bound)
    return True, start, sphere, bound
