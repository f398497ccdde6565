"""Hand-written baselines for the benchmark: what a user would write, measured beside the generated kernels.

These are deliberately *not* generated from the derivation: they are the yardsticks. Each takes
(origins, directions, centers, radii) as (N, 3), (N, 3), (N, 3), (N,) arrays of one dtype.
"""

from functools import cache, lru_cache

import numpy as np


def numpy_textbook(origins, directions, centers, radii):
    """The textbook quadratic (−b ∓ √(b² − 4ac)) / 2a in NumPy; NaN where the line misses."""
    oc = origins - centers
    a = np.sum(directions * directions, axis=-1)
    b = 2.0 * np.sum(oc * directions, axis=-1)
    c = np.sum(oc * oc, axis=-1) - radii * radii
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        sqrt_discriminant = np.sqrt(b * b - 4.0 * a * c)
        return (-b - sqrt_discriminant) / (2.0 * a), (-b + sqrt_discriminant) / (2.0 * a)


@lru_cache(maxsize=1)
def _lambdified_textbook():
    """sympy.lambdify of the textbook roots with default options (NumPy module, no cse)."""
    import sympy as sp

    o, d, c = (sp.symbols(f"{name}1:4", real=True) for name in "odc")
    r = sp.Symbol("r", positive=True)
    oc = [o[i] - c[i] for i in range(3)]
    a = sum(x**2 for x in d)
    b = 2 * sum(oc[i] * d[i] for i in range(3))
    cc = sum(x**2 for x in oc) - r**2
    roots = [(-b - sp.sqrt(b**2 - 4 * a * cc)) / (2 * a), (-b + sp.sqrt(b**2 - 4 * a * cc)) / (2 * a)]
    return sp.lambdify([*o, *d, *c, r], roots)


def lambdify_textbook(origins, directions, centers, radii):
    """The textbook roots through ``sympy.lambdify`` with default options, as a user would call it."""
    f = _lambdified_textbook()
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        near, far = f(*origins.T, *directions.T, *centers.T, radii)
    return near, far


@cache
def _numba_kernels():
    """The hand-written Numba loops, compiled once per process (Numba caches them on disk)."""
    import math

    from numba import njit

    @njit(cache=True)
    def stable_loop(o, d, c, r, t_near, t_far):
        # Ray Tracing Gems ch. 7: perpendicular-distance discriminant, Press et al. root choice.
        for i in range(o.shape[0]):
            fx, fy, fz = o[i, 0] - c[i, 0], o[i, 1] - c[i, 1], o[i, 2] - c[i, 2]
            dx, dy, dz = d[i, 0], d[i, 1], d[i, 2]
            a = dx * dx + dy * dy + dz * dz
            b = fx * dx + fy * dy + fz * dz
            cc = fx * fx + fy * fy + fz * fz - r[i] * r[i]
            s = b / a
            px, py, pz = fx - s * dx, fy - s * dy, fz - s * dz
            discriminant = a * (r[i] * r[i] - (px * px + py * py + pz * pz))
            if discriminant < 0:
                t_near[i] = math.nan
                t_far[i] = math.nan
                continue
            q = -(b + math.copysign(math.sqrt(discriminant), b))
            if q == 0:
                t_near[i] = t_far[i] = -s
                continue
            t0, t1 = cc / q, q / a
            t_near[i] = min(t0, t1)
            t_far[i] = max(t0, t1)

    @njit(cache=True)
    def closest_hit_loop(o, d, c, r, t_min, t_max, t_out, index_out):
        # Brute force, Ray Tracing in One Weekend style (half_b), every sphere for every ray.
        for i in range(d.shape[0]):
            k = 0 if o.shape[0] == 1 else i  # one origin for all rays, or one per ray
            best, best_index = t_max, -1
            for j in range(c.shape[0]):
                ocx, ocy, ocz = o[k, 0] - c[j, 0], o[k, 1] - c[j, 1], o[k, 2] - c[j, 2]
                a = d[i, 0] * d[i, 0] + d[i, 1] * d[i, 1] + d[i, 2] * d[i, 2]
                half_b = ocx * d[i, 0] + ocy * d[i, 1] + ocz * d[i, 2]
                cc = ocx * ocx + ocy * ocy + ocz * ocz - r[j] * r[j]
                discriminant = half_b * half_b - a * cc
                if discriminant < 0:
                    continue
                sqrt_d = math.sqrt(discriminant)
                root = (-half_b - sqrt_d) / a
                if root < t_min or root > best:
                    root = (-half_b + sqrt_d) / a
                    if root < t_min or root > best:
                        continue
                best, best_index = root, j
            t_out[i] = best if best_index >= 0 else math.inf
            index_out[i] = best_index

    return stable_loop, closest_hit_loop


def numba_stable(origins, directions, centers, radii):
    """A hand-written fused Numba loop of the ``stable`` formula (no temporaries)."""
    stable_loop, _ = _numba_kernels()
    t_near = np.empty(len(radii), dtype=radii.dtype)
    t_far = np.empty_like(t_near)
    stable_loop(origins, directions, centers, radii, t_near, t_far)
    return t_near, t_far


def numba_closest_hit(origins, directions, centers, radii, t_min=0.0, t_max=np.inf):
    """Closest hit of rays from one origin (3,) or one each (N, 3) over all spheres by a hand-written Numba
    brute-force loop."""
    _, closest_hit_loop = _numba_kernels()
    dtype = directions.dtype.type
    t = np.empty(len(directions), dtype=directions.dtype)
    index = np.empty(len(directions), dtype=np.int64)
    closest_hit_loop(np.atleast_2d(origins), directions, centers, radii, dtype(t_min), dtype(t_max), t, index)
    return t, index


@cache
def _stream_kernel():
    """The bare parallel pass of ``stream``, compiled once per process."""
    import numba

    @numba.njit(cache=True, parallel=True)
    def stream_loop(d):
        near, far = np.empty(d.shape[0], d.dtype), np.empty(d.shape[0], d.dtype)
        for i in numba.prange(d.shape[0]):
            s = d[i, 0] + d[i, 1] * d[i, 2]
            near[i], far[i] = s, -s
        return near, far

    return stream_loop


def stream(directions):
    """Reads each direction (N, 3) and writes two floats per ray on Numba's threads, and nothing else: the memory
    traffic of a roots() call with a shared origin and sphere, so its thread scaling is what the memory allows."""
    return _stream_kernel()(directions)
