"""Rays on which robust has broken its promise, found by ``derivations stress`` and Hypothesis; each test names what
broke."""

import numpy as np
import pytest

from derivations.kernels.roots import roots
from derivations.measure.exact import exact_roots
from derivations.measure.metrics import ROBUST_BOUND_ULPS
from derivations.scene import Scene

pytestmark = pytest.mark.numba

# A secondary ray leaving a sphere of r ≈ 19.3 (float64): the exact tiny root is 1.93e-16.
SECONDARY = ([-9.568909166545138, -16.74559104145399, 16.043109083345485],
             [-0.5773502691896258, -0.5773502691896258, -0.5773502691896258], [0.0, 0.0, 17.0], 19.31047597009436)
# A sphere of r ≈ 0.74 at distance 3.6e7 (float64), hit at t ≈ 3.57e7.
FAR_SMALL = ([-0.21068825359425714, -0.22160800594229557, -0.2273295687114767],
             [-0.4216320117441249, -0.7001208215269408, 0.5762441166181601],
             [-15051585.925238112, -24993190.544207346, 20570989.978923306], 0.7393859913198101)


def _arrays(ray):
    return tuple(np.asarray(x, dtype=np.float64) for x in ray)


def test_secondary_ray_tiny_root_within_bound_float64():
    o, d, c, r = _arrays(SECONDARY)
    near, far = exact_roots(o, d, c, r).ulp_error(*roots(o, d, c, r, method="robust"))
    assert near <= ROBUST_BOUND_ULPS and far <= ROBUST_BOUND_ULPS


def test_far_small_sphere_roots_are_right_float64():
    o, d, c, r = _arrays(FAR_SMALL)
    near, far = exact_roots(o, d, c, r).ulp_error(*roots(o, d, c, r, method="robust"))
    assert near <= ROBUST_BOUND_ULPS and far <= ROBUST_BOUND_ULPS


@pytest.mark.parametrize("need", [("t",), ("hit",)])
def test_far_small_sphere_is_hit_by_the_closest_hit_query_float64(need):
    o, d, c, r = _arrays(FAR_SMALL)
    hits = Scene(c[None], np.array([r])).intersect(o, d[None], need=need)
    if "t" in need:
        assert hits.t[0] == exact_roots(o, d, c, r).t_near
    else:
        assert hits.hit[0]


def test_ray_leaving_the_surface_is_not_a_hit_only_hit_float64():
    o, d, c, r = _arrays(([-0.6246950475544243, -0.6246950475544243, -0.4685212856658182],
                          [-0.5773502691896258, -0.5773502691896258, -0.5773502691896258], [0.0, 0.0, 0.0], 1.0))
    exact = exact_roots(o, d, c, r)
    assert exact.t_far < 0  # both roots behind the origin: nothing to hit
    assert not Scene(c[None], np.array([r])).intersect(o, d[None], need=("hit",)).hit[0]


def test_far_small_miss_is_a_miss_on_the_numpy_backend_float64():
    from derivations.kernels.generate import kernel

    o, d, c, r = (np.asarray([x], dtype=np.float64) for x in (
        [0.5636739004396378, -0.2790101067080841, 0.8953744871813383],
        [-0.7353231066786073, -0.5671914541340093, 0.37093635996201463],
        [-102241456.32319337, -78863942.9682629, 51576070.969984464], 2.869708818020025))
    assert not exact_roots(o, d, c, r).hit[0]
    assert np.all(np.isnan(kernel("robust", "numpy", "float64")(o, d, c, r)))


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_roots_near_the_largest_float_are_not_nan_float64(backend):
    from derivations.kernels.generate import kernel

    o, d, c, r = (np.asarray([x], dtype=np.float64) for x in ([0, 0, -1e308], [0, 0, 1], [0, 0, 0], 1e307))
    t_near, t_far = kernel("robust", backend, "float64")(o, d, c, r)
    assert (t_near[0], t_far[0]) == (9e307, 1.1e308)  # o − c at 1e308: both roots are floats


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_subnormal_direction_that_hits_gives_inf_not_nan_float64(backend):
    from derivations.kernels.generate import kernel

    o, d, c, r = (np.asarray([x], dtype=np.float64) for x in ([0, 0, -5.0], [0, 0, 1e-310], [0, 0, 0], 1.0))
    t_near, t_far = kernel("robust", backend, "float64")(o, d, c, r)
    assert t_near[0] == t_far[0] == np.inf  # t = 4e310 and 6e310: past the range
    assert Scene(c, r).intersect(o[0], d, need=("hit",)).hit[0]


@pytest.mark.parametrize("scale", [1e100, 1e200, 1e-100, 1e-200])
@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_scaled_scenes_hit_where_the_unit_scene_hits_float64(scale, backend):
    """Positions and directions at 1e±100 and 1e±200 (t of order 1): every hit found, within the bound."""
    from derivations.kernels.generate import kernel
    from derivations.measure.metrics import compare
    from derivations.measure.regimes import generate

    o, d, c, r = generate("ordinary", 60, np.float64, seed=14)
    o, d, c, r = o * scale, d * scale, c * scale, r * scale
    metrics = compare(exact_roots(o, d, c, r), *kernel("robust", backend, "float64")(o, d, c, r))
    assert metrics["hits"] > 0 and metrics["disagreements"] == metrics["nonfinite"] == 0
    assert max(metrics["t_near"]["max"], metrics["t_far"]["max"]) <= ROBUST_BOUND_ULPS
