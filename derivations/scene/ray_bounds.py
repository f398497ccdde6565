"""Per-ray bounds t_min, t_max (a scalar or one per ray) of a closest-hit query, answered by scalar queries exactly.

A per-ray t_max is exact by filtering: the closest root in [t_min, max t_max] is the closest in [t_min, t_max_i]
when it is ≤ t_max_i, else there is none. A per-ray t_min is exact by rounds: a query from lo = the least t_min of
the rays still open gives each its closest root ≥ lo, the answer wherever that root is ≥ its own t_min; the rest
go on from the least t_min among them, which is larger, so every round settles at least the rays of its lo. Both
filters compare in the query's working type, t unrounded and the bounds rounded to it as the loops round theirs, so
each ray gets what a scalar query with its own bounds gives (a float32 t rounded past its ray's bound is kept, and a
round never repeats). For the routes whose loops take scalar bounds: route.bounds_in_loop says which read them per
ray.
"""

from math import inf

import numpy as np


def ray_bound(name, value, rays):
    """(value as a float (a scalar) or a float64 (rays,) array, its least, its largest); a ValueError naming
    ``name`` for another shape or NaN."""
    array = None if isinstance(value, (int, float)) or not np.ndim(value) else np.asarray(value, dtype=np.float64)
    if array is None:
        scalar = float(value)
        if scalar != scalar:
            raise ValueError(f"{name}: expected a number, got NaN")
        return scalar, scalar, scalar
    if array.shape != (rays,):
        raise ValueError(f"{name}: expected a scalar or shape ({rays},) to match directions, got {array.shape}")
    if not rays:
        return array, inf, -inf
    low, high = array.min(), array.max()  # NaN where any is NaN: min and max propagate it
    if low != low or high != high:
        raise ValueError(f"{name}: expected numbers, got NaN at ray {int(np.flatnonzero(np.isnan(array))[0])}")
    return (float(low) if low == high else array), float(low), float(high)


def checked_bounds(t_min, t_max, rays):
    """(t_min, t_max), each a float or an (N,) array: t_min finite, t_min ≤ t_max per ray, else a ValueError (a
    scalar against the other's extremes, no pass of its own)."""
    (t_min, least_min, most_min), (t_max, least_max, _) = ray_bound("t_min", t_min, rays), ray_bound("t_max", t_max,
                                                                                                     rays)
    finite = -inf < least_min and most_min < inf
    ordered = most_min <= least_max if isinstance(t_min, float) or isinstance(t_max, float) else bool(
        np.all(np.less_equal(t_min, t_max)))
    if not (finite and ordered):
        raise ValueError(f"t_min, t_max: expected finite t_min ≤ t_max, got {t_min!r}, {t_max!r}")
    return t_min, t_max


def per_ray(query, origins, directions, t_min, t_max, working):
    """(t in the ``working`` type, index) of the closest hit within each ray's [t_min_i, t_max_i], as a scalar query
    with that ray's bounds gives it; ``query(origins, directions, lo, hi)`` answers scalar bounds with (t, index), t
    in the working type, whose loops take the bounds rounded to it: the filters compare there, origins (1, 3) or
    one row per ray."""
    n = len(directions)
    lo_i, hi_i = (np.broadcast_to(np.asarray(bound, working), n) for bound in (t_min, t_max))
    hi = float(np.max(np.broadcast_to(t_max, n))) if n else 0.0
    t, index = np.full(n, np.inf, working), np.full(n, -1, np.int64)
    open_ = np.arange(n)
    while len(open_):
        lo = float(np.min(np.broadcast_to(t_min, n)[open_]))
        rows = origins if len(origins) == 1 else origins[open_]
        t_round, index_round = query(rows, directions[open_], lo, hi)
        short = (index_round >= 0) & (t_round < lo_i[open_])
        done = open_[~short]
        t[done], index[done] = t_round[~short], index_round[~short]
        open_ = open_[short]
    beyond = t > hi_i
    t[beyond], index[beyond] = np.inf, -1
    return t, index
