import numba
import numpy as np
import pytest
from numba.core.errors import TypingError

from derivations.scene.claim import claim

pytestmark = pytest.mark.numba


@numba.njit(parallel=True)
def _claimed(tasks, loops):
    """How many times each of ``tasks`` was claimed, by ``loops`` iterations each claiming until none is left."""
    counter, times = np.zeros(1, np.int64), np.zeros(tasks, np.int64)
    for _ in numba.prange(loops):
        task = claim(counter)
        while task < tasks:
            times[task] += 1  # one claim per task: no two threads write the same item
            task = claim(counter)
    return times


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("tasks, loops", [(1, 1), (7, 256), (5000, 2), (5000, 64)])
def test_every_task_is_claimed_once_on_any_thread_count(threads, tasks, loops):
    before = numba.get_num_threads()
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    try:
        times = _claimed(tasks, loops)
    finally:
        numba.set_num_threads(before)
    assert (times == 1).all()
    assert "atomicrmw add" in _claimed.inspect_llvm(_claimed.signatures[0])


def test_claim_refuses_what_is_not_an_int64_counter():
    @numba.njit
    def claim_from(counter):
        return claim(counter)

    with pytest.raises(TypingError):
        claim_from(np.zeros(1, np.int32))
