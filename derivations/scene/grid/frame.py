"""The cells of a grid (build.py): a direction's gnomonic coordinates in the grid's frame, and the cell they
fall in (monotone in each coordinate, so an interval of coordinates maps onto an interval of cells)."""

import numba
import numpy as np


@numba.njit(cache=True, inline="always")
def projected(frame, x, y, z):
    """(u, v, depth along w) of the vector (x, y, z) in the frame."""
    depth = x * frame[0] + y * frame[1] + z * frame[2]
    u = (x * frame[3] + y * frame[4] + z * frame[5]) / depth
    v = (x * frame[6] + y * frame[7] + z * frame[8]) / depth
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
    return column(u, frame[9], frame[11], frame[13]) + int(frame[13]) * column(v, frame[10], frame[12], frame[14])
