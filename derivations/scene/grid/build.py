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
from ..float_keys import FLOAT32_MAX, key32, value32
from .cells import REGISTER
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
from .list_sort import sort_list

GLOBAL = 0.9  # a sphere with r ≥ GLOBAL·Z is listed in every cell
KEY_SLACK = 2.0**-40  # relative lowering of a sphere's distance bound ‖f‖ − r, past its rounding
READS = 256  # entries a ray may read on average (a list ends where its spheres lie beyond the hit) before the
# grid is judged worse than the tree
MAX_CELLS = 1 << 22
SORTED_UPTO = 4  # entries per ray up to which the lists are sorted; past it sorting costs more than it saves
TINY = 2.0**-100  # a distance bound below it is 0 (so that rounding it to float32 stays below it)
BUILD, READ, CELL = 1.0, 2.0, 4.0  # the cost model's weights: an entry built, an entry read by a register of
# lanes, a cell (its packets' call, gather and scatter); fitted to the query's measured time over cell sizes
CELL_PAD = 2.0**-14  # relative widening of a cell's rectangle, past the rounding of a ray's coordinates
COS_SLACK = 2.0**-40  # raising of a cell's greatest cos θ and of the root's argument, past their rounding
CELL_SLACK = 2.0**-28  # relative lowering of a cell's distance bound, past its rounding
CLEAR = 2.0**-20  # a sphere with ‖f‖ − r at most CLEAR·(‖f‖ + r) keeps its one bound ‖f‖ − r in every cell
ENTRIES = 8  # entries a grid may hold per ray and sphere of its query


class Grid(NamedTuple):
    """The frame row (``FRAME`` values), the cells' first entries (cells + 1) and the entries' spheres and
    distance bounds (float32, rounded down)."""

    frame: np.ndarray
    start: np.ndarray
    sphere: np.ndarray
    near: np.ndarray


@numba.njit(cache=True, inline="always")
def _below32(bound):
    """A float32 at most the distance bound (0 for one below TINY, the largest float32 for one above it)."""
    return np.float32(min(bound, FLOAT32_MAX) * (1.0 - 2.0**-22)) if bound > TINY else np.float32(0.0)


@numba.njit(cache=True, inline="always")
def _interval(X, Z, r, q, inverse_q, pad):
    """The widened [lo, hi] of X/Z over the sphere's tangent planes through o (q = Z² − r² > 0)."""
    root = r * math.sqrt(X * X + q)
    lo, hi = (X * Z - root) * inverse_q, (X * Z + root) * inverse_q
    pad += PROJECTION_PAD * (abs(lo) + abs(hi))
    return lo - pad, hi + pad


@numba.njit(cache=True, parallel=True)
def _boxes(o, centers, radii, frame, view):
    """Per sphere: its kind (0 listed nowhere, 1 in every cell, 2 in its box), its box (u lo, u hi, v lo, v hi)
    and the float32 lower bound of its distance from o; and ``_statistics`` of them in the view, block by block."""
    m = centers.shape[0]
    kind, box, near = np.empty(m, np.int8), np.empty((4, m)), np.empty(m, np.float32)
    flat, blocks = np.ascontiguousarray(centers).reshape(-1), (m + PASS_BLOCK - 1) // PASS_BLOCK
    sums = np.empty((blocks, 5))
    for b in numba.prange(blocks):  # each block's loops in functions of their own: a prange body's do not vectorise
        lo, hi = b * PASS_BLOCK, min(m, b * PASS_BLOCK + PASS_BLOCK)
        _box_block(o, flat[3 * lo:3 * hi], radii[lo:hi], frame, kind[lo:hi], box[0, lo:hi], box[1, lo:hi],
                   box[2, lo:hi], box[3, lo:hi], near[lo:hi])
        sums[b, 0], sums[b, 1], sums[b, 2], sums[b, 3], sums[b, 4] = _statistics(
            kind[lo:hi], box[0, lo:hi], box[1, lo:hi], box[2, lo:hi], box[3, lo:hi], view)
    return (kind, box, near, *_totals(sums))


@numba.njit(cache=True)
def _totals(sums):
    """The blocks' statistics (rows of ``_statistics``) summed column by column, block by block in order: a
    reduction in a parallel function would be a parallel region of its own to compile, and its order the threads'."""
    listed = boxed = width = height = area = 0.0
    for b in range(sums.shape[0]):
        listed, boxed, width = listed + sums[b, 0], boxed + sums[b, 1], width + sums[b, 2]
        height, area = height + sums[b, 3], area + sums[b, 4]
    return listed, boxed, width, height, area


@numba.njit(cache=True)
def _any(x):
    """Whether some element of x is nonzero: outside the parallel functions (there a reduction compiles a parallel
    region of its own)."""
    for i in range(x.shape[0]):
        if x[i] != 0:
            return True
    return False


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
        near[j] = _below32(bound)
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


@numba.njit(cache=True, parallel=True)
def _spans(kind, box, frame, view):
    """Per sphere its cells' columns [u₀, u₁) and rows [v₀, v₁) (all 0 where it is listed nowhere or everywhere,
    or lies out of the view)."""
    m = kind.shape[0]
    span = np.empty((4, m), np.int32)
    for b in numba.prange((m + PASS_BLOCK - 1) // PASS_BLOCK):  # each block's loop in a function of its own: a
        lo, hi = b * PASS_BLOCK, min(m, b * PASS_BLOCK + PASS_BLOCK)  # prange body's does not vectorise
        _span_block(kind[lo:hi], box[0, lo:hi], box[1, lo:hi], box[2, lo:hi], box[3, lo:hi], frame, view,
                    span[0, lo:hi], span[1, lo:hi], span[2, lo:hi], span[3, lo:hi])
    return span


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


@numba.njit(cache=True, inline="always")
def _sphere_in_frame(o, centers, radii, frame, j):
    """Sphere j seen from o in the frame: f = o − c's coordinates (X, Y, Z), ‖f‖, r, and whether o lies clear
    outside it (‖f‖ − r > CLEAR·(‖f‖ + r))."""
    fx, fy, fz = np.float64(centers[j, 0]) - o[0], np.float64(centers[j, 1]) - o[1], np.float64(centers[j, 2]) - o[2]
    Z = fx * frame[WX] + fy * frame[WY] + fz * frame[WZ]
    X, Y = fx * frame[E1X] + fy * frame[E1Y] + fz * frame[E1Z], fx * frame[E2X] + fy * frame[E2Y] + fz * frame[E2Z]
    norm, r = math.sqrt(fx * fx + fy * fy + fz * fz), np.float64(radii[j])
    return X, Y, Z, norm, r, norm - r > CLEAR * (norm + r)


@numba.njit(cache=True, inline="always")
def _reaches(frame, cu, cv, seen):
    """Whether a ray through cell (cu, cv) may meet a sphere listed everywhere, ``seen`` as _sphere_in_frame gives
    it: always where o is not clear outside it; else unless ``_cell_bound`` finds that none does."""
    X, Y, Z, norm, r, clear = seen
    return not clear or _cell_bound(frame, cu, cv, X, Y, Z, norm, r) < np.inf


@numba.njit(cache=True, inline="always")
def _cell_bound(frame, cu, cv, X, Y, Z, norm, r):
    """A lower bound of the distance from o at which a ray through cell (cu, cv) meets the sphere with
    f = (X, Y, Z) in the frame, ‖f‖ = norm, o clear outside it, or ∞ where none does: the near root
    t = (‖f‖² − r²) / (‖f‖ cos θ + √(r² − ‖f‖² sin² θ)) falls as cos θ rises, at most the cell's greatest cos θ to
    f, and the ray misses where r² − ‖f‖² sin² θ < 0 even at that cos θ."""
    ua, ub = frame[U0] + cu / frame[PER_U], frame[U0] + (cu + 1) / frame[PER_U]
    va, vb = frame[V0] + cv / frame[PER_V], frame[V0] + (cv + 1) / frame[PER_V]
    pad_u, pad_v = CELL_PAD * (1.0 + abs(ua) + abs(ub)), CELL_PAD * (1.0 + abs(va) + abs(vb))
    ua, ub, va, vb = ua - pad_u, ub + pad_u, va - pad_v, vb + pad_v
    top = Z + max(ua * X, ub * X) + max(va * Y, vb * Y)  # f·(w + u e₁ + v e₂) is linear: greatest at a corner
    if not top > 0.0:
        return np.inf  # every ray of the cell heads away from the centre: none meets the sphere
    nu = 0.0 if ua <= 0.0 <= ub else min(abs(ua), abs(ub))
    nv = 0.0 if va <= 0.0 <= vb else min(abs(va), abs(vb))
    cos = min(1.0, top / (norm * math.sqrt(1.0 + nu * nu + nv * nv)) * (1.0 + COS_SLACK) + COS_SLACK)
    rest = r * r - norm * norm * (1.0 - cos * cos) + COS_SLACK * (r * r + norm * norm)
    if rest < 0.0:
        return np.inf  # even the cell's nearest direction to f passes outside the sphere
    return (norm - r) * (norm + r) / (norm * cos + math.sqrt(rest)) * (1.0 - CELL_SLACK)


@numba.njit(cache=True, parallel=True)
def _entries(o, centers, radii, kind, span, near, frame, chunks):
    """(each cell's first entry (cells + 1), then the entries cell by cell in sphere order, each a key: its float32
    distance bound's, then its sphere, which order as (bound, sphere) do); ``chunks`` parallel tasks, each counting,
    then writing, the entries of its run of spheres. A sphere listed in every cell carries each cell's own bound
    (``_cell_bound``) where the bounds are kept (some is > 0) and its surface lies clear of o, and is left out of
    the cells that it does not ``_reaches``."""
    m, cells = kind.shape[0], int(frame[CELLS_U]) * int(frame[CELLS_V])
    count = np.empty((chunks, cells), np.int64)  # each row zeroed by its task: a fill here is a parallel region
    for t in numba.prange(chunks):
        _count(o, centers, radii, kind, span, t * m // chunks, (t + 1) * m // chunks, frame, count[t])
    start = np.empty(cells + 1, np.int64)  # and each chunk's count of a cell becomes its first entry there
    start[0] = 0
    for c in range(cells):
        at = start[c]
        for t in range(chunks):
            at, count[t, c] = at + count[t, c], at
        start[c + 1] = at
    keys, per_cell = np.empty(start[cells], np.int64), _any(near)
    for t in numba.prange(chunks):
        _fill(o, centers, radii, kind, span, near, t * m // chunks, (t + 1) * m // chunks, frame, count[t], keys,
              per_cell)
    return start, keys


@numba.njit(cache=True)
def _count(o, centers, radii, kind, span, first, last, frame, count):
    """count[c] = the entries in cell c of spheres first..last: a span of up to 2 × 2 cells (as the cost model's
    cells make most) without a branch."""
    gu = int(frame[CELLS_U])
    for c in range(count.shape[0]):
        count[c] = 0
    for j in range(first, last):
        if kind[j] == 1:
            seen = _sphere_in_frame(o, centers, radii, frame, j)
            for c in range(count.shape[0]):
                count[c] += _reaches(frame, c % gu, c // gu, seen)
            continue
        u0, u1, v0, v1 = span[0, j], span[1, j], span[2, j], span[3, j]
        if not u1:
            continue  # listed nowhere
        if u1 - u0 <= 2 and v1 - v0 <= 2:
            c, right, down = v0 * gu + u0, u1 - u0 > 1, v1 - v0 > 1
            count[c] += 1
            count[c + right] += right
            count[c + gu * down] += down
            count[c + right + gu * down] += right & down
            continue
        for v in range(v0, v1):
            for c in range(v * gu + u0, v * gu + u1):
                count[c] += 1


@numba.njit(cache=True)
def _fill(o, centers, radii, kind, span, near, first, last, frame, at, keys, per_cell):
    """The entries of spheres first..last, cell c's from at[c] on, as ``_count`` counted them."""
    gu, cells = int(frame[CELLS_U]), at.shape[0]
    for j in range(first, last):
        if kind[j] == 1:
            seen = _sphere_in_frame(o, centers, radii, frame, j)
            X, Y, Z, norm, r, clear = seen
            for c in range(cells):
                u, v = c % gu, c // gu
                if not _reaches(frame, u, v, seen):
                    continue
                _put(j, _below32(max(_cell_bound(frame, u, v, X, Y, Z, norm, r), near[j])) if per_cell and clear
                     else near[j], c, at, keys)
            continue
        u0, u1, v0, v1, b = span[0, j], span[1, j], span[2, j], span[3, j], near[j]
        if not u1:
            continue
        if u1 - u0 <= 2 and v1 - v0 <= 2:
            c, right, down = v0 * gu + u0, u1 - u0 > 1, v1 - v0 > 1
            _put(j, b, c, at, keys)
            if right:
                _put(j, b, c + 1, at, keys)
            if down:
                _put(j, b, c + gu, at, keys)
            if right and down:
                _put(j, b, c + gu + 1, at, keys)
            continue
        for v in range(v0, v1):
            for c in range(v * gu + u0, v * gu + u1):
                _put(j, b, c, at, keys)


@numba.njit(cache=True, inline="always")
def _put(j, b, c, at, keys):
    """Sphere j's entry in cell c, with float32 bound b ≥ 0, at at[c], the cell's next."""
    keys[at[c]] = np.int64(key32(b)) << 32 | j
    at[c] += 1


@numba.njit(cache=True, parallel=True)
def _nearest_first(start, keys):
    """Each cell's entry keys in order, in place (list_sort.py), cells on Numba's threads."""
    for c in numba.prange(start.shape[0] - 1):
        sort_list(keys, start[c], start[c + 1] - start[c])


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
    if d.dtype == np.float32:  # its cells are taken in float32 (cells.cells_of), on this pass's view alone
        vouched, lists = _grid32(o, d, np.ascontiguousarray(d).reshape(-1), centers, radii, numba.get_num_threads())
        if not vouched:
            return _checked(check, d)
        return Grid(*lists[1:]) if lists[0] else None
    frame, length = mean_frame(d)
    _checked(check, d)
    if not length > SPREAD:
        return None
    view, narrow = view_pass(d, frame)
    if not narrow:
        return None
    lists = _lists(o, centers, radii, frame, view, len(d), numba.get_num_threads())
    return Grid(frame, *lists[1:]) if lists[0] else None


@numba.njit(cache=True)
def _grid32(o, d, flat, centers, radii, threads):
    """``build``'s passes for float32 rays d (N, 3), also given flat (3N,), in one call (Python runs nothing
    between them): whether the view pass vouched for every ray, then (whether the grid pays, its frame, first
    entries, spheres and bounds)."""
    frame, length = mean_frame(d)
    none = False, frame, np.empty(0, np.int64), np.empty(0, np.int32), np.empty(0, np.float32)
    if not length > SPREAD:
        return False, none
    view, vouched = view_pass32(flat, frame)
    if not vouched:
        return False, none
    made, start, sphere, near = _lists(o, centers, radii, frame, view, d.shape[0], threads)
    return True, (made, frame, start, sphere, near)


@numba.njit(cache=True)
def _lists(o, centers, radii, frame, view, rays, threads):
    """(whether the grid pays, then its cells' first entries, the entries' spheres and bounds) for rays in the
    view (least u, v, most u, v), the frame's cells filled in: every pass in one call, so that Python runs no
    code between them."""
    extent = np.empty(2)  # scalars: each array expression compiles an implementation of its own
    for q in range(2):
        extent[q] = max(view[q + 2] - view[q], PROJECTION_PAD * (1.0 + abs(view[q]) + abs(view[q + 2])))
    kind, box, near, listed, boxed, width, height, area = _boxes(o, centers, radii, frame, view)
    gu, gv, reads = _cells(rays, listed, boxed, width, height, area, extent)
    if reads >= READS or reads * gu * gv > ENTRIES * (rays + radii.shape[0]):
        return False, np.empty(0, np.int64), np.empty(0, np.int32), np.empty(0, np.float32)
    frame[U0], frame[V0], frame[PER_U], frame[PER_V] = view[0], view[1], gu / extent[0], gv / extent[1]
    frame[CELLS_U], frame[CELLS_V] = gu, gv
    for q in range(4):
        frame[LEAST_U + q] = view[q]
    span = _spans(kind, box, frame, view)
    start, keys = _entries(o, centers, radii, kind, span, near, frame,
                           max(1, min(threads, radii.shape[0] // PASS_BLOCK)))
    by_bound = start[-1] <= SORTED_UPTO * rays  # else unsorted, every bound 0: a ray reads its whole list
    if by_bound and _any(near):
        _nearest_first(start, keys)
    sphere, bound = _split(keys, by_bound)
    return True, start, sphere, bound
