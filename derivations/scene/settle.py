"""What a closest-hit loop left to robust's later tiers: its deferred pairs, and the rays it left UNSETTLED.

Templates (kernels/template.py), bound per kernel beside the loops (sphere_test.py). A route's loop runs robust's
first program alone; where that cannot settle a pair's roots, the loop defers the ray's first such sphere and goes
on, or, at a second, leaves the ray UNSETTLED. ``settle_pairs`` takes each deferred sphere's roots by the later
tiers and keeps it where ``better`` accepts it over the loop's hit (best t in W, exact), ``settle_rays`` redoes an
unsettled ray by brute force: the one rule over the same roots, so the hits are brute force's. Both are compiled
on their first call, by the first query that needs them, and never inside a route's loop; both run on one thread,
since a query leaves them few (tens in 10⁵ rays: tens of µs) and a parallel loop would double their compile."""

import math

import numpy as np

from ..kernels.simd import prefer_512
from ..kernels.template import template
from .sphere_test import (
    COLUMNS,
    F1,
    F2,
    F3,
    C,
    E,
    K,
    better,
    bound_of,
    direction,
    extent,
    flagged_roots,
    full_inputs,
    margin_of,
    own_quantities,
    rejected,
    roots_own,
    roots_shared,
    sphere_table,
    surely_hit,
)

# Bound per kernel (template.bind): the generated module's types and constants.
W = ROBUST = None


@template()
def settle_pairs(o, d, centers, radii, rays, spheres, t_min, t_max, hit_only, best_t, index):
    """Ray rays[q]'s deferred sphere spheres[q] (o shared or one per ray; t_min, t_max W arrays, ``bound_of``): its
    roots by ``flagged_roots``, its root that counts taken over the loop's (best_t, index) where ``better`` accepts
    it, in place (a hit-only query's index alone, and only for a ray without a hit)."""
    for q in range(rays.shape[0]):
        i, j = np.int64(rays[q]), np.int64(spheres[q])
        lo, hi = bound_of(t_min, i), bound_of(t_max, i)
        chosen = index[i]
        if hit_only and chosen >= 0:
            continue
        dx, dy, dz, a = direction(d, i)
        near, far = flagged_roots(full_inputs(o, 0 if o.shape[0] == 1 else i, dx, dy, dz, centers, j, radii))
        t = near if near >= lo else far
        if better(t, j, lo, best_t[i] if chosen >= 0 else hi, chosen):
            index[i] = j
            if not hit_only:
                best_t[i] = t


@template()
def settle_rays(o, d, centers, radii, t_min, t_max, hit_only):
    """(best_t, index) of the rays d (o shared or one per ray; t_min, t_max W arrays, ``bound_of``) ray by ray, as
    ``closest_ray_by_ray`` takes them, a pair robust's first program leaves unsettled through its later tiers
    (``flagged_roots``)."""
    prefer_512()
    n, m, shared = d.shape[0], centers.shape[0], o.shape[0] == 1
    best_t, index = np.full(n, np.inf, W), np.empty(n, np.int64)
    if shared:
        F = sphere_table(o, centers, radii)
    else:
        F = np.empty((0, COLUMNS), W)
    for i in range(n):
        k = 0 if shared else i
        dx, dy, dz, a = direction(d, i)
        lo, hi = bound_of(t_min, i), bound_of(t_max, i)
        ranged = lo == 0 and hi == np.inf
        best, chosen = hi, -1
        norm_d = math.sqrt(a) if hit_only else W(0.0)
        for j in range(m):
            if shared:
                fx, fy, fz, C_j, K_j, E_j = F[j, F1], F[j, F2], F[j, F3], F[j, C], F[j, K], F[j, E]
                C_margin = W(0.0) if ROBUST else K_j
            else:
                fx, fy, fz, C_j, K_j, S_j, C_margin = own_quantities(o, k, centers, radii, j)
                E_j = extent(S_j)
            h = dx * fx + dy * fy + dz * fz
            disc = h * h - a * C_j
            margin = margin_of(a, K_j)
            if rejected(h, disc, a, margin, best, lo):
                continue
            if surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, norm_d, E_j, a, lo, best):
                chosen = j
                break
            if shared:
                near, far, settled = roots_shared(o, dx, dy, dz, centers, radii, F, j, j, lo)
            else:
                near, far, settled = roots_own(o, k, dx, dy, dz, centers, radii, j)
            if ROBUST:
                if not settled:
                    near, far = flagged_roots(full_inputs(o, k, dx, dy, dz, centers, j, radii))
            t = near if near >= lo else far
            if better(t, j, lo, best, chosen):
                best, chosen = t, j
                if hit_only:
                    break
        index[i] = chosen
        if chosen >= 0 and not hit_only:
            best_t[i] = best
    return best_t, index
