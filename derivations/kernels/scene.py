"""The public numeric API: ``roots()`` of rays against spheres, and ``Scene(...).intersect()`` for closest hits.

Inputs are validated (shape, length, finiteness, zero directions, radii, dtype) with errors that name the
argument; float32 stays float32, float64 stays float64, integers become float64. The work is done by the
generated kernels (kernels/generate.py).
"""

from math import inf, isfinite
from typing import NamedTuple

import numpy as np

from ..sheet.formulations import METHODS

FIELDS = ("hit", "t", "index", "point", "normal")
SMALL = 12  # values up to which an array's finiteness is checked in Python (more: scanned in Numba)


class Hits(NamedTuple):
    """Closest hit per ray; a field not asked for in ``need`` is None."""

    hit: object
    t: object
    index: object
    point: object
    normal: object


def _array(name, value, vectors=False):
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


def _checked(name, array, nonzero_rows=False, positive=False):
    """array, after a ValueError for NaN or infinity, (nonzero_rows) an all-zero 3-vector or (positive) a value ≤ 0."""
    # Numba scans, imported with the kernels that need them
    from .validate import all_finite, has_zero_vector, plainly_valid_vectors

    if nonzero_rows and array.size and plainly_valid_vectors(array):
        return array
    if array.size <= SMALL:  # a camera origin, one sphere: in Python, cheaper than a call into Numba
        finite = all(map(isfinite, array.ravel().tolist()))
    else:
        finite = all_finite(array)
    if not finite:
        raise ValueError(f"{name}: expected finite values, got NaN or infinity")
    if nonzero_rows and array.size and has_zero_vector(array):
        raise ValueError(f"{name}: expected nonzero vectors, got a zero-length direction")
    if positive and np.any(array <= 0):
        raise ValueError(f"{name}: expected radii > 0, got {array[array <= 0].ravel()[0].item()!r}")
    return array


def _float(name, value, vectors=False, nonzero_rows=False, positive=False):
    """``_array`` then ``_checked``: a float array whose values are valid."""
    return _checked(name, _array(name, value, vectors), nonzero_rows, positive)


def _vectors(name, value, nonzero_rows=False):
    """An (..., 3) array of finite vectors."""
    return _float(name, value, vectors=True, nonzero_rows=nonzero_rows)


def _radii(value, name="radii"):
    return _float(name, value, positive=True)


def _directions(value):
    return _vectors("directions", value, nonzero_rows=True)


def _method(method):
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    return method


def _dtype(*arrays):
    """The common float type: float64 if any input is float64, else float32."""
    return "float64" if any(a.dtype.itemsize == 8 for a in arrays) else "float32"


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

    arrays = {"o": _array("origins", origins, vectors=True), "d": _array("directions", directions, vectors=True),
              "c": _array("centers", centers, vectors=True), "r": _array("radii", radii)}
    o, d, c, r = arrays.values()
    method = _method(method)
    try:
        shape = np.broadcast_shapes(o.shape[:-1], d.shape[:-1], c.shape[:-1], r.shape)
    except ValueError:
        raise ValueError(f"origins, directions, centers, radii: shapes {o.shape}, {d.shape}, {c.shape}, {r.shape} "
                         "do not broadcast (vectors (..., 3), radii (...))") from None
    dtype = _dtype(o, d, c, r)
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
    _checked("origins", o), _checked("directions", d, nonzero_rows=True), _checked("centers", c)
    _checked("radii", r, positive=True)


BVH_FROM = 64  # spheres from which a scene builds a bounding-volume hierarchy (fewer: brute force is faster)
GRID_FROM, GRID_PAIRS = 8, 1 << 19  # with fewer spheres, a camera's query takes the grid from this many spheres
# and rays × spheres (fewer: the sweep costs less than the grid's build)


class Scene:
    """Spheres (centers (M, 3), radii (M,)) to intersect rays with, closest hit first; from BVH_FROM spheres
    through a bounding-volume hierarchy built here (bvh.py), or for a camera's query (one origin, rays within about
    80° of their mean; with fewer spheres, from GRID_FROM and GRID_PAIRS rays × spheres) through a grid over its
    directions built for it (direction_grid.py), kept for the next query from that origin whose rays it covers;
    else by brute force. The spheres are read at construction: change them and make a new Scene."""

    def __init__(self, centers, radii):
        centers, radii = _vectors("centers", centers), _radii(radii)
        if centers.ndim != 2 or radii.ndim != 1 or len(centers) != len(radii) or not len(radii):
            raise ValueError("centers, radii: expected shapes (M, 3) and (M,) with M ≥ 1, "
                             f"got {centers.shape} and {radii.shape}")
        self.centers, self.radii = centers, radii
        self.tree, self.camera = None, None
        self.camera_grid = len(radii) >= GRID_FROM  # whether a camera's query may take a direction grid
        if len(radii) >= BVH_FROM:
            from .bvh import Tree

            self.tree = Tree.build(centers, radii)

    def intersect(self, origins, directions, *, need=("t", "index"), t_min=0.0, t_max=inf, method="robust"):
        """The closest hit in [t_min, t_max] per ray; origins (3,) shared by all rays or (N, 3)."""
        from .generate import kernel

        need = (need,) if isinstance(need, str) else tuple(need)
        if not need or any(n not in FIELDS for n in need):
            raise ValueError(f"need: expected a non-empty subset of {', '.join(FIELDS)}, got {need!r}")
        o, d = _vectors("origins", origins), _array("directions", directions, vectors=True)
        if d.ndim != 2:
            raise ValueError(f"directions: expected shape (N, 3), got {d.shape}")
        if o.ndim == 1:
            o = o[None, :]
        if o.ndim != 2 or len(o) not in (1, len(d)):
            raise ValueError(f"origins: expected shape (3,) or ({len(d)}, 3) to match directions, "
                             f"got {np.shape(origins)}")
        if not (isfinite(t_min) and t_max >= t_min and t_max == t_max):
            raise ValueError(f"t_min, t_max: expected finite t_min ≤ t_max, got {t_min!r}, {t_max!r}")
        dtype = _dtype(o, d, self.centers, self.radii)
        o, d, centers, radii = (a if a.dtype == dtype else a.astype(dtype) for a in (o, d, self.centers, self.radii))
        hit_only = set(need) <= {"hit"}
        run = kernel(_method(method), "numba", dtype, ("t_near", "t_far"))
        grid = table = None
        gridded = self.camera_grid and (self.tree is not None or len(d) * len(radii) >= GRID_PAIRS)
        if gridded and len(o) == 1 and method == "robust" and t_min >= 0:
            from .camera import camera_of

            camera = camera_of(self.camera, run, o, d, centers, radii, check=_directions)
            if camera is not None:  # kept for the next query from its origin
                self.camera, grid, table = camera, camera.grid, camera.table
        else:
            _directions(d)
        t, index, hit = run.closest(o, d, centers, radii, float(t_min), float(t_max), hit_only, self.tree, grid,
                                    table)
        if need == ("t", "index"):
            return Hits(None, t, index, None, None)
        fields = {"t": t, "index": index}
        if hit is None and {"hit", "point", "normal"} & set(need):
            from .hit_flags import hit_flags

            hit = hit_flags(index)
        fields["hit"] = hit
        if {"point", "normal"} & set(need):
            with np.errstate(invalid="ignore", over="ignore"):
                point = np.where(hit[:, None], o + np.where(hit, t, 0)[:, None] * d, np.nan)
            fields["point"] = point.astype(dtype)
            if "normal" in need:
                safe = np.maximum(index, 0)
                normal = np.where(hit[:, None], (point - centers[safe]) / radii[safe, None], np.nan)
                fields["normal"] = normal.astype(dtype)
        return Hits(*(fields[name] if name in need else None for name in FIELDS))
