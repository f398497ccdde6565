"""The float32 node step (bvh/slab_lanes.py) never misses a box: against exact rational slab tests, every box a ray
enters within [lo, best] has its bit set, and each entry written is at most the exact entry (lo ≥ 0)."""

from fractions import Fraction

import numba
import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from derivations.scene.bvh.build import WIDE
from derivations.scene.bvh.slab_lanes import OFFSET_ERROR, TINY_LANES, entered_lanes, lane_widening, takes_lanes
from derivations.scene.float_keys import down32, up32

pytestmark = pytest.mark.numba


@numba.njit
def _step(bounds, near, inverse_single, offset, lo, best, widen):
    """entered_lanes on node 0 of ``bounds``: (mask, entries)."""
    entries = np.empty(WIDE, np.float32)
    mask = entered_lanes(bounds, 0, near, inverse_single, offset, lo, best, widen, entries)
    return mask, entries


def _exact(bounds, origin, d, lo, best):
    """Per slot: (entered within [lo, best], max(lo, exact entry)) in rational arithmetic."""
    out = []
    for s in range(WIDE):
        enter, leave = Fraction(lo), Fraction(best) if np.isfinite(best) else None
        for k in range(3):
            low, high = Fraction(float(bounds[0, k, s])), Fraction(float(bounds[0, k + 3, s]))
            t1, t2 = (low - Fraction(origin[k])) / Fraction(d[k]), (high - Fraction(origin[k])) / Fraction(d[k])
            enter = max(enter, min(t1, t2))
            leave = min(t2 if leave is None else leave, max(t1, t2))
        out.append((enter <= leave, enter))
    return out


coordinate = st.floats(-2.0**20, 2.0**20, allow_nan=False)
component = st.one_of(st.floats(-4.0, 4.0), st.floats(-2.0**-30, 2.0**-30), st.floats(-2.0**30, 2.0**30))


@settings(max_examples=300, deadline=None)
@given(origin=st.tuples(coordinate, coordinate, coordinate), d=st.tuples(component, component, component),
       single_origin=st.booleans(), seed=st.integers(0, 2**32 - 1), lo=st.sampled_from([0.0, 2.0**-30, 0.5, 3.0]),
       best=st.sampled_from([np.inf, 1.0, 10.0, 2.0**40]))
def test_every_box_entered_in_exact_arithmetic_has_its_bit(origin, d, single_origin, seed, lo, best):
    origin = np.array(origin, np.float32 if single_origin else np.float64).astype(np.float64)
    d = np.array(d, np.float32).astype(np.float64)
    assume(np.all(d != 0))
    single = tuple(np.float32(x) for x in origin)
    with np.errstate(over="ignore"):  # a subnormal component: 1/d overflows, and the step does not take the ray
        inverse_single = tuple(np.float32(1.0) / np.float32(x) for x in d)
    assume(takes_lanes(single, inverse_single))
    rng = np.random.default_rng(seed)
    # boxes about points along the ray and beside it, some of zero width, some with a plane through the origin
    t = rng.choice([0.0, 1e-6, 0.3, 1.0, 5.0, 1e3], WIDE) * rng.uniform(0.5, 1.5, WIDE)
    middle = origin + t[:, None] * d + rng.normal(size=(WIDE, 3)) * rng.choice([0.0, 1e-6, 0.1, 1.0], (WIDE, 1))
    half = np.abs(rng.normal(size=(WIDE, 3))) * rng.choice([0.0, 1e-7, 0.05, 2.0], (WIDE, 1))
    low, high = (middle - half).astype(np.float32), (middle + half).astype(np.float32)
    flat = rng.uniform(size=WIDE) < 0.2
    low[flat, 0] = np.float32(origin[0])
    bounds = np.ascontiguousarray(np.concatenate([np.minimum(low, high).T, np.maximum(low, high).T])[None])
    near = tuple(k if inverse_single[k] >= 0 else k + 3 for k in range(3))
    offset = tuple(single[k] * inverse_single[k] for k in range(3))
    widen = lane_widening(tuple(origin), single, inverse_single, offset)
    mask, entries = _step(bounds, near, inverse_single, offset, down32(lo), up32(best), widen)
    for s, (inside, enter) in enumerate(_exact(bounds, origin, d, lo, best)):
        if inside:
            assert (mask >> s) & 1, (s, bounds[0, :, s], origin, d, lo, best)
            assert Fraction(float(entries[s])) <= enter


magnitude = st.one_of(st.floats(-2.0**62, 2.0**62), st.floats(-2.0**-60, 2.0**-60), st.floats(-4.0, 4.0))
eligible_inverse = st.one_of(st.floats(2.0**-64, 2.0**64), st.floats(-(2.0**64), -(2.0**-64)))


@settings(max_examples=500, deadline=None)
@given(origin=st.tuples(magnitude, magnitude, magnitude), inverse=st.tuples(*[eligible_inverse] * 3),
       single_origin=st.booleans())
@example(origin=(3e-46, 0.0, 0.0), inverse=(2.0**20, 1.0, 1.0), single_origin=False)  # o₃₂ = 0: |o − o₃₂| < 2⁻¹⁴⁹
def test_the_widening_covers_what_the_roundings_move_a_plane_by(origin, inverse, single_origin):
    """lane_widening is at least (A + TINY_LANES)(1 + 2⁻²⁰) in exact arithmetic, A the largest over axes of
    |o − o₃₂|·|1/d| + 2⁻²³|q| (docs/design.md), for float64 and float32 origins from 2⁻⁶⁰ to 2⁶²."""
    origin = np.array(origin, np.float32 if single_origin else np.float64).astype(np.float64)
    single = tuple(np.float32(x) for x in origin)
    inverse_single = tuple(np.float32(x) for x in inverse)
    offset = tuple(single[k] * inverse_single[k] for k in range(3))
    assume(takes_lanes(single, inverse_single) and all(np.isfinite(offset)))
    largest = max(abs(Fraction(origin[k]) - Fraction(float(single[k]))) * abs(Fraction(float(inverse_single[k])))
                  + Fraction(OFFSET_ERROR) * abs(Fraction(float(offset[k]))) for k in range(3))
    widen = lane_widening(tuple(origin), single, inverse_single, offset)
    assert Fraction(float(widen)) >= (largest + Fraction(TINY_LANES)) * (1 + Fraction(2) ** -20)


def test_a_box_the_ray_misses_clearly_is_not_entered():
    """The step is conservative, not blind: boxes far off the ray, or wholly behind it, get no bit."""
    origin, d = np.zeros(3), np.array([1.0, 0.5, 0.25])
    single = tuple(np.float32(x) for x in origin)
    inverse_single = tuple(np.float32(1.0) / np.float32(x) for x in d)
    offset = tuple(single[k] * inverse_single[k] for k in range(3))
    centres = np.array([[4, 2, 1], [4, -2, 1], [-4, -2, -1], [8, 4, 2], [0, 0, 5], [40, 20, 10], [1, 9, 1], [2, 1, .5]])
    bounds = np.ascontiguousarray(np.concatenate([(centres - 0.5).T, (centres + 0.5).T])[None], np.float32)
    mask, entries = _step(bounds, (0, 1, 2), inverse_single, offset, np.float32(0.0), np.float32(20.0),
                          lane_widening(tuple(origin), single, inverse_single, offset))
    assert [(mask >> s) & 1 for s in range(WIDE)] == [1, 0, 0, 1, 0, 0, 0, 1]
    assert abs(entries[0] - 3.5) < 1e-5 and abs(entries[3] - 7.5) < 1e-5
    with pytest.raises(numba.TypingError, match="bounds must be a C-contiguous float32 array"):
        _step(bounds.transpose(0, 2, 1).copy().transpose(0, 2, 1), (0, 1, 2), inverse_single, offset,
              np.float32(0.0), np.float32(20.0), np.float32(0.0))
