"""The error-free transformations, Numba scalars and NumPy arrays alike, against exact rational arithmetic: the
rounded result and its error sum to the exact sum or product."""

from fractions import Fraction

import numba
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations.kernels.robust import eft_numba, eft_numpy

pytestmark = pytest.mark.numba

# Far enough from overflow that a sum, product or Veltkamp split stays finite, and from underflow that a
# product's error is a float (TwoProduct's exactness condition).
ranged = st.floats(-2.0**500, 2.0**500, allow_subnormal=False).filter(lambda x: x == 0 or abs(x) >= 2.0**-400)
NAMES = ("two_sum", "fast_two_sum", "two_prod")


@numba.njit
def _calls(a, b):
    """Each EFT of a and b as compiled code runs it (they are intrinsics: usable only there), in NAMES order."""
    return eft_numba.two_sum(a, b), eft_numba.fast_two_sum(a, b), eft_numba.two_prod(a, b)


def _numba(name, a, b):
    return _calls(a, b)[NAMES.index(name)]


def _exact(name, a, b):
    return Fraction(a) * Fraction(b) if name == "two_prod" else Fraction(a) + Fraction(b)


@pytest.mark.parametrize("name", NAMES)
@given(a=ranged, b=ranged)
def test_the_result_and_its_error_are_the_exact_value(name, a, b):
    if name == "fast_two_sum":  # Dekker's condition
        a, b = (a, b) if abs(a) >= abs(b) else (b, a)
    s, e = _numba(name, a, b)
    assert s == (a * b if name == "two_prod" else a + b)  # the rounded result
    assert Fraction(s) + Fraction(e) == _exact(name, a, b)
    assert abs(e) <= abs(s) * 2.0**-53  # the error is below half an ulp of the result


@pytest.mark.parametrize("name", NAMES)
@given(pairs=st.lists(st.tuples(ranged, ranged), min_size=1, max_size=20))
def test_the_numpy_arrays_give_the_numba_scalars(name, pairs):
    a, b = (np.array(x) for x in zip(*pairs))
    if name == "fast_two_sum":
        a, b = np.where(np.abs(a) >= np.abs(b), a, b), np.where(np.abs(a) >= np.abs(b), b, a)
    s, e = getattr(eft_numpy, name)(a, b)
    assert [(x, y) for x, y in zip(s.tolist(), e.tolist())] == [_numba(name, x, y)
                                                                  for x, y in zip(a.tolist(), b.tolist())]


@given(values=st.lists(ranged, min_size=1, max_size=20))
def test_numpys_square_from_one_split_is_twoproduct_of_a_and_a(values):
    """two_square (the NumPy programs' a·a, one split and 2·ah·al) gives TwoProduct's exact (p, e)."""
    a = np.array(values)
    p, e = eft_numpy.two_square(a, *eft_numpy.split(a))
    assert [(x, y) for x, y in zip(p.tolist(), e.tolist())] == [_numba("two_prod", x, x) for x in values]
