"""The closest hit through a bvh.Tree: front to back, t_max shrinking as hits are found, leaves tested as brute force.

A template (template.py), bound per kernel beside closest_hit.py's loops, whose sphere test it shares: the same
rejection tests, roots and programs, so a ray's closest hit is the brute force's (ties between spheres at the
same t go to the lower index, as brute force gives them). The huge spheres outside the tree are tested first.
Rays are traced in blocks of TRACE, the blocks dealt to TASKS parallel tasks in turn (a thread's share of an
image is spread over all of it, so sky and ground even out); each ray's answer depends on that ray alone.
"""

import math

import numba
import numpy as np

from .closest_hit import (
    COLUMNS,
    F1,
    F2,
    F3,
    C,
    E,
    K,
    direction,
    margin_of,
    own_quantities,
    rejected,
    results,
    roots_own,
    roots_shared,
    sphere_table,
    surely_hit,
)
from .template import template

TRACE = 64  # rays per block
TASKS = 256  # parallel tasks, each taking every TASKS-th block
SLACK = 2.0**-40  # relative widening of a box's [enter, leave]: the slab test's rounding stays inside it
PARALLEL = 1e300  # the inverse of a zero direction component: finite, so 0 · it is 0, never NaN

# Bound per kernel (template.bind): the generated module's types and constants.
W = ROBUST = None


@template(inline="always")
def lower(x, y):
    """min(x, y) as one select (no NaN handling: none arises)."""
    return x if x < y else y


@template(inline="always")
def upper(x, y):
    """max(x, y) as one select."""
    return x if x > y else y


@template(inline="always")
def box_entry(box, node, at, ox, oy, oz, ix, iy, iz):
    """[enter, leave] of the ray (o, 1/d) on the box box[node, at:at + 6] (lo xyz, hi xyz), computed in float64
    and widened by SLACK; enter > leave: the ray misses it."""
    t1, t2 = (np.float64(box[node, at]) - ox) * ix, (np.float64(box[node, at + 3]) - ox) * ix
    enter, leave = lower(t1, t2), upper(t1, t2)
    t1, t2 = (np.float64(box[node, at + 1]) - oy) * iy, (np.float64(box[node, at + 4]) - oy) * iy
    enter, leave = upper(enter, lower(t1, t2)), lower(leave, upper(t1, t2))
    t1, t2 = (np.float64(box[node, at + 2]) - oz) * iz, (np.float64(box[node, at + 5]) - oz) * iz
    enter, leave = upper(enter, lower(t1, t2)), lower(leave, upper(t1, t2))
    return enter - abs(enter) * SLACK, leave + abs(leave) * SLACK


@template(inline="always")
def consider(o, k, shared, F, dx, dy, dz, a, norm_d, centers, radii, j, best, chosen, lo, hit_only, ranged):
    """Sphere j for the ray (o[k], d): (best, chosen, done) after it; done when a hit-only query may stop."""
    if shared:
        fx, fy, fz, C_j, K_j, E_j = F[j, F1], F[j, F2], F[j, F3], F[j, C], F[j, K], F[j, E]
        C_margin = W(0.0) if ROBUST else K_j
    else:
        fx, fy, fz, C_j, K_j, E_j, C_margin = own_quantities(o, k, centers, radii, j)
    h = dx * fx + dy * fy + dz * fz
    disc = h * h - a * C_j
    margin = margin_of(a, K_j)
    if rejected(h, disc, a, margin, best, lo):
        return best, chosen, False
    if surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, norm_d, E_j):
        return best, j, True
    if shared:
        near, far = roots_shared(o, dx, dy, dz, centers, radii, F, j, lo)
    else:
        near, far = roots_own(o, k, dx, dy, dz, centers, radii, j)
    t = near if near >= lo else far
    if t >= lo and t <= best and (chosen < 0 or t < best or j < chosen):
        return t, j, hit_only
    return best, chosen, False


@template(inline="always")
def inverse(x):
    """1/x in float64, PARALLEL for x = 0."""
    x = np.float64(x)
    return 1.0 / x if x != 0 else PARALLEL


@template()
def trace_task(o, d, centers, radii, F, shared, lo, hi, ranged, hit_only, box, pair, right, first, count, order, huge,
               depth, task, tasks, best_t, index):
    """One parallel task of ``closest_bvh``: every tasks-th block of rays from block ``task``."""
    n = d.shape[0]
    blocks = (n + TRACE - 1) // TRACE
    stack, entry = np.empty(depth + 1, np.int64), np.empty(depth + 1, np.float64)
    for block in range(task, blocks, tasks):
        for i in range(block * TRACE, min(block * TRACE + TRACE, n)):
            k = 0 if shared else i
            dx, dy, dz, a = direction(d, i)
            norm_d = math.sqrt(a) if hit_only else W(0.0)
            best, chosen, done = hi, -1, False
            for q in range(huge.shape[0]):
                best, chosen, done = consider(o, k, shared, F, dx, dy, dz, a, norm_d, centers, radii, huge[q],
                                              best, chosen, lo, hit_only, ranged)
                if done:
                    break
            ox, oy, oz = np.float64(o[k, 0]), np.float64(o[k, 1]), np.float64(o[k, 2])
            ix, iy, iz = inverse(dx), inverse(dy), inverse(dz)
            node, top = -1, 0
            if not done and order.shape[0]:
                enter, leave = box_entry(box, 0, 0, ox, oy, oz, ix, iy, iz)
                if enter <= leave and enter <= best and leave >= lo:
                    node = 0
            while node >= 0:
                if right[node] < 0:  # a leaf: its spheres, as brute force tests them
                    for p in range(first[node], first[node] + count[node]):
                        best, chosen, done = consider(o, k, shared, F, dx, dy, dz, a, norm_d, centers, radii,
                                                      order[p], best, chosen, lo, hit_only, ranged)
                        if done:
                            break
                    if done:
                        break
                    node = -1
                else:  # the nearer child next, the farther one on the stack
                    near_child, far_child = node + 1, right[node]
                    e1, l1 = box_entry(pair, node, 0, ox, oy, oz, ix, iy, iz)
                    e2, l2 = box_entry(pair, node, 6, ox, oy, oz, ix, iy, iz)
                    open1 = e1 <= l1 and e1 <= best and l1 >= lo
                    open2 = e2 <= l2 and e2 <= best and l2 >= lo
                    if open1 and open2 and e2 < e1:
                        near_child, far_child, e1, e2 = far_child, near_child, e2, e1
                    if open1 and open2:
                        stack[top], entry[top] = far_child, e2
                        top += 1
                        node = near_child
                    elif open1 or open2:
                        node = near_child if open1 else far_child
                    else:
                        node = -1
                while node < 0 and top > 0:  # the nearest waiting node still before the best t
                    top -= 1
                    if entry[top] <= best:
                        node = stack[top]
            index[i] = chosen
            if chosen >= 0 and not hit_only:
                best_t[i] = best


@template(parallel=True)
def closest_bvh(o, d, centers, radii, t_min, t_max, hit_only, box, pair, right, first, count, order, huge, depth):
    """(best_t, index) per ray through the tree (bvh.Tree's arrays), the huge spheres first; blocks of rays dealt to
    TASKS tasks on Numba's threads."""
    n = d.shape[0]
    shared = o.shape[0] == 1
    best_t, index, _, lo, hi, ranged = results(n, t_min, t_max)
    if shared:
        F = sphere_table(o, centers, radii)
    else:
        F = np.empty((0, COLUMNS), W)
    tasks = min((n + TRACE - 1) // TRACE, TASKS)
    for task in numba.prange(tasks):
        trace_task(o, d, centers, radii, F, shared, lo, hi, ranged, hit_only, box, pair, right, first, count, order,
                   huge, depth, task, tasks, best_t, index)
    return best_t, index
