"""The validation scans find every NaN/infinity and every all-zero 3-vector, in both float types and any layout."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.kernels.validate import SCAN_BLOCK, all_finite, has_zero_vector, plainly_valid_vectors

pytestmark = pytest.mark.numba


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_values_are_found_anywhere(dtype, bad):
    rng = np.random.default_rng(1)
    values = (rng.uniform(-1, 1, (1001, 3)) * (np.finfo(dtype).max / 2)).astype(dtype)
    assert all_finite(values)
    for row in (0, 500, 1000):
        broken = values.copy()
        broken[row, row % 3] = bad
        assert not all_finite(broken) and not all_finite(broken[:, ::-1].T)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_zero_vectors_are_rows_of_signed_zeros_only(dtype):
    values = np.ones((64, 3), dtype)
    values[5, :2] = 0.0
    values[9, 1] = -0.0
    values[11] = np.finfo(dtype).smallest_subnormal
    assert not has_zero_vector(values)
    values[40] = (0.0, -0.0, 0.0)
    assert has_zero_vector(values) and has_zero_vector(values[::2])


@pytest.mark.parametrize("threads", [True, False])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_every_block_of_the_scans_is_read_to_its_last_value(dtype, threads):
    rows = 2 * SCAN_BLOCK + 7  # three blocks of rows; the flat values span five blocks
    for row in (0, SCAN_BLOCK - 1, SCAN_BLOCK, 2 * SCAN_BLOCK - 1, rows - 1):
        values = np.ones((rows, 3), dtype)
        values[row] = 0.0
        assert has_zero_vector(values, threads) and all_finite(values, threads)
        for column in range(3):
            values[row] = 1.0
            values[row, column] = np.nan
            assert not all_finite(values, threads) and not has_zero_vector(values, threads)


_SPECIAL = [0.0, -0.0, np.nan, np.inf, -np.inf, 1e-30, 1e-45, 1e-300, 1e19, 1e30, 1e300, 1.0, -3.5]


@settings(max_examples=200, deadline=None)
@given(st.sampled_from([np.float32, np.float64]), st.integers(1, 40),
       st.lists(st.tuples(st.integers(0, 39), st.integers(0, 2), st.sampled_from(_SPECIAL)), max_size=6))
def test_plainly_valid_vectors_are_finite_and_nonzero(dtype, rows, changes):
    """The one-pass check never vouches for a NaN, an infinity or a zero vector, and vouches for ordinary ones."""
    values = np.random.default_rng(rows).uniform(-2, 2, (rows, 3)).astype(dtype)
    assert plainly_valid_vectors(values)
    with np.errstate(over="ignore"):
        for row, column, value in changes:
            values[row % rows, column] = value
    if plainly_valid_vectors(values):
        assert all_finite(values) and not has_zero_vector(values)


@pytest.mark.parametrize("threads", [True, False])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_the_one_pass_check_reads_every_block_to_its_last_vector(dtype, threads):
    rows = 2 * SCAN_BLOCK + 7
    for row in (0, SCAN_BLOCK - 1, SCAN_BLOCK, 2 * SCAN_BLOCK - 1, rows - 1):
        for bad in (0.0, np.nan, np.inf):
            values = np.ones((rows, 3), dtype)
            values[row] = bad
            assert not plainly_valid_vectors(values, threads) and not plainly_valid_vectors(values[::-1], threads)
    assert plainly_valid_vectors(np.ones((rows, 3), dtype)[::2], threads)
