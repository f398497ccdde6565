"""Generated kernels agree with exact roots; specialised kernels agree with the general one; op counts shrink."""

from fractions import Fraction

import numpy as np
import pytest

from derivations.kernels import generate as kernels
from derivations.measure import regimes as stress
from derivations.measure.exact import exact_roots
from derivations.sheet.formulations import METHODS
from tests.rays import unit_rows

pytestmark = pytest.mark.numba


def _rays(n, dtype, seed=0):
    """Ordinary rays at spheres a few radii away, about half of them hitting."""
    rng = np.random.default_rng(seed)
    c = rng.uniform(-5, 5, (n, 3))
    r = rng.uniform(0.5, 2, n)
    o = c + rng.uniform(2, 6, n)[:, None] * r[:, None] * unit_rows(rng, n)
    d = (c + 1.5 * r[:, None] * unit_rows(rng, n)) - o
    return [x.astype(dtype) for x in (o, d, c, r)]


@pytest.mark.parametrize("backend", kernels.BACKENDS)
@pytest.mark.parametrize("dtype", ["float32", "float64"])
@pytest.mark.parametrize("method", METHODS)
def test_every_method_agrees_with_exact_roots(method, backend, dtype):
    o, d, c, r = _rays(200, dtype)
    exact = exact_roots(o, d, c, r)
    hit, t_near, t_far = kernels.kernel(method, backend, dtype, ("hit", "t_near", "t_far"))(o, d, c, r)
    assert t_near.dtype == dtype and hit.dtype == bool
    assert np.array_equal(hit, exact.hit)
    near, far = exact.ulp_error(t_near, t_far)
    limit = 2.0 if method == "robust" else (1e4 if dtype == "float32" else 1e6)
    assert np.nanmax(near) <= limit and np.nanmax(far) <= limit
    assert np.array_equal(np.isnan(t_near), ~exact.hit)


def test_robust_on_an_origin_on_the_surface_against_fractions():
    # c = 0, r = 1, origin (1, 0, 0) + tiny: one root is tiny, fixed only by exact arithmetic.
    o = np.array([[1.0 + 2.0**-40, 0.0, 0.0]])
    d = np.array([[-1.0, 1e-3, 0.0]])
    c, r = np.zeros((1, 3)), np.ones(1)
    t_near, t_far = kernels.kernel("robust", "numba", "float64")(o, d, c, r)
    f = [Fraction(x) for x in o[0]]
    dd = [Fraction(x) for x in d[0]]
    a = sum(x * x for x in dd)
    h = sum(x * y for x, y in zip(dd, f))
    C = sum(x * x for x in f) - 1
    # the small root is C / q with q = −(h + √Δ) (h < 0 here: the root near 0 is c/q's partner);
    # check the residual of the quadratic at the computed root instead of a square root of a Fraction
    for t in (t_near[0], t_far[0]):
        T = Fraction(t)
        residual = a * T * T + 2 * h * T + C
        slope = abs(2 * a * T + 2 * h)
        assert abs(residual) / slope <= 2 * Fraction(np.spacing(abs(t)))


@pytest.mark.parametrize("method", [m if m in ("textbook", "robust") else pytest.param(m, marks=pytest.mark.slow)
                                    for m in METHODS])  # four kernels each: the default run compiles two methods'
def test_specialised_kernels_match_the_general_one(method):
    o, d, c, r = _rays(300, "float64", seed=3)
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    hit, t_near, t_far = kernels.kernel(method, "numba", "float64", ("hit", "t_near", "t_far"))(o, d, c, r)
    (hit_only,) = kernels.kernel(method, "numba", "float64", ("hit",))(o, d, c, r)
    (near_only,) = kernels.kernel(method, "numba", "float64", ("t_near",))(o, d, c, r)
    unit_near, unit_far = kernels.kernel(method, "numba", "float64", ("t_near", "t_far"), unit=True)(o, d, c, r)
    assert np.array_equal(hit_only, hit)
    np.testing.assert_allclose(near_only, t_near, rtol=1e-12)  # cse may order the roundings differently
    np.testing.assert_allclose(unit_near, t_near, rtol=1e-12)
    np.testing.assert_allclose(unit_far, t_far, rtol=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_op_counts_shrink_with_what_is_skipped(method):
    full = kernels.count_ops(method, ("t_near", "t_far"))
    assert kernels.count_ops(method, ("hit",)) < full
    assert kernels.count_ops(method, ("t_near", "t_far"), unit=True) < full
    assert kernels.count_ops(method, ("t_near",)) <= full


@pytest.mark.parametrize("method", ["textbook", "half_b", "stable", "robust"])
def test_hit_only_code_has_no_square_root(method):
    source = kernels.kernel(method, "numba", "float32", ("hit",)).source
    scalar = source[source.index("@jit"):source.index("bind(globals()")]  # the programs, not the loops
    assert "sqrt" not in scalar


def test_bad_requests_are_clear_errors():
    with pytest.raises(ValueError, match="need: expected"):
        kernels.kernel("stable", "numba", "float64", ("normal",))
    with pytest.raises(ValueError, match="backend: expected"):
        kernels.kernel("stable", "cuda", "float64")
    with pytest.raises(TypeError, match="dtype: expected"):
        kernels.kernel("stable", "numba", "int32")


@pytest.mark.parametrize("backend", kernels.BACKENDS)
@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_robust_secondary_rays_within_2_ulp_of_exact(backend, dtype):
    # Regression: origins on the surface (one root ≈ 0) were 97/163 ulp off in float64 when c = ‖o − c‖² − r²
    # was double-double of a rounded f; now f is exact and c one exact sum.
    sample = stress.generate("secondary", 300, np.dtype(dtype), seed=11)
    exact = exact_roots(*sample)
    t_near, t_far = kernels.kernel("robust", backend, dtype)(*sample)
    near, far = exact.ulp_error(t_near, t_far)
    assert np.nanmax(near) <= 2 and np.nanmax(far) <= 2
    assert np.array_equal(~np.isnan(t_near), exact.hit)


@pytest.mark.parametrize("backend", kernels.BACKENDS)
@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_flagged_lanes_are_recomputed_and_the_rest_kept(backend, dtype):
    # float32's flagged lanes go through two more programs (compensated, then precise), float64's through one.
    sample = stress.generate("secondary", 2 * kernels.LANES + 77, np.dtype(dtype), seed=12)  # full blocks, a short one
    exact = exact_roots(*sample)
    k = kernels.kernel("robust", backend, dtype)
    fast_near, fast_far, verdict = k.first_pass(*sample)
    near, far = k(*sample)
    fast_wrong = np.fmax(*exact.ulp_error(fast_near, fast_far)) > 2
    assert fast_wrong.any() and not (fast_wrong & verdict).any()  # the bound catches every wrong fast lane
    assert np.nanmax(np.fmax(*exact.ulp_error(near, far))) <= 2  # ... and the second pass puts it right
    assert np.array_equal(near[verdict], fast_near[verdict]) and np.array_equal(far[verdict], fast_far[verdict])


@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_robust_bound_flags_few_ordinary_lanes(dtype):
    # The fast pass must stay the common case, or the two-pass design buys nothing.
    sample = stress.generate("ordinary", 2000, np.dtype(dtype))
    *_, verdict = kernels.kernel("robust", "numba", dtype).first_pass(*sample)
    assert verdict.mean() > 0.95


@pytest.mark.parametrize("backend", kernels.BACKENDS)
@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_exact_tangents_pass_every_program_down_to_the_precise_one(backend, dtype):
    # Δ = 0 exactly: no error bound can certify its sign, so only the last program decides these lanes.
    n = 2 * kernels.LANES + 5
    rng = np.random.default_rng(3)
    o = np.column_stack([-rng.integers(2, 50, n), np.ones(n), np.zeros(n)]).astype(dtype)  # the line y = 1 ...
    d = np.tile(np.array([1.0, 0.0, 0.0], dtype), (n, 1))
    c, r = np.zeros((n, 3), dtype), np.ones(n, dtype)  # ... touches the unit sphere at (0, 1, 0)
    t_near, t_far = kernels.kernel("robust", backend, dtype)(o, d, c, r)
    assert np.array_equal(t_near, -o[:, 0]) and np.array_equal(t_far, -o[:, 0])
