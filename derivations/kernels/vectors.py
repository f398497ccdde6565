"""Exercise 1's operations as vectorised NumPy functions over batches of vectors, lambdified from the notation.

Each function is generated from the symbolic definition the derivation uses (⟨u, v⟩, ‖v‖, u × v, v/‖v‖, A v in
components) and applies to arrays of shape (..., 3) (and (..., 3, 3) for A), broadcasting.
"""

from functools import cache

import numpy as np
import sympy as sp

from ..proof.notation import Cross, Inner, Norm, vector

u_components = sp.symbols("u1:4", real=True)
v_components = sp.symbols("v1:4", real=True)
A_components = sp.symbols("A1:10", real=True)
_u, _v = vector("u"), vector("v")
_BIND = {_u: sp.ImmutableMatrix(u_components), _v: sp.ImmutableMatrix(v_components)}


def _components(expr):
    """A notation expression (⟨u, v⟩, ‖v‖, u × v) in components."""
    return expr.subs(_BIND).doit()


@cache
def _lambdified(name):
    """The lambdified component expression of one operation, built once."""
    A = sp.Matrix(3, 3, A_components)
    v = sp.Matrix(v_components)
    forms = {
        "inner": ((*u_components, *v_components), _components(Inner(_u, _v))),
        "norm": (v_components, _components(Norm(_v))),
        "cos_angle": ((*u_components, *v_components), _components(Inner(_u, _v) / (Norm(_u) * Norm(_v)))),
        "cross": ((*u_components, *v_components), list(_components(Cross(_u, _v)))),
        "normalize": (v_components, list(v / _components(Norm(_v)))),
        "matvec": ((*A_components, *v_components), list(A * v)),
    }
    args, expr = forms[name]
    return sp.lambdify(args, expr, modules="numpy", cse=True)


def _vectors(name, value, size=3):
    array = np.asarray(value)
    if array.dtype.kind in "iub":
        array = array.astype(np.float64)
    if array.dtype.kind != "f":
        raise TypeError(f"{name}: expected a float or integer array, got dtype {array.dtype}")
    if array.ndim == 0 or array.shape[-1] != size:
        raise ValueError(f"{name}: expected shape (..., {size}), got {array.shape}")
    return array


def _stack(parts, dtype):
    """Component arrays stacked along a last axis of length 3."""
    return np.stack(np.broadcast_arrays(*parts), axis=-1).astype(dtype, copy=False)


def inner(x, y):
    """⟨x, y⟩ over the last axis."""
    x, y = _vectors("x", x), _vectors("y", y)
    return np.asarray(_lambdified("inner")(*np.moveaxis(x, -1, 0), *np.moveaxis(y, -1, 0)))


def norm(v):
    """‖v‖ = √⟨v, v⟩ over the last axis."""
    v = _vectors("v", v)
    return np.asarray(_lambdified("norm")(*np.moveaxis(v, -1, 0)))


def cos_angle(x, y):
    """cos∠(x, y) = ⟨x, y⟩ / (‖x‖ ‖y‖)."""
    x, y = _vectors("x", x), _vectors("y", y)
    return np.asarray(_lambdified("cos_angle")(*np.moveaxis(x, -1, 0), *np.moveaxis(y, -1, 0)))


def cross(x, y):
    """x × y over the last axis."""
    x, y = _vectors("x", x), _vectors("y", y)
    return _stack(_lambdified("cross")(*np.moveaxis(x, -1, 0), *np.moveaxis(y, -1, 0)), np.result_type(x, y))


def normalize(v):
    """v / ‖v‖ over the last axis."""
    v = _vectors("v", v)
    return _stack(_lambdified("normalize")(*np.moveaxis(v, -1, 0)), v.dtype)


def matvec(A, v):
    """A v for A of shape (..., 3, 3) and v of shape (..., 3)."""
    A = np.asarray(A)
    if A.shape[-2:] != (3, 3):
        raise ValueError(f"A: expected shape (..., 3, 3), got {A.shape}")
    A, v = _vectors("A", A.reshape(*A.shape[:-2], 9), 9), _vectors("v", v)
    return _stack(_lambdified("matvec")(*np.moveaxis(A, -1, 0), *np.moveaxis(v, -1, 0)), np.result_type(A, v))
