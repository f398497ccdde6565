"""The checks of a query's inputs, shared by ``roots()`` and the scene: float arrays of the right shape whose
values are valid, each error naming the argument and what was expected."""

from math import isfinite

import numpy as np

from ..sheet.formulations import METHODS

SMALL = 12  # values up to which an array's finiteness is checked in Python (more: scanned in Numba)


def float_array(name, value, vectors=False):
    """value as a float array: float32/float64 kept, integers and bools to float64, anything else a TypeError;
    (vectors) a shape other than (..., 3) a ValueError."""
    array = np.asarray(value)
    if array.dtype.kind in "iub":
        array = array.astype(np.float64)
    if array.dtype not in (np.float32, np.float64):
        raise TypeError(f"{name}: expected a float32, float64 or integer array, got dtype {array.dtype}")
    if vectors and (array.ndim == 0 or array.shape[-1] != 3):
        raise ValueError(f"{name}: expected shape (..., 3) (3-vectors), got shape {array.shape}")
    return array


def checked(name, array, nonzero_rows=False, positive=False, threads=True):
    """array, after a ValueError for NaN or infinity, (nonzero_rows) an all-zero 3-vector or (positive) a value ≤ 0;
    a large array scanned on Numba's threads where ``threads`` (validate.py)."""
    # Numba scans, imported with the kernels that need them
    from .validate import all_finite, has_zero_vector, plainly_valid_vectors

    if nonzero_rows and array.size and plainly_valid_vectors(array, threads):
        return array
    if array.size <= SMALL:  # a camera origin, one sphere: in Python, cheaper than a call into Numba
        finite = all(map(isfinite, array.ravel().tolist()))
    else:
        finite = all_finite(array, threads)
    if not finite:
        raise ValueError(f"{name}: expected finite values, got NaN or infinity")
    if nonzero_rows and array.size and has_zero_vector(array, threads):
        raise ValueError(f"{name}: expected nonzero vectors, got a zero-length direction")
    if positive and np.any(array <= 0):
        raise ValueError(f"{name}: expected radii > 0, got {array[array <= 0].ravel()[0].item()!r}")
    return array


def float_values(name, value, vectors=False, nonzero_rows=False, positive=False):
    """``float_array`` then ``checked`` on this thread: a float array whose values are valid, for a scene, whose
    queries spend tens of ns a ray, where the scans' threads would save µs and cost seconds of a fresh compile."""
    return checked(name, float_array(name, value, vectors), nonzero_rows, positive, threads=False)


def finite_vectors(name, value, nonzero_rows=False):
    """An (..., 3) array of finite vectors."""
    return float_values(name, value, vectors=True, nonzero_rows=nonzero_rows)


def positive_radii(value, name="radii"):
    """Radii: finite and > 0."""
    return float_values(name, value, positive=True)


def nonzero_directions(value):
    """Directions: finite, nonzero 3-vectors."""
    return finite_vectors("directions", value, nonzero_rows=True)


def known_method(method):
    """The method, a ValueError unless it is one of METHODS."""
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    return method


def common_dtype(*arrays):
    """The common float type: float64 if any input is float64, else float32."""
    return "float64" if any(a.dtype.itemsize == 8 for a in arrays) else "float32"
