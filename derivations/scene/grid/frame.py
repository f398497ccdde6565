"""A grid's frame (build.py): its row of FRAME named slots, a direction's gnomonic coordinates in it, and the cell
they fall in (monotone in each coordinate, so an interval of coordinates maps onto an interval of cells)."""

import math

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ...kernels.validate import LEAST, MOST
from ..float_keys import key32, value32

SPREAD = 0.17  # the least d·w/‖d‖ of a ray (about 80° from the mean direction): a wider query gets no grid
PROJECTION_PAD = 2.0**-16  # relative widening of a sphere's projected interval (by PROJECTION_PAD·(1 + |lo| + |hi|)
# or more) and of the rays' view, past its float64 rounding and past the cell coordinates of a float32 query
# (cells.cells_of): ≤ 2⁻¹⁸(1 + |u|) from its float32 projection (VIEW32_PAD's bound) and 2⁻¹⁹·⁴(1 + |u|) from the
# column's (column32)
VIEW32_PAD = 2.0**-14  # widening of the rays' view computed in float32, past its rounding (≤ 2⁻¹⁸(1 + |u|))
SAMPLE = 1024  # rays the mean direction is taken over (any axis serves: every ray's angle to it is checked)
PASS_BLOCK = 4096  # rays or spheres per parallel block of the grid's passes

# The frame row: w (the rays' mean direction), e₁, e₂ (unit, orthogonal to w and each other), the cells' origin
# (u₀, v₀), cells per unit along u and v, cells along u and v, then the view the cells cover (least u, v, most u, v).
WX, WY, WZ, E1X, E1Y, E1Z, E2X, E2Y, E2Z, U0, V0, PER_U, PER_V, CELLS_U, CELLS_V, LEAST_U, LEAST_V, MOST_U, MOST_V = \
    range(19)
FRAME = 19


@numba.njit(cache=True, inline="always")
def projected(frame, x, y, z):
    """(u, v, depth along w) of the vector (x, y, z) in the frame."""
    depth = x * frame[WX] + y * frame[WY] + z * frame[WZ]
    u = (x * frame[E1X] + y * frame[E1Y] + z * frame[E1Z]) / depth
    v = (x * frame[E2X] + y * frame[E2Y] + z * frame[E2Z]) / depth
    return u, v, depth


@numba.njit(cache=True, inline="always")
def column(x, origin, per_unit, cells):
    """The cell index of coordinate x along one axis, clamped to [0, cells): monotone in x."""
    return int(min(max((x - origin) * per_unit, 0.0), cells - 1.0))


@numba.njit(cache=True, inline="always")
def column32(x, origin, per_unit, cells):
    """``column`` in float32 (every argument float32): monotone in x, within 2⁻¹⁹·⁴(1 + |x|) of the exact column's
    edges for |x|, |origin| ≤ tan 80° (build.SPREAD's cone)."""
    return np.int32(min(max((x - origin) * per_unit, np.float32(0.0)), cells - np.float32(1.0)))


@numba.njit(cache=True, inline="always")
def cell_of(frame, dx, dy, dz):
    """The cell of direction d (float64 components)."""
    u, v, _ = projected(frame, dx, dy, dz)
    return column(u, frame[U0], frame[PER_U], frame[CELLS_U]) + int(frame[CELLS_U]) * column(
        v, frame[V0], frame[PER_V], frame[CELLS_V])


@numba.njit(cache=True)
def mean_frame(d):
    """The frame row (w, e₁, e₂ set, the rest 0) with w the unit mean of SAMPLE rays' unit directions, and the
    mean's length (1 when they are all the same, small when they spread)."""
    step = max(1, d.shape[0] // SAMPLE)
    sx = sy = sz = 0.0
    for i in range(0, d.shape[0], step):
        x, y, z = np.float64(d[i, 0]), np.float64(d[i, 1]), np.float64(d[i, 2])
        n = math.sqrt(x * x + y * y + z * z)
        if n > 0.0:  # else left out (a ray too short to square, or not yet validated: NaN)
            sx, sy, sz = sx + x / n, sy + y / n, sz + z / n
    length = math.sqrt(sx * sx + sy * sy + sz * sz)
    frame = np.zeros(FRAME)
    if not length > 0.0:
        return frame, 0.0
    wx, wy, wz = sx / length, sy / length, sz / length
    # e₁ = w × the axis of w's least component (the first of equals), unit; e₂ = w × e₁. Scalars throughout: Numba
    # compiles np.cross and a slice assigned an array (its shape check) in seconds each.
    ax, ay, az = abs(wx), abs(wy), abs(wz)
    hx, hy, hz = (1.0, 0.0, 0.0) if ax <= ay and ax <= az else ((0.0, 1.0, 0.0) if ay <= az else (0.0, 0.0, 1.0))
    x, y, z = wy * hz - wz * hy, wz * hx - wx * hz, wx * hy - wy * hx
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    frame[WX], frame[WY], frame[WZ] = wx, wy, wz
    frame[E1X], frame[E1Y], frame[E1Z] = x, y, z
    frame[E2X], frame[E2Y], frame[E2Z] = wy * z - wz * y, wz * x - wx * z, wx * y - wy * x
    return frame, length / len(range(0, d.shape[0], step))


@numba.njit(cache=True, parallel=True, fastmath={"nnan", "nsz"})
def view_pass(d, frame):
    """The least u, v, most u, v over the rays and whether every ray lies within SPREAD of w."""
    blocks = (d.shape[0] + PASS_BLOCK - 1) // PASS_BLOCK
    out = np.empty((blocks, 5))
    for b in numba.prange(blocks):
        lo_u = lo_v = np.inf
        hi_u = hi_v = -np.inf
        wide = False
        for i in range(b * PASS_BLOCK, min(d.shape[0], b * PASS_BLOCK + PASS_BLOCK)):
            x, y, z = np.float64(d[i, 0]), np.float64(d[i, 1]), np.float64(d[i, 2])
            depth = x * frame[WX] + y * frame[WY] + z * frame[WZ]
            inverse = 1.0 / depth
            u = (x * frame[E1X] + y * frame[E1Y] + z * frame[E1Z]) * inverse
            v = (x * frame[E2X] + y * frame[E2Y] + z * frame[E2Z]) * inverse
            lo_u, hi_u, lo_v, hi_v = min(lo_u, u), max(hi_u, u), min(lo_v, v), max(hi_v, v)
            wide |= not depth >= SPREAD * math.sqrt(x * x + y * y + z * z)
        out[b, 0], out[b, 1], out[b, 2], out[b, 3], out[b, 4] = lo_u, lo_v, hi_u, hi_v, 1.0 if wide else 0.0
    return _widened(out)


@numba.njit(cache=True)
def _widened(out):
    """The view of the blocks' bounds, widened past their rounding (the projection here rounds differently from
    ``projected``), and whether every ray lies within SPREAD of w."""
    view, wide = np.empty(4), False
    for q in range(2):  # scalar loops: a strided view's min and max each compile an implementation of their own
        lo, hi = np.inf, -np.inf
        for b in range(out.shape[0]):
            lo, hi = min(lo, out[b, q]), max(hi, out[b, q + 2])
        view[q], view[q + 2] = lo - PROJECTION_PAD * (1.0 + abs(lo)), hi + PROJECTION_PAD * (1.0 + abs(hi))
    for b in range(out.shape[0]):
        wide |= out[b, 4] != 0.0
    return view, not wide


@numba.njit(cache=True, error_model="numpy")
def _view32_block(d, f):
    """Over a block of flat float32 rays, in the frame's float32 copy f: the keys of the least u, v and most u, v,
    and 1 where some ray's ‖d‖² lies outside [2⁻⁹⁶, 2⁹⁶] or beyond SPREAD (else 0)."""
    prefer_512()
    f0, f1, f2, f3, f4, f5, f6, f7, f8 = f[WX], f[WY], f[WZ], f[E1X], f[E1Y], f[E1Z], f[E2X], f[E2Y], f[E2Z]
    spread, least, most = np.float32(SPREAD * SPREAD), np.float32(LEAST), np.float32(MOST)
    lo_u = lo_v = np.int32(0x7FFFFFFF)
    hi_u = hi_v = np.int32(-0x7FFFFFFF - 1)
    odd = False  # a boolean OR: an int32 one is widened to 64-bit lanes, and the loop to half the width
    for i in range(d.shape[0] // 3):
        x, y, z = d[3 * i], d[3 * i + 1], d[3 * i + 2]
        depth, a = x * f0 + y * f1 + z * f2, x * x + y * y + z * z
        inverse = np.float32(1.0) / depth
        u, v = key32((x * f3 + y * f4 + z * f5) * inverse), key32((x * f6 + y * f7 + z * f8) * inverse)
        lo_u, hi_u, lo_v, hi_v = min(lo_u, u), max(hi_u, u), min(lo_v, v), max(hi_v, v)
        odd |= (depth < 0) | (depth * depth < spread * a) | ~(a >= least) | ~(a <= most)
    return lo_u, lo_v, hi_u, hi_v, np.int32(odd)


@numba.njit(cache=True, parallel=True, error_model="numpy")
def view_pass32(d, frame):
    """``view_pass`` of float32 rays flattened to (3N,), in float32 (the min and max are integer reductions, which
    vectorise), widened by VIEW32_PAD past its rounding, and whether it vouches for every ray: False where a ray's
    ‖d‖² lies outside [2⁻⁹⁶, 2⁹⁶] or some ray lies beyond SPREAD (the query then gets no grid)."""
    n = d.shape[0] // 3
    blocks = (n + PASS_BLOCK - 1) // PASS_BLOCK
    out = np.empty((blocks, 5), np.int32)
    f = _single(frame)
    for b in numba.prange(blocks):  # each block's loop in its own function: a prange body's does not vectorise
        out[b, 0], out[b, 1], out[b, 2], out[b, 3], out[b, 4] = _view32_block(
            d[3 * b * PASS_BLOCK:3 * min(n, b * PASS_BLOCK + PASS_BLOCK)], f)
    return _widened32(out)


@numba.njit(cache=True)
def _single(frame):
    """The frame's w, e₁, e₂ in float32 (outside the parallel function: an array expression there is a parallel
    region of its own)."""
    f = np.empty(E2Z + 1 - WX, np.float32)
    for q in range(f.shape[0]):
        f[q] = np.float32(frame[WX + q])
    return f


@numba.njit(cache=True)
def _widened32(out):
    """``view_pass32``'s view of its blocks' keys, widened by VIEW32_PAD, and whether it vouches for every ray."""
    view, odd = np.empty(4), False
    for q in range(2):  # scalar loops, as in ``_widened``
        least, most = np.int32(0x7FFFFFFF), np.int32(-0x7FFFFFFF - 1)
        for b in range(out.shape[0]):
            least, most = min(least, out[b, q]), max(most, out[b, q + 2])
        lo, hi = np.float64(value32(least)), np.float64(value32(most))
        view[q], view[q + 2] = lo - VIEW32_PAD * (1.0 + abs(lo)), hi + VIEW32_PAD * (1.0 + abs(hi))
    for b in range(out.shape[0]):
        odd |= out[b, 4] != 0
    return view, not odd
