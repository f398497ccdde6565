"""Exercise 1's lambdified operations agree with the exact results at the sheet's inputs (float64, ≤ 1 ULP)."""

import numpy as np
import pytest
import sympy as sp

from derivations.kernels import vectors as numeric
from derivations.sheet import exercise1 as e1

x = np.array([np.sqrt(2.0), 1.0, 0.0])
y = np.array([1.0, 1.0, 1.0])
A = np.array([[1, 1, 1], [2, 2, 1], [-1, -3, -3]], dtype=float)


def _exact(value):
    """The exact result correctly rounded to float64 (50 digits, then nearest)."""
    if isinstance(value, sp.MatrixBase):
        return np.array([float(sp.N(v, 50)) for v in value])
    return float(sp.N(value, 50))


def _ulps(computed, exact):
    computed, exact = np.atleast_1d(computed), np.atleast_1d(exact)
    return np.abs(computed - exact) / np.spacing(np.maximum(np.abs(exact), np.finfo(float).tiny))


# x is √2 rounded, so the exact values are those of the sheet: compare at the float inputs' own exact values.
def _at_float_x(expr):
    return expr.subs(sp.sqrt(2), sp.Rational(*np.float64(np.sqrt(2.0)).as_integer_ratio()))


@pytest.mark.parametrize("name, computed", [
    ("norm_x", lambda: numeric.norm(x)),
    ("norm_y", lambda: numeric.norm(y)),
    ("inner_xy", lambda: numeric.inner(x, y)),
    ("cos_angle", lambda: numeric.cos_angle(x, y)),
    ("z", lambda: numeric.cross(x, y)),
    ("norm_z", lambda: numeric.norm(numeric.cross(x, y))),
    ("z_hat", lambda: numeric.normalize(numeric.cross(x, y))),
    ("u", lambda: numeric.matvec(A, numeric.normalize(numeric.cross(x, y)))),
])
def test_sheet_results_within_one_ulp(name, computed):
    exact = _exact(_at_float_x(e1.derivation().result(name)))
    assert np.all(_ulps(computed(), exact) <= 1.0), (name, computed(), exact)


def test_batches_broadcast():
    rng = np.random.default_rng(0)
    u, v = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    np.testing.assert_allclose(numeric.cross(u, v), np.cross(u, v), rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(numeric.inner(u, v), np.einsum("ij,ij->i", u, v), rtol=1e-14)
    M = rng.normal(size=(5, 3, 3))
    np.testing.assert_allclose(numeric.matvec(M, v), np.einsum("nij,nj->ni", M, v), rtol=1e-13, atol=1e-14)
    assert numeric.normalize(u.astype(np.float32)).dtype == np.float32


def test_bad_shapes_and_dtypes():
    with pytest.raises(ValueError, match="x: expected shape"):
        numeric.inner(np.ones(2), np.ones(3))
    with pytest.raises(TypeError, match="v: expected a float"):
        numeric.norm(np.array(["a", "b", "c"]))
    with pytest.raises(ValueError, match="A: expected shape"):
        numeric.matvec(np.ones((2, 2)), np.ones(3))
