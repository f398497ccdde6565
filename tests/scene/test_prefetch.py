import numba
import numpy as np
import pytest
from numba.core.errors import TypingError

from derivations.scene.prefetch import prefetch_row, prefetch_span

pytestmark = pytest.mark.numba


@numba.njit
def _rows_summed(table, rows):
    total = 0.0
    for i in range(rows.shape[0]):
        prefetch_row(table, rows[i])
        total += table[rows[i]].sum()
    return total


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_prefetch_row_asks_for_the_lines_and_changes_no_result(dtype):
    table = np.random.default_rng(0).normal(size=(1000, 12)).astype(dtype)
    rows = np.random.default_rng(1).integers(0, 1000, 300)
    assert _rows_summed(table, rows) == pytest.approx(float(table[rows].sum(dtype=np.float64)), rel=1e-5)
    llvm = _rows_summed.inspect_llvm(_rows_summed.signatures[-1])
    assert "call void @llvm.prefetch" in llvm


def test_prefetch_row_refuses_what_is_not_a_table():
    with pytest.raises(TypingError):
        _rows_summed(np.zeros(12), np.zeros(3, np.int64))


@numba.njit
def _spans_summed(array, block):
    total = 0.0
    for first in range(0, array.shape[0], block):
        stop = min(array.shape[0], first + block)
        prefetch_span(array, first, stop)
        total += array[first:stop].sum()
    return total


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.int64])
@pytest.mark.parametrize("block", [1, 7, 64, 1000])
def test_prefetch_span_asks_for_the_lines_and_changes_no_result(dtype, block):
    array = np.random.default_rng(2).integers(-50, 50, 777).astype(dtype)
    assert _spans_summed(array, block) == float(array.sum(dtype=np.float64))
    assert "call void @llvm.prefetch" in _spans_summed.inspect_llvm(_spans_summed.signatures[-1])


def test_prefetch_span_refuses_what_is_not_a_row():
    with pytest.raises(TypingError):
        _spans_summed(np.zeros((4, 3)), 2)
