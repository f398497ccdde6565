"""Rounding rationals to float32/float64 and ULP distances."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from mpmath.libmp import from_rational, to_float

from derivations.measure.ulp import FORMATS, is_normal, round_rational, ulp, ulp_error

F64, F32 = FORMATS["float64"], FORMATS["float32"]
integer = st.integers(-(2**200), 2**200)
positive = st.integers(1, 2**200)


@given(num=integer, den=positive)
def test_float64_rounding_matches_python_true_division(num, den):
    assert round_rational(num, den, F64) == num / den


@given(num=integer, den=positive)
def test_float32_rounding_matches_mpmath(num, den):
    expected = to_float(from_rational(num, den, 24, "n"))  # one rounding to 24 bits, unbounded exponent
    if expected != 0 and (abs(expected) < 2.0**-126 or abs(expected) >= 2.0**128):
        return  # mpmath has no float32 exponent range; those cases are tested below
    assert round_rational(num, den, F32) == expected


def test_ties_go_to_even_and_the_range_ends():
    assert round_rational(2**53 + 1, 1, F64) == 2.0**53
    assert round_rational(2**53 + 3, 1, F64) == 2.0**53 + 4
    assert round_rational(1, 2**1075, F64) == 0.0  # half the smallest subnormal: ties to even (zero)
    assert round_rational(3, 2**1076, F64) == 5e-324
    assert round_rational(2**1024, 1, F64) == math.inf
    assert round_rational(-(2**128), 1, F32) == -math.inf
    assert round_rational(2**128 - 2**103, 1, F32) == math.inf  # the tie above float32's max goes to even
    assert round_rational(1, 2**149, F32) == float(np.nextafter(np.float32(0), np.float32(1)))
    assert round_rational(2**128 - 2**104 - 1, 1, F32) == float(np.finfo(np.float32).max)
    with pytest.raises(ValueError, match="den: expected a positive"):
        round_rational(1, 0, F64)


def test_ulp_of_normal_powers_of_two_and_zero():
    assert ulp(1.0, 0.0, np.float64) == 2.0**-52
    assert ulp(1.0, -1e-20, np.float64) == 2.0**-53  # exact value just below 1
    assert ulp(1.0, 0.0, np.float32) == 2.0**-23
    assert ulp(0.0, 0.0, np.float32) == 2.0**-149


def test_ulp_error_and_normality():
    assert ulp_error(1.0 + 2.0**-51, 1.0, 0.0, np.float64) == 2.0
    assert ulp_error(1.0, 1.0, 2.0**-54, np.float64) == 0.25
    assert np.isnan(ulp_error(np.nan, 1.0, 0.0, np.float64))
    np.testing.assert_array_equal(is_normal([1.0, 0.0, 1e-40, 1e39, np.inf], np.float32),
                                  [True, False, False, False, False])
