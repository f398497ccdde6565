"""Validation scans over an input array's bits (all finite? an all-zero 3-vector?): one vectorised pass each,
in blocks on Numba's threads, integer or/min reductions instead of NumPy's boolean temporaries."""

import numba
import numpy as np

_MASKS = {4: (np.uint32(0x7F800000), np.uint32(0x7FFFFFFF), np.uint32(1 << 23)),
          8: (np.uint64(0x7FF0000000000000), np.uint64(0x7FFFFFFFFFFFFFFF), np.uint64(1 << 52))}


BLOCK = 1 << 16  # values (rows) per parallel block


@numba.njit(cache=True, parallel=True)
def _any_exponent_full(bits, exponent, unit, magnitude):
    n = bits.shape[0]
    carry = np.zeros((n + BLOCK - 1) // BLOCK, bits.dtype)
    for b in numba.prange(carry.shape[0]):
        c = exponent ^ exponent  # 0 of the same unsigned type
        for i in range(b * BLOCK, min(n, b * BLOCK + BLOCK)):
            c |= (bits[i] & exponent) + unit  # carries into the sign bit exactly when the exponent is all ones
        carry[b] = c
    return carry.size > 0 and carry.max() > magnitude


@numba.njit(cache=True, parallel=True)
def _smallest_row(bits, magnitude):
    rows = bits.shape[0] // 3
    lowest = np.empty((rows + BLOCK - 1) // BLOCK, bits.dtype)
    for b in numba.prange(lowest.shape[0]):
        low = magnitude
        for i in range(b * BLOCK, min(rows, b * BLOCK + BLOCK)):  # flat rows: a constant stride, so it vectorises
            low = min(low, (bits[3 * i] | bits[3 * i + 1] | bits[3 * i + 2]) & magnitude)
        lowest[b] = low
    return lowest.min() if lowest.size else magnitude


def _bits(array):
    exponent, magnitude, unit = _MASKS[array.dtype.itemsize]
    return np.ascontiguousarray(array).view(exponent.dtype), exponent, magnitude, unit


def all_finite(array):
    """No NaN or infinity in a float32/float64 array (an exponent of all ones is one)."""
    bits, exponent, magnitude, unit = _bits(array)
    return not _any_exponent_full(bits.reshape(-1), exponent, unit, magnitude)


def has_zero_vector(array):
    """Some 3-vector (last axis) of a float32/float64 array is ±0 in every component."""
    bits, _, magnitude, _ = _bits(array)
    return bool(_smallest_row(bits.reshape(-1), magnitude) == 0)
