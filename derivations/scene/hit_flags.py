"""``hit_flags(index)``: index ≥ 0 of a closest-hit query's answers (-1: no hit), on Numba's threads from
FLAGS_PARALLEL_FROM rays, each reading its blocks of the 8-byte index (NumPy's ``index >= 0`` reads it on one core)."""

import numba
import numpy as np

FLAGS_BLOCK = 1 << 16  # rays per parallel block
FLAGS_PARALLEL_FROM = 1 << 17  # rays from which the flags are taken on every thread


@numba.njit(cache=True, error_model="numpy")
def _flags(index, hit):
    for i in range(index.shape[0]):
        hit[i] = index[i] >= 0


@numba.njit(cache=True, parallel=True, error_model="numpy")
def _flags_parallel(index, hit):
    n = index.shape[0]
    for b in numba.prange((n + FLAGS_BLOCK - 1) // FLAGS_BLOCK):  # each block's loop in its own function: vectorised
        first, last = b * FLAGS_BLOCK, min(n, b * FLAGS_BLOCK + FLAGS_BLOCK)
        _flags(index[first:last], hit[first:last])


def hit_flags(index):
    """A bool array, True where the 1-D int64 index names a sphere (≥ 0)."""
    hit = np.empty(index.shape, np.bool_)
    (_flags_parallel if index.shape[0] >= FLAGS_PARALLEL_FROM and numba.get_num_threads() > 1 else _flags)(index, hit)
    return hit
