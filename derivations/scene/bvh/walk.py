"""The closest hit through a bvh Tree (build.py) for rays with an origin each and a t_min per ray (route.walks), ray
by ray: each ray walks the tree alone, front to back, its best t shrinking as it hits, within its own [t_min, t_max].

A template (kernels/template.py), bound per kernel beside traverse.py's packets (which take a scalar t_min), whose
sphere test (sphere_test.py) it shares, so a ray's closest hit is brute force's. At a node the ray's slab test of
all WIDE boxes runs in one loop across SIMD lanes, in float64 from its own origin, each [enter, leave] widened by
SLACK past the test's roundings (a box is skipped only where the ray certainly misses it within [t_min, best]); its
near plane per axis is known from the sign of its 1/d, and the boxes it enters are pushed so the nearest is taken
next. The huge spheres outside the tree are tested first, a leaf's spheres one by one; a hit-only ray stops at its
first confirmed hit. A ray whose 1/d overflows (a float64 subnormal component) would meet 0 · inf on a box's plane:
it tests every sphere instead. Rays go in blocks of WALK_BLOCK dealt to WALK_TASKS parallel tasks in turn; each
ray's answer depends on that ray alone."""

import math

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ...kernels.template import template
from ..sphere_test import (
    UNSETTLED,
    better,
    bound_of,
    direction,
    margin_of,
    own_quantities,
    rejected,
    roots_own,
    surely_hit,
    unsettled,
)
from .build import WIDE
from .slabs import SLACK, inverse, lower, push, upper

WALK_BLOCK = 64  # rays per block: neighbours in a batch (a bounce from each pixel) share the nodes they read
WALK_TASKS = 256  # parallel tasks, each taking every WALK_TASKS-th block

# Bound per kernel (template.bind): the generated module's types.
W = None


@template(inline="always")
def plane_t(bounds, node, row, s, origin, inverse_d):
    """The t at which the ray meets plane ``row`` (0-2 low x y z, 3-5 high) of slot s's box of ``node``."""
    return (np.float64(bounds[node, row, s]) - origin) * inverse_d


@template(inline="always")
def entry_of(bounds, node, s, near, origin, inverse_d):
    """The ray's [enter, leave] of slot s's box of ``node``, widened by SLACK: near = the box's rows (0 or 3, 1 or
    4, 2 or 5) of the planes it enters by, from the signs of its inverse_d (1/d, float64), so no min per axis."""
    nx, ny, nz = near
    ox, oy, oz = origin
    ix, iy, iz = inverse_d
    enter = upper(upper(plane_t(bounds, node, nx, s, ox, ix), plane_t(bounds, node, ny, s, oy, iy)),
                  plane_t(bounds, node, nz, s, oz, iz))
    leave = lower(lower(plane_t(bounds, node, 3 - nx, s, ox, ix), plane_t(bounds, node, 5 - ny, s, oy, iy)),
                  plane_t(bounds, node, 7 - nz, s, oz, iz))
    return enter - abs(enter) * SLACK, leave + abs(leave) * SLACK


@template(inline="always")
def entered(bounds, child, node, near, origin, inverse_d, lo, best):
    """Bit s set for each slot s of ``node`` whose box the ray may enter within [lo, best] (``entry_of``; an empty
    slot never): branch-free and storing nothing, so the WIDE slots vectorise."""
    mask = 0
    for s in range(WIDE):
        enter, leave = entry_of(bounds, node, s, near, origin, inverse_d)
        inside = (child[node, s] >= 0) & (enter <= leave) & (enter <= best) & (leave >= lo)
        mask |= (1 << s) if inside else 0
    return mask


@template(inline="always")
def sphere_for_ray(o, i, centers, radii, j, dx, dy, dz, a, norm_d, lo, best, chosen, spare, ranged, hit_only):
    """Sphere j for ray i (its origin o[i]) with (best, chosen, spare) so far: the rejection tests, the roots, the
    deferral of a first unsettled sphere, ``better``. Returns the new (best, chosen, spare) and whether the ray
    still searches (not once UNSETTLED or, hit-only, hit)."""
    fx, fy, fz, C_j, K_j, E_j, C_margin = own_quantities(o, i, centers, radii, j)
    h = dx * fx + dy * fy + dz * fz
    disc = h * h - a * C_j
    margin = margin_of(a, K_j)
    if rejected(h, disc, a, margin, best, lo):
        return best, chosen, spare, True
    if hit_only and ranged and surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, norm_d, E_j):
        return best, j, spare, False
    near, far, settled = roots_own(o, i, dx, dy, dz, centers, radii, j)
    if not settled:
        chosen, spare = unsettled(chosen, spare, j)
        return best, chosen, spare, chosen != UNSETTLED
    t = near if near >= lo else far
    if better(t, j, lo, best, chosen):
        return t, j, spare, not hit_only
    return best, chosen, spare, True


@template(_nrt=False)
def walk_rays(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, count, order, huge, nodes, entry, task,
               tasks, best_t, index, deferred):
    """One parallel task of ``closest_bvh_walk``: every tasks-th block of rays from block ``task``, each ray alone
    on the node stack ``nodes`` (node or first sphere, spheres: > 0 of ``order``, < 0 of ``huge``, 0 an inner
    node) with ``entry`` its entry t. Without Numba's reference counting (its caller holds every array)."""
    prefer_512()
    n = d.shape[0]
    stack, held = nodes[0], nodes[1]
    for block in range(task, (n + WALK_BLOCK - 1) // WALK_BLOCK, tasks):
        for i in range(block * WALK_BLOCK, min(n, block * WALK_BLOCK + WALK_BLOCK)):
            dx, dy, dz, a = direction(d, i)
            lo, hi = bound_of(t_min, i), bound_of(t_max, i)
            ranged = lo == 0 and hi == np.inf
            norm_d = math.sqrt(a) if hit_only and ranged else W(0.0)  # what surely_hit reads
            best, chosen, spare, searching = hi, -1, -1, True
            origin = np.float64(o[i, 0]), np.float64(o[i, 1]), np.float64(o[i, 2])
            inverse_d = inverse(dx), inverse(dy), inverse(dz)
            near = (0 if inverse_d[0] >= 0 else 3, 1 if inverse_d[1] >= 0 else 4, 2 if inverse_d[2] >= 0 else 5)
            solo = (abs(inverse_d[0]) == np.inf) | (abs(inverse_d[1]) == np.inf) | (abs(inverse_d[2]) == np.inf)
            top = 0
            if order.shape[0]:  # the root, or (solo) every sphere of the tree as one leaf
                stack[0], held[0], entry[0], top = 0, order.shape[0] if solo else 0, -np.inf, 1
            if huge.shape[0]:  # taken first
                stack[top], held[top], entry[top] = 0, -huge.shape[0], -np.inf
                top += 1
            while top > 0 and searching:
                top -= 1
                if entry[top] > best:
                    continue
                node, spheres = stack[top], held[top]
                if spheres:
                    listed = order if spheres > 0 else huge
                    for p in range(node, node + abs(spheres)):
                        best, chosen, spare, searching = sphere_for_ray(o, i, centers, radii, listed[p], dx, dy, dz,
                                                                        a, norm_d, lo, best, chosen, spare, ranged,
                                                                        hit_only)
                        if not searching:
                            break
                    continue
                mask = entered(bounds, child, node, near, origin, inverse_d, lo, best)
                base = top
                for s in range(WIDE):  # the slots entered, pushed farthest first: the nearest is taken next
                    if not (mask >> s) & 1:
                        continue
                    t = entry_of(bounds, node, s, near, origin, inverse_d)[0]
                    top = push(stack, held, entry, base, top, child[node, s], count[node, s], t)
            index[i], deferred[i] = chosen, spare
            best_t[i] = best if chosen >= 0 and not hit_only else W(np.inf)


@template(parallel=True)
def closest_bvh_walk(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, count, order, huge, depth):
    """(best_t in W, index, deferred) per ray with its own origin (o of shape (N, 3)) through the tree (bvh.Tree's
    arrays), within its [t_min, t_max] (W arrays of shape (N,), or (1,) shared by all, ``bound_of``), ray by ray
    on Numba's threads."""
    n = d.shape[0]
    best_t, index, deferred = np.empty(n, W), np.empty(n, np.int64), np.empty(n, np.int64)
    tasks = min((n + WALK_BLOCK - 1) // WALK_BLOCK, WALK_TASKS)
    size = depth * (WIDE - 1) + 2
    for task in numba.prange(tasks):
        walk_rays(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, count, order, huge,
                  np.empty((2, size), np.int64), np.empty(size, np.float64), np.int64(task), tasks, best_t, index,
                  deferred)
    return best_t, index, deferred
