"""Error metrics against exact roots: ULP statistics, hit/miss, sign and NaN/inf counts, first hits, the bound."""

import numpy as np

from derivations.measure.exact import exact_roots
from derivations.measure.metrics import compare, compare_first_hit, first_hit, max_ulp, within_bound

# Four rays along +x from the origin: roots (4, 6), (-1, 1) from inside, (-6, -4) behind, and a miss.
RAYS = (np.zeros((4, 3)), np.tile([1.0, 0, 0], (4, 1)), np.array([[5.0, 0, 0], [0, 0, 0], [-5, 0, 0], [5, 3, 0]]),
        np.ones(4))
EXACT = exact_roots(*RAYS)


def test_exact_answers_have_no_error():
    metrics = compare(EXACT, EXACT.t_near, EXACT.t_far)
    assert metrics["rays"] == 4 and metrics["hits"] == 3
    assert metrics["t_near"] == {"median": 0.0, "p99": 0.0, "max": 0.0}
    assert metrics["disagreements"] == metrics["sign_errors"] == metrics["nonfinite"] == 0
    assert within_bound(metrics) and max_ulp(metrics) == 0.0


def test_each_kind_of_error_is_counted():
    near = np.array([np.nextafter(4.0, 9), 1e-300, np.nan, 7.0])  # 1 ULP; sign flipped; NaN on a hit; hit a miss
    far = np.array([6.0, 1.0, -4.0, 8.0])
    metrics = compare(EXACT, near, far)
    assert metrics["disagreements"] == 1  # the miss reported as a hit (ray 3 still has a far root: a hit)
    assert metrics["sign_errors"] == 1 and metrics["nonfinite"] == 1
    assert metrics["t_near"]["max"] == 2.0**52 and not within_bound(metrics)  # |1e-300 − (−1)| in ULPs of 1
    assert within_bound(compare(EXACT, np.where(np.isnan(EXACT.t_near), np.nan, np.nextafter(EXACT.t_near, 9)),
                                EXACT.t_far))  # 1 ULP everywhere is inside a 2 ULP bound


def test_first_hit_and_its_comparison():
    np.testing.assert_array_equal(first_hit(EXACT.t_near, EXACT.t_far), [4.0, 1.0, np.inf, np.inf])
    metrics = compare_first_hit(EXACT, [4.0, 1.0, np.inf, 2.0])
    assert metrics["hits"] == 2 and metrics["disagreements"] == 1 and metrics["t_first"]["max"] == 0.0
    assert not within_bound(metrics) and within_bound(compare_first_hit(EXACT, [4.0, 1.0, np.inf, np.inf]))


def test_roots_past_the_range_must_be_inf_and_subnormal_ones_within_a_spacing():
    # from z = −5 along a subnormal d the roots 4e310, 6e310 overflow; from z = −1 along 1.7e308·ẑ to r = 0.5
    # they are 2.9e-309 and 8.8e-309, subnormal
    overflow = exact_roots([[0, 0, -5.0]], [[0, 0, 1e-310]], np.zeros((1, 3)), np.ones(1))
    subnormal = exact_roots([[0, 0, -1.0]], [[0, 0, 1.7e308]], np.zeros((1, 3)), np.full(1, 0.5))
    assert np.isinf(overflow.t_near[0]) and 0 < subnormal.t_near[0] < np.finfo(np.float64).tiny
    assert compare(overflow, [np.inf], [np.inf])["range_errors"] == 0
    assert compare(overflow, [np.finfo(np.float64).max], [np.inf])["range_errors"] == 1
    assert compare(subnormal, subnormal.t_near, subnormal.t_far)["range_errors"] == 0
    assert not within_bound(compare(subnormal, 2 * subnormal.t_near, subnormal.t_far))
    assert compare_first_hit(overflow, [np.inf], hit=[True])["disagreements"] == 0  # a root past max is a hit
