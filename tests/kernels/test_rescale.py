"""Exact power-of-two rescaling: scaled rays equal the given ones times powers of two, roots scaled back with one
rounding (Numba scalars and NumPy arrays alike)."""

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from derivations.kernels.robust.rescale import rescale, rescale_arrays, unscale, unscale_arrays
from derivations.measure.ulp import FORMATS, round_rational

pytestmark = pytest.mark.numba

finite = st.floats(allow_nan=False, allow_infinity=False, allow_subnormal=True)
SETTINGS = settings(max_examples=200)


def _power_of_two(ratio):
    """log2 of a Fraction that is a power of two (None if it is not one)."""
    n, d = ratio.numerator, ratio.denominator
    if n & (n - 1) == 0 and d & (d - 1) == 0 and n > 0:
        return n.bit_length() - d.bit_length()
    return None


@pytest.mark.numba
@SETTINGS
@given(o=st.tuples(finite, finite, finite), d=st.tuples(finite, finite, finite), c=st.tuples(finite, finite, finite),
       r=finite.map(abs))
def test_rescale_scales_exactly_into_unit_range(o, d, c, r):
    assume(r > 0 and any(d))
    out = rescale(*o, *d, *c, r)
    assert out == tuple(np.asarray(x).item() for x in rescale_arrays(*map(np.array, (*o, *d, *c, r))))
    f, d_scaled, r_scaled, shift = out[:6], out[6:9], out[9], out[10]
    direction = _power_of_two(Fraction(max(map(abs, d_scaled))) / Fraction(max(map(abs, d))))
    assert direction is not None
    scale = Fraction(2) ** (direction - shift)  # the positions' power of two: t scales by 2**shift
    lost = Fraction(2) ** -1070  # what may be lost: parts below 2⁻¹⁰⁷⁴ after scaling
    assert abs(Fraction(r_scaled) - Fraction(r) * scale) <= lost
    for k in range(3):  # f = o − c exactly, scaled
        assert abs(Fraction(f[2 * k]) + Fraction(f[2 * k + 1]) - (Fraction(o[k]) - Fraction(c[k])) * scale) <= lost
        assert abs(Fraction(d_scaled[k]) - Fraction(d[k]) * Fraction(2) ** direction) <= lost
    assert 0.5 <= max(abs(f[0]), abs(f[2]), abs(f[4]), r_scaled) < 1 and 0.5 <= max(map(abs, d_scaled)) < 1


@pytest.mark.numba
@SETTINGS
@given(hi=st.floats(0.5, 2) | st.floats(-2, -0.5), lo_ulps=st.floats(-0.5, 0.5), shift=st.integers(-1200, 1100))
def test_unscale_rounds_once_into_subnormals_and_past_the_range(hi, lo_ulps, shift):
    lo = lo_ulps * math.ulp(hi)
    exact = (Fraction(hi) + Fraction(lo)) * Fraction(2) ** shift
    want = round_rational(exact.numerator, exact.denominator, FORMATS["float64"])
    assert unscale(hi, lo, shift) == want
    assert unscale_arrays(np.array([hi]), np.array([lo]), np.array([shift]))[0] == want


@pytest.mark.numba
def test_unscale_breaks_a_tie_of_hi_by_the_sign_of_lo():
    hi = 1.5  # 1.5·2⁻¹⁰⁷⁴ lies halfway between 1 and 2 subnormal spacings
    assert unscale(hi, 0.0, -1074) == 2 * 2.0**-1074  # ties to even
    assert unscale(hi, -2.0**-60, -1074) == 2.0**-1074
    assert unscale(2.5, 2.0**-60, -1074) == 3 * 2.0**-1074
