import numba
import numpy as np
import pytest

from derivations.scene import hit_flags as hf

pytestmark = pytest.mark.numba


@pytest.mark.parametrize("n", [0, 1, hf.FLAGS_BLOCK + 3, hf.FLAGS_PARALLEL_FROM + hf.FLAGS_BLOCK // 2])
@pytest.mark.parametrize("threads", [1, 2])
def test_hit_flags_are_index_at_least_zero_on_any_thread_count(n, threads):
    index = np.random.default_rng(n).integers(-1, 5, n).astype(np.int64)
    before = numba.get_num_threads()
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    try:
        hit = hf.hit_flags(index)
    finally:
        numba.set_num_threads(before)
    assert hit.dtype == np.bool_ and np.array_equal(hit, index >= 0)
