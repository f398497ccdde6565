"""The public roots API: ``roots()`` of rays against spheres.

Inputs are validated (shape, length, finiteness, zero directions, radii, dtype) with errors that name the
argument; float32 stays float32, float64 stays float64, integers become float64. The work is done by the
generated kernels (kernels/generate.py).
"""

import numpy as np

from .inputs import checked, common_dtype, float_array, known_method


def _rows(name, array, shape, dtype):
    """An input for the kernel and whether it is shared: one row (a camera origin, one sphere) stays one row,
    never broadcast; the broadcast shape is kept as it is; only a partial broadcast is copied (by rows())."""
    vector = name != "r"
    array = array.astype(dtype, copy=False)
    if name != "d" and array.size == (3 if vector else 1):
        return array.reshape(-1), True
    if (array.shape[:-1] if vector else array.shape) != shape:
        array = np.broadcast_to(array, (*shape, 3) if vector else shape)
    return array, False


def roots(origins, directions, centers, radii, *, method="robust"):
    """(t_near, t_far) of the rays o + t d on the spheres ‖p − c‖ = r, broadcast; NaN where the line misses.

    ``robust`` (the default) is right for every finite input: ±inf where a root passes the dtype's largest float.
    An input that is one row (a camera origin, one sphere) is read once, not broadcast; the values are checked in
    the kernel's own pass, and a bad one raises its named error before any result is returned."""
    from .generate import kernel

    arrays = {"o": float_array("origins", origins, vectors=True),
              "d": float_array("directions", directions, vectors=True),
              "c": float_array("centers", centers, vectors=True), "r": float_array("radii", radii)}
    o, d, c, r = arrays.values()
    method = known_method(method)
    try:
        shape = np.broadcast_shapes(o.shape[:-1], d.shape[:-1], c.shape[:-1], r.shape)
    except ValueError:
        raise ValueError(f"origins, directions, centers, radii: shapes {o.shape}, {d.shape}, {c.shape}, {r.shape} "
                         "do not broadcast (vectors (..., 3), radii (...))") from None
    dtype = common_dtype(o, d, c, r)
    if not np.prod(shape, dtype=np.int64):
        _check_all(o, d, c, r)
        return np.empty(shape, dtype), np.empty(shape, dtype)
    inputs, shared = {}, []
    for name, array in arrays.items():
        inputs[name], one = _rows(name, array, shape, dtype)
        shared += [name] * one
    (t_near, t_far), valid = kernel(method, "numba", dtype, ("t_near", "t_far"), shared=tuple(shared)).checked(
        *inputs.values())
    if not valid:  # some row may be bad: the exact checks raise its named error (else the rows were good)
        _check_all(o, d, c, r)
    return t_near.reshape(shape), t_far.reshape(shape)


def _check_all(o, d, c, r):
    """The named error of the first bad input, if any."""
    checked("origins", o), checked("directions", d, nonzero_rows=True), checked("centers", c)
    checked("radii", r, positive=True)
