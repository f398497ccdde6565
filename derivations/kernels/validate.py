"""Validation scans over an input array's bits (all finite? an all-zero 3-vector?) and over its 3-vectors'
squared lengths (all plainly finite and nonzero?): one vectorised pass each, in blocks on Numba's threads from
SCAN_BLOCK values (a smaller array, or a caller that asks, on this thread), integer or/min reductions instead of
NumPy's boolean temporaries."""

import numba
import numpy as np

_MASKS = {4: (np.uint32(0x7F800000), np.uint32(0x7FFFFFFF), np.uint32(1 << 23)),
          8: (np.uint64(0x7FF0000000000000), np.uint64(0x7FFFFFFFFFFFFFFF), np.uint64(1 << 52))}


SCAN_BLOCK = 1 << 16  # values (rows) per parallel block
LEAST, MOST = 2.0**-96, 2.0**96  # a 3-vector with ‖v‖² between them is finite and nonzero, in either float
# type (the direction grid's float32 view pass flags rays by the same bounds, so that it may vouch for them)


@numba.njit(cache=True)
def _exponent_carry(bits, exponent, unit):
    """The or of (bits & exponent) + unit over a block: past the magnitude exactly when some exponent is all ones."""
    c = exponent ^ exponent  # 0 of the same unsigned type
    for i in range(bits.shape[0]):
        c |= (bits[i] & exponent) + unit
    return c


@numba.njit(cache=True)
def _lowest_row(bits, magnitude):
    """The least of a block of flat 3-vectors' or-ed magnitudes (0 exactly for a ±0 vector)."""
    low = magnitude
    for i in range(bits.shape[0] // 3):  # a constant stride, so it vectorises
        low = min(low, (bits[3 * i] | bits[3 * i + 1] | bits[3 * i + 2]) & magnitude)
    return low


@numba.njit(cache=True)
def _odd_length(flat, least, most):
    """1 where some 3-vector of a block of flat values has ‖v‖² outside [least, most] or NaN, else 0."""
    odd = False  # a boolean OR: an int32 one keeps 64-bit lanes, as in the direction grid's view pass
    for i in range(flat.shape[0] // 3):  # a constant stride, so it vectorises
        x, y, z = flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]
        a = x * x + y * y + z * z
        odd |= ~(a >= least) | ~(a <= most)
    return np.int32(odd)


@numba.njit(cache=True, parallel=True)
def _any_odd_length(flat, least, most):
    rows = flat.shape[0] // 3
    odd = np.empty((rows + SCAN_BLOCK - 1) // SCAN_BLOCK, np.int32)
    for b in numba.prange(odd.shape[0]):
        odd[b] = _odd_length(flat[3 * b * SCAN_BLOCK:3 * min(rows, b * SCAN_BLOCK + SCAN_BLOCK)], least, most)
    return odd.size > 0 and odd.max() > 0


@numba.njit(cache=True, parallel=True)
def _any_exponent_full(bits, exponent, unit, magnitude):
    n = bits.shape[0]
    carry = np.zeros((n + SCAN_BLOCK - 1) // SCAN_BLOCK, bits.dtype)
    for b in numba.prange(carry.shape[0]):  # the block's loop in its own function: a prange body's does not vectorise
        carry[b] = _exponent_carry(bits[b * SCAN_BLOCK:min(n, b * SCAN_BLOCK + SCAN_BLOCK)], exponent, unit)
    return carry.size > 0 and carry.max() > magnitude


@numba.njit(cache=True, parallel=True)
def _smallest_row(bits, magnitude):
    rows = bits.shape[0] // 3
    lowest = np.empty((rows + SCAN_BLOCK - 1) // SCAN_BLOCK, bits.dtype)
    for b in numba.prange(lowest.shape[0]):
        lowest[b] = _lowest_row(bits[3 * b * SCAN_BLOCK:3 * min(rows, b * SCAN_BLOCK + SCAN_BLOCK)], magnitude)
    return lowest.min() if lowest.size else magnitude


def _bits(array):
    exponent, magnitude, unit = _MASKS[array.dtype.itemsize]
    return np.ascontiguousarray(array).view(exponent.dtype), exponent, magnitude, unit


def all_finite(array, threads=True):
    """No NaN or infinity in a float32/float64 array (an exponent of all ones is one); on Numba's threads from
    SCAN_BLOCK values where ``threads``, else on this thread."""
    bits, exponent, magnitude, unit = _bits(array)
    bits = bits.reshape(-1)
    if not threads or bits.shape[0] <= SCAN_BLOCK:
        return not _exponent_carry(bits, exponent, unit) > magnitude
    return not _any_exponent_full(bits, exponent, unit, magnitude)


def has_zero_vector(array, threads=True):
    """Some 3-vector (last axis) of a float32/float64 array is ±0 in every component (``threads`` as in
    ``all_finite``)."""
    bits, _, magnitude, _ = _bits(array)
    bits = bits.reshape(-1)
    if not threads or bits.shape[0] <= 3 * SCAN_BLOCK:
        return bool(_lowest_row(bits, magnitude) == 0)
    return bool(_smallest_row(bits, magnitude) == 0)


def plainly_valid_vectors(array, threads=True):
    """Every 3-vector (last axis) of a float32/float64 array has ‖v‖² within [LEAST, MOST], so is finite and
    nonzero: both checks in one pass (False says only that the exact scans must decide; ``threads`` as in
    ``all_finite``)."""
    flat = np.ascontiguousarray(array).reshape(-1)
    least, most = flat.dtype.type(LEAST), flat.dtype.type(MOST)
    if not threads or flat.shape[0] <= 3 * SCAN_BLOCK:
        return not _odd_length(flat, least, most)
    return not _any_odd_length(flat, least, most)
