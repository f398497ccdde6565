"""A direction grid's entries (build.py): each cell's spheres, counted and then written by runs of spheres, and
each cell's list ordered nearest first; each pass a task per run, on Numba's threads only where a build has more
than one run (a parallel loop costs seconds to compile, which a small scene's build never pays)."""

import math

import numba
import numpy as np

from ..float_keys import FLOAT32_MAX, key32
from .frame import CELLS_U, CELLS_V, E1X, E1Y, E1Z, E2X, E2Y, E2Z, PER_U, PER_V, U0, V0, WX, WY, WZ
from .list_sort import sort_list

TINY = 2.0**-100  # a distance bound below it is 0 (so that rounding it to float32 stays below it)
CELL_PAD = 2.0**-14  # relative widening of a cell's rectangle, past the rounding of a ray's coordinates
COS_SLACK = 2.0**-40  # raising of a cell's greatest cos θ and of the root's argument, past their rounding
CELL_SLACK = 2.0**-28  # relative lowering of a cell's distance bound, past its rounding
CLEAR = 2.0**-20  # a sphere with ‖f‖ − r at most CLEAR·(‖f‖ + r) keeps its one bound ‖f‖ − r in every cell


@numba.njit(cache=True, inline="always")
def below32(bound):
    """A float32 at most the distance bound (0 for one below TINY, the largest float32 for one above it)."""
    return np.float32(min(bound, FLOAT32_MAX) * (1.0 - 2.0**-22)) if bound > TINY else np.float32(0.0)


@numba.njit(cache=True)
def any_nonzero(x):
    """Whether some element of x is nonzero."""
    for i in range(x.shape[0]):
        if x[i] != 0:
            return True
    return False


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


def entries(o, centers, radii, kind, span, near, frame, chunks):
    """(each cell's first entry (cells + 1), then the entries cell by cell in sphere order, each a key: its float32
    distance bound's, then its sphere, which order as (bound, sphere) do); ``chunks`` tasks (on Numba's threads
    where more than one), each counting, then writing, the entries of its run of spheres. A sphere listed in every
    cell carries each cell's own bound (``_cell_bound``) where the bounds are kept (some is > 0) and its surface
    lies clear of o, and is left out of the cells that it does not ``_reaches``."""
    count = np.empty((chunks, int(frame[CELLS_U]) * int(frame[CELLS_V])), np.int64)  # each row zeroed by its task
    if chunks > 1:
        _count_parallel(chunks, o, centers, radii, kind, span, frame, count)
    else:
        _count_task(0, 1, o, centers, radii, kind, span, frame, count)
    start = _starts(count)
    keys, per_cell = np.empty(start[-1], np.int64), any_nonzero(near)
    if chunks > 1:
        _fill_parallel(chunks, o, centers, radii, kind, span, near, frame, count, keys, per_cell)
    else:
        _fill_task(0, 1, o, centers, radii, kind, span, near, frame, count, keys, per_cell)
    return start, keys


@numba.njit(cache=True, parallel=True)
def _count_parallel(tasks, o, centers, radii, kind, span, frame, count):
    """``_count_task`` t for every t < tasks, on Numba's threads."""
    for t in numba.prange(tasks):
        _count_task(t, tasks, o, centers, radii, kind, span, frame, count)


@numba.njit(cache=True, parallel=True)
def _fill_parallel(tasks, o, centers, radii, kind, span, near, frame, at, keys, per_cell):
    """``_fill_task`` t for every t < tasks, on Numba's threads."""
    for t in numba.prange(tasks):
        _fill_task(t, tasks, o, centers, radii, kind, span, near, frame, at, keys, per_cell)


@numba.njit(cache=True)
def _count_task(t, tasks, o, centers, radii, kind, span, frame, count):
    """Task t of ``entries``' count: spheres t·m/tasks .. (t + 1)·m/tasks into count[t]."""
    m = kind.shape[0]
    _count(o, centers, radii, kind, span, t * m // tasks, (t + 1) * m // tasks, frame, count[t])


@numba.njit(cache=True)
def _starts(count):
    """Each cell's first entry (cells + 1) from the chunks' counts, each chunk's count made its first entry there."""
    chunks, cells = count.shape
    start = np.empty(cells + 1, np.int64)
    start[0] = 0
    for c in range(cells):
        at = start[c]
        for t in range(chunks):
            at, count[t, c] = at + count[t, c], at
        start[c + 1] = at
    return start


@numba.njit(cache=True)
def _fill_task(t, tasks, o, centers, radii, kind, span, near, frame, at, keys, per_cell):
    """Task t of ``entries``' fill: the entries of spheres t·m/tasks .. (t + 1)·m/tasks, from at[t]."""
    m = kind.shape[0]
    _fill(o, centers, radii, kind, span, near, t * m // tasks, (t + 1) * m // tasks, frame, at[t], keys, per_cell)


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
                _put(j, below32(max(_cell_bound(frame, u, v, X, Y, Z, norm, r), near[j])) if per_cell and clear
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


def nearest_first(start, keys, tasks):
    """Each cell's entry keys in order, in place (list_sort.py), the cells in ``tasks`` runs (on Numba's threads
    where more than one)."""
    if tasks > 1:
        _sort_parallel(tasks, start, keys)
    else:
        _sort_task(0, 1, start, keys)


@numba.njit(cache=True, parallel=True)
def _sort_parallel(tasks, start, keys):
    """``_sort_task`` t for every t < tasks, on Numba's threads."""
    for t in numba.prange(tasks):
        _sort_task(t, tasks, start, keys)


@numba.njit(cache=True)
def _sort_task(t, tasks, start, keys):
    """Task t of ``nearest_first``: its run of the cells, t·cells/tasks .. (t + 1)·cells/tasks."""
    cells = start.shape[0] - 1
    for c in range(t * cells // tasks, (t + 1) * cells // tasks):
        sort_list(keys, start[c], start[c + 1] - start[c])
