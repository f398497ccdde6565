"""Rays with origins of their own taken in an order in which near origins lie near, for the packets of the tree's
kernel (hybrid.py) where a query's own order keeps them apart (shadow rays toward a light from hits scattered over a
deep scene).

``origin_order(o)`` sorts the rays by the cell of their origin in a grid of CELLS³ over the origins' box, in Morton
order, by one stable counting pass: a cell is a sixteenth of the box a side, well within APART, and within a cell the
rays keep their own order. ``apart`` and ``agree`` say whether a query gains: most of a sample of its packets of
consecutive rays have origins apart in its own order, and directions that agree in the origins' (diffuse bounces
from near origins still part, and their packets would visit the union of their rays' nodes: a closest-hit query
whose packets lie apart walks its rays alone, closest.py). ``in_order`` and ``put_back`` take the rays' arrays to
that order and the answers back."""

import numba
import numpy as np

from .packet_lanes import LANES

APART = 2.0**-2  # of the root box's largest side: a packet's origins farther apart than this on some axis lie apart
CELL_BITS = 4  # bits of a cell's index per axis of the origins' grid
CELLS = 1 << CELL_BITS  # cells of the grid a side
SAMPLE = 64  # packets of consecutive rays that ``apart`` and ``agree`` look at
AGREE = 0.25  # the largest difference per axis of a sampled packet's unit directions for them to agree


@numba.njit(cache=True)
def _interleaved(x, y, z):
    """The Morton code of cell (x, y, z) of the CELLS³ grid: bit b of x, y, z at 3b, 3b + 1, 3b + 2."""
    code = 0
    for b in range(CELL_BITS):
        code |= (((x >> b) & 1) << (3 * b)) | (((y >> b) & 1) << (3 * b + 1)) | (((z >> b) & 1) << (3 * b + 2))
    return code


@numba.njit(cache=True)
def _cell(x, low, scale):
    """The cell of coordinate x along an axis of the grid from ``low``, ``scale`` cells per unit: 0 .. CELLS − 1
    (0 where that is NaN: no float that is not a number is turned into an integer)."""
    at = (np.float64(x) - low) * scale
    return int(at) if 0 <= at < CELLS else (CELLS - 1 if at >= CELLS else 0)


@numba.njit(cache=True)
def origin_order(o):
    """The rays' indices (int64, shape (N,)) by the Morton code of their origin's cell (o (N, 3)) in the CELLS³ grid
    over the origins' box; the rays of a cell in their own order. Origins are not checked before (the walk checks
    the rays it leaves): one that is not finite still gets a cell."""
    n = o.shape[0]
    low, scale = np.empty(3), np.empty(3)
    for axis in range(3):
        least, most = np.inf, -np.inf
        for i in range(n):
            least, most = min(least, np.float64(o[i, axis])), max(most, np.float64(o[i, axis]))
        low[axis] = least
        scale[axis] = CELLS / (most - least) if most > least else 0.0
    codes = np.empty(n, np.int64)
    counts = np.zeros(CELLS**3 + 1, np.int64)
    for i in range(n):
        codes[i] = _interleaved(_cell(o[i, 0], low[0], scale[0]), _cell(o[i, 1], low[1], scale[1]),
                                _cell(o[i, 2], low[2], scale[2]))
        counts[codes[i] + 1] += 1
    for c in range(CELLS**3):
        counts[c + 1] += counts[c]
    order = np.empty(n, np.int64)
    for i in range(n):
        order[counts[codes[i]]] = i
        counts[codes[i]] += 1
    return order


@numba.njit(cache=True)
def _sampled(n):
    """The first rays of SAMPLE packets of LANES consecutive rays of n (at least LANES), evenly spaced."""
    count = min(SAMPLE, n // LANES)
    return [(n - LANES) * p // max(count - 1, 1) for p in range(count)]


@numba.njit(cache=True)
def _extent(values, rows, axis, unit):
    """The largest less the least of values[rows[k], axis] over k, each divided by its row's length where ``unit``
    (a length that underflows gives NaN, which no bound holds)."""
    least, most = np.inf, -np.inf
    for row in rows:
        x = np.float64(values[row, axis])
        if unit:
            a, b, c = np.float64(values[row, 0]), np.float64(values[row, 1]), np.float64(values[row, 2])
            x /= np.sqrt(a * a + b * b + c * c)
        least, most = min(least, x), max(most, x)
    return most - least


@numba.njit(cache=True)
def apart(o, spread):
    """Whether most of SAMPLE packets of LANES consecutive rays have origins more than ``spread`` apart on some
    axis: hybrid.py's packets of them would visit the nodes of rays far apart."""
    n = o.shape[0]
    if n < 2 * LANES:
        return False
    first, far = _sampled(n), 0
    for start in first:
        rows = np.arange(start, start + LANES)
        far += (_extent(o, rows, 0, False) > spread) | (_extent(o, rows, 1, False) > spread) | (
            _extent(o, rows, 2, False) > spread)
    return 2 * far > len(first)


@numba.njit(cache=True)
def agree(d, order):
    """Whether most of SAMPLE packets of LANES consecutive rays in ``order`` have unit directions within AGREE of
    each other per axis (shadow rays toward a light from near origins do; diffuse bounces do not)."""
    n = d.shape[0]
    if n < 2 * LANES:
        return False
    first, close = _sampled(n), 0
    for start in first:
        rows = order[start:start + LANES]
        close += (_extent(d, rows, 0, True) <= AGREE) & (_extent(d, rows, 1, True) <= AGREE) & (
            _extent(d, rows, 2, True) <= AGREE)
    return 2 * close > len(first)


@numba.njit(cache=True, parallel=True)
def in_order(o, d, lo, hi, order):
    """o[order], d[order] and each bound (lo, hi) [order] where it is one per ray (else the bound as it is):
    contiguous, by one pass on Numba's threads."""
    n = order.shape[0]
    o2, d2 = np.empty((n, 3), o.dtype), np.empty((n, 3), d.dtype)
    lo2 = np.empty(n, lo.dtype) if lo.shape[0] > 1 else lo.copy()
    hi2 = np.empty(n, hi.dtype) if hi.shape[0] > 1 else hi.copy()
    for p in numba.prange(n):
        i = order[p]
        for k in range(3):
            o2[p, k], d2[p, k] = o[i, k], d[i, k]
        if lo.shape[0] > 1:
            lo2[p] = lo[i]
        if hi.shape[0] > 1:
            hi2[p] = hi[i]
    return o2, d2, lo2, hi2


@numba.njit(cache=True, parallel=True)
def put_back(t, index, deferred, order):
    """The answers (t, index, deferred) of rays taken in ``order``, each back at its ray, on Numba's threads; t
    may be empty (a hit-only query's), and stays so."""
    t2, index2, deferred2 = np.empty_like(t), np.empty_like(index), np.empty_like(deferred)
    timed = t.shape[0] > 0
    for p in numba.prange(order.shape[0]):
        i = order[p]
        index2[i], deferred2[i] = index[p], deferred[p]
        if timed:
            t2[i] = t[p]
    return t2, index2, deferred2


@numba.njit(cache=True)
def packet_spread(bounds, slots, share):
    """``share`` times the largest side of the root's box (its slots' boxes together; a Tree's ``bounds`` and
    ``slots``): how far apart hybrid.py lets a packet's origins lie per axis."""
    side = 0.0
    for axis in range(3):
        low, high = np.inf, -np.inf
        for s in range(bounds.shape[2]):
            if (slots[0] >> s) & 1:
                low, high = min(low, np.float64(bounds[0, axis, s])), max(high, np.float64(bounds[0, axis + 3, s]))
        side = max(side, high - low)
    return share * side
