"""The exact discriminant of a ray from its float inputs: Δ·2**scale correctly rounded to a pair, a miss kept a
miss, checked against Lagrange's identity Δ = r²‖d‖² − ‖d × f‖² (f = o − c) in rational arithmetic."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations.kernels.robust.exact_discriminant import discriminant, settled, settled_arrays

coordinate = st.floats(-1e6, 1e6, allow_subnormal=False)
RAY = st.tuples(*[coordinate] * 9, st.floats(1e-6, 1e6), st.integers(-60, 60))


def _lagrange(o1, o2, o3, d1, d2, d3, c1, c2, c3, r, scale):
    """Δ·2**scale by the cross product, exactly."""
    f = [Fraction(o) - Fraction(c) for o, c in ((o1, c1), (o2, c2), (o3, c3))]
    d = [Fraction(x) for x in (d1, d2, d3)]
    cross = (d[1] * f[2] - d[2] * f[1], d[2] * f[0] - d[0] * f[2], d[0] * f[1] - d[1] * f[0])
    return (Fraction(r) ** 2 * sum(x * x for x in d) - sum(x * x for x in cross)) * Fraction(2) ** scale


@given(RAY)
def test_the_pair_is_the_exact_discriminant_rounded(ray):
    hi, lo = discriminant(*ray)
    exact = _lagrange(*ray)
    if exact < 0 and float(exact) == 0:
        assert (hi, lo) == (-1.0, 0.0)  # a miss too small to round stays a miss
        return
    assert hi == float(exact) and lo == float(exact - Fraction(hi))
    assert np.sign(hi) == np.sign(exact)


@pytest.mark.numba
@given(rays=st.lists(RAY, min_size=1, max_size=8), uncertain=st.lists(st.booleans(), min_size=8, max_size=8))
def test_settled_replaces_the_uncertain_lanes_alone(rays, uncertain):
    flags = np.array(uncertain[:len(rays)])
    hi, lo = np.full(len(rays), 7.0), np.full(len(rays), 0.5)
    columns = [np.array(x) for x in zip(*rays)]
    got_hi, got_lo = settled_arrays(flags, hi, lo, *columns)
    for i, ray in enumerate(rays):
        expected = discriminant(*ray) if flags[i] else (7.0, 0.5)
        assert (got_hi[i], got_lo[i]) == expected == settled(bool(flags[i]), 7.0, 0.5, *map(float, ray[:10]),
                                                              ray[10])
