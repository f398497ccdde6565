import numba
import numpy as np
import pytest

from derivations.kernels.simd import ATTRIBUTE, prefer_512

pytestmark = pytest.mark.numba


@numba.njit(error_model="numpy")
def _scaled(x):
    prefer_512()
    out = np.empty_like(x)
    for i in range(x.shape[0]):
        out[i] = 2.0 * x[i]
    return out


def test_prefer_512_marks_the_calling_function_and_changes_no_result():
    x = np.arange(100.0)
    assert np.array_equal(_scaled(x), 2.0 * x)
    lines = _scaled.inspect_llvm(_scaled.signatures[0]).splitlines()
    groups = {line.split()[1] for line in lines if line.startswith("attributes #") and ATTRIBUTE in line}
    function = next(line for line in lines if line.startswith("define") and "_scaled" in line and "cpython" not in line)
    assert groups and function.split()[-2] in groups  # the function itself carries what LLVM's vectoriser reads
