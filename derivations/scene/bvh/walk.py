"""The closest hit through a bvh Tree (build.py) for rays with an origin each, ray by ray: each ray walks the tree
alone, front to back, its best t shrinking as it hits, within its own [t_min, t_max] (scalars, or one per ray).

A template (kernels/template.py), bound per kernel beside traverse.py's packets (rays from a shared origin), whose
sphere test (sphere_test.py) it shares, so a ray's closest hit is brute force's. At a node the ray's slab tests of
all WIDE boxes are one float32 vector step (slab_lanes.py), widened so that a box is skipped only where the ray
certainly misses it within [t_min, best]; its near plane per axis is known from the sign of its 1/d; a single
entered child is taken next, two are ordered by one compare, more are pushed so the nearest is taken next (a hit-only
ray, whose bound never shrinks while it searches, takes its children in any order and pops every one). A block's
rays are set up side by side first (ray_setup.py: 1/d, widening, bounds, and which huge spheres each may hit, in
loops that vectorise). The huge spheres outside the tree that a ray may hit are tested first, a leaf's spheres one by
one; a hit-only ray stops at its first confirmed
hit, and tests first the sphere its task's last hit-only ray hit (neighbouring shadow rays share occluders; a
large query's rays walk sixteen at a time, hybrid.py). A ray the float32 step does not take is
left to ``closest_bvh_wide``, compiled where a query has one, which walks by float64 slab tests; one whose 1/d
overflows there (a float64 subnormal component) would meet 0 · inf on a box's plane: it tests every sphere instead.
Rays go in blocks of WALK_BLOCK, each of at most WALK_TASKS tasks taking a run of them (``task_blocks``), which
Numba's threads claim until none is left (claim.py); a ray's hit depends on that ray alone (a hit-only ray's index,
some sphere it hits, on its task's rays before it: the same for any thread count)."""

import math

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ...kernels.template import template
from ..claim import claim
from ..float_keys import down32, up32
from ..sphere_test import bound_of, direction
from .build import WIDE
from .leaf_tests import EVERY_SPHERE, HUGE_LIST, descend, descend_any, leaf, pushed
from .ray_setup import (
    CODE,
    DX,
    DY,
    DZ,
    HI,
    IX,
    IY,
    IZ,
    LO,
    LO32,
    MARKED,
    NORM,
    QX,
    QY,
    QZ,
    RANGED,
    SETUP_ROWS,
    SINGLE_ROWS,
    TAKEN,
    WALK_BLOCK,
    WIDEN,
    A,
    huge_marks,
    near_rows,
    set_up_block,
)
from .slab_lanes import ELIGIBLE, entered_lanes
from .slabs import SLACK, inverse, lower, upper

WALK_TASKS = 256  # tasks at most, each taking a run of blocks
WIDE_PENDING = -3  # the index closest_bvh_walk leaves for a ray the float32 step does not take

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


@template(_nrt=False)
def walk_wide(o, i, centers, radii, bounds, child, ref, order, huge, dx, dy, dz, a, norm_d, lo, hi, ranged, hit_only,
              stack, entry):
    """(best, chosen, spare) of ray i through the huge spheres and the tree by float64 slab tests (``entered``): for
    a ray whose float32 origin or 1/d ``entered_lanes`` does not take. A ray whose 1/d overflows tests every sphere."""
    origin = np.float64(o[i, 0]), np.float64(o[i, 1]), np.float64(o[i, 2])
    inverse_d = inverse(dx), inverse(dy), inverse(dz)
    solo = (abs(inverse_d[0]) == np.inf) | (abs(inverse_d[1]) == np.inf) | (abs(inverse_d[2]) == np.inf)
    near = (0 if inverse_d[0] >= 0 else 3, 1 if inverse_d[1] >= 0 else 4, 2 if inverse_d[2] >= 0 else 5)
    stack[0], entry[0] = EVERY_SPHERE if solo else 0, -np.inf
    stack[1], entry[1] = HUGE_LIST, -np.inf
    best, chosen, spare, top, searching = hi, -1, -1, 2, True
    while top > 0 and searching:
        top -= 1
        if entry[top] > best:
            continue
        r = stack[top]
        if r < 0:
            best, chosen, spare, searching = leaf(o, i, centers, radii, order, huge, r, dx, dy, dz, a, norm_d, lo,
                                                  best, chosen, spare, ranged, hit_only)
            continue
        mask = entered(bounds, child, r, near, origin, inverse_d, lo, best)
        base = top
        for s in range(WIDE):  # the slots entered, pushed farthest first: the nearest is taken next
            if (mask >> s) & 1:
                top = pushed(stack, entry, base, top, ref[r, s], down32(entry_of(bounds, r, s, near, origin,
                                                                                 inverse_d)[0]))
    return best, chosen, spare


@template(inline="always")
def task_blocks(task, tasks, blocks):
    """The blocks [first, stop) of task ``task`` of ``tasks``: the task-th of ``tasks`` equal runs of ``blocks``, so
    that each task reads its rays in order, as the caches prefetch."""
    return task * blocks // tasks, (task + 1) * blocks // tasks


@template(inline="always")
def task_count(blocks):
    """The tasks of a query of ``blocks`` blocks: one per block, at most WALK_TASKS."""
    return min(blocks, WALK_TASKS)


@template(inline="always")
def claimed_run(counter, tasks, n, last):
    """The blocks [first, stop) of the next task claimed from ``counter`` (``claim``): its run of the blocks of n
    rays (``task_blocks``), or none once no task of ``tasks`` is left; last[0] −1, as a task starts with no
    occluder."""
    task = claim(counter)
    last[0] = -1
    if task >= tasks:
        return 0, 0
    return task_blocks(task, tasks, (n + WALK_BLOCK - 1) // WALK_BLOCK)


@template(inline="always")
def outside_tree(huge, last, marked, listed):
    """How many spheres outside the tree a ray tests, written to the start of ``listed``: ``last`` where ≥ 0 (its
    task's last hit-only ray's hit), then each huge sphere p that ``huge_marks`` keeps (bit p of ``marked``) or
    does not mark."""
    count = 0
    if last >= 0:
        listed[0], count = last, 1
    for p in range(huge.shape[0]):
        if p >= MARKED or (marked >> p) & 1:
            listed[count], count = huge[p], count + 1
    return count


@template(_nrt=False)
def walk_block(o, centers, radii, hit_only, bounds, order, huge, slots, ref, stack, entry, lanes, rows, single, marks,
               outside, start, end, best_t, index, deferred, last):
    """Rays start .. end − 1, set up by ``block_setup`` in ``rows`` and ``single`` and by ``huge_marks`` in
    ``marks``, each alone through the spheres outside the tree (``outside_tree``'s, in ``outside``) and from the
    root by ``entered_lanes``, its nearest entered child taken next and the others on ``stack`` (Tree.ref's slots)
    with ``entry`` their entry t (float32, rounded down; ``lanes`` the step's; a hit-only ray's in any order, no
    entry kept: ``descend_any``); a ray the step does not take is left WIDE_PENDING. ``last``[0] holds the last
    hit-only ray's hit (or −1), which its neighbours test first. Without Numba's reference counting (its caller holds
    every array)."""
    prefer_512()
    tree = order.shape[0] > 0
    for k in range(end - start):
        i = start + k
        code = np.int64(rows[CODE + k])
        if tree and not code & TAKEN:
            index[i], deferred[i] = WIDE_PENDING, -1  # for closest_bvh_wide
            if not hit_only:
                best_t[i] = W(np.inf)
            continue
        dx, dy, dz, a, lo = rows[DX + k], rows[DY + k], rows[DZ + k], rows[A + k], rows[LO + k]
        norm_d, ranged = rows[NORM + k], (code & RANGED) != 0
        listed = outside[:outside_tree(huge, last[0] if hit_only else -1, marks[k], outside)]
        best, chosen, spare, searching, top = rows[HI + k], -1, -1, tree or listed.shape[0] > 0, 0
        r = HUGE_LIST if listed.shape[0] else 0  # the spheres outside the tree first, if any
        near = near_rows(code)
        inverse_single = single[IX + k], single[IY + k], single[IZ + k]
        offset = single[QX + k], single[QY + k], single[QZ + k]
        widen, lo32, limit = single[WIDEN + k], single[LO32 + k], up32(best)
        while searching:
            if r < 0:
                best, chosen, spare, searching = leaf(o, i, centers, radii, order, listed, r, dx, dy, dz, a,
                                                      norm_d, lo, best, chosen, spare, ranged, hit_only)
                limit = up32(best)
                if r == HUGE_LIST:
                    r = 0
                    searching &= tree
                    continue
            else:
                mask = entered_lanes(bounds, r, near, inverse_single, offset, lo32, limit, widen, lanes)
                mask &= slots[r]
                if mask and hit_only:
                    r, top = descend_any(mask, r, ref, stack, top)
                    continue
                if mask:
                    r, top = descend(mask, r, ref, stack, entry, lanes, top)
                    continue
            searching &= top > 0
            while searching:  # the nearest pushed node the ray may still enter before its best t
                top -= 1
                if hit_only or entry[top] <= best:
                    r = stack[top]
                    break
                searching = top > 0
        index[i], deferred[i] = chosen, spare
        if not hit_only:
            best_t[i] = best if chosen >= 0 else W(np.inf)
        if hit_only and chosen >= 0:  # a shadow ray's occluder: its neighbours test it first
            last[0] = chosen


@template(_nrt=False)
def walk_rays(o, d, centers, radii, t_min, t_max, hit_only, bounds, order, huge, slots, ref, reach, stack, entry,
              lanes, rows, single, marks, outside, counter, tasks, best_t, index, deferred, last):
    """One iteration of ``closest_bvh_walk``'s parallel loop: the runs of blocks of the tasks it claims from
    ``counter`` until none of ``tasks`` is left (``claimed_run``), each block's rays set up side by side
    (``set_up_block``, ``huge_marks``), then walked (``walk_block``); ``last`` as walk_block keeps it, from −1 at
    each task's start. Without Numba's reference counting (its caller holds every array)."""
    n = d.shape[0]
    planes_fit = reach <= ELIGIBLE[2]
    flat_o, flat_d = o.reshape(-1), d.reshape(-1)
    first, stop = claimed_run(counter, tasks, n, last)
    while first < stop:
        for block in range(first, stop):
            start, end = set_up_block(flat_o, flat_d, t_min, t_max, hit_only, planes_fit, block, stop, rows, single)
            huge_marks(rows, centers, radii, huge, end - start, marks)
            walk_block(o, centers, radii, hit_only, bounds, order, huge, slots, ref, stack, entry, lanes, rows,
                       single, marks, outside, start, end, best_t, index, deferred, last)
        first, stop = claimed_run(counter, tasks, n, last)


@template(parallel=True)
def closest_bvh_walk(o, d, centers, radii, t_min, t_max, hit_only, bounds, order, huge, slots, ref, reach, depth):
    """(best_t in W (empty for a hit-only query, which has no use for it), index, deferred) per ray with its own origin
    (o of shape (N, 3)) through the tree (bvh.Tree's arrays), within its [t_min, t_max] (W arrays of shape (N,), or (1,)
    shared by all, ``bound_of``), ray by ray on Numba's threads, each iteration of the parallel loop claiming tasks
    until none is left (``walk_rays``), its buffers a row allocated before the loop (an allocation in its body compiles
    slower; each thread's rows lie apart, as its iterations are consecutive); index WIDE_PENDING for a ray the float32
    step does not take (``closest_bvh_wide``)."""
    n = d.shape[0]
    best_t, index, deferred = np.empty(0 if hit_only else n, W), np.empty(n, np.int64), np.empty(n, np.int64)
    tasks = task_count((n + WALK_BLOCK - 1) // WALK_BLOCK)
    counter = np.zeros(1, np.int64)
    size = depth * (WIDE - 1) + 2
    stack, entry = np.empty((tasks, size), np.int64), np.empty((tasks, size), np.float32)
    lanes, last = np.empty((tasks, WIDE), np.float32), np.empty((tasks, 1), np.int64)
    rows, single = (np.empty((tasks, SETUP_ROWS * WALK_BLOCK), W),
                    np.empty((tasks, SINGLE_ROWS * WALK_BLOCK), np.float32))
    marks, outside = np.empty((tasks, WALK_BLOCK), np.int64), np.empty((tasks, huge.shape[0] + 1), np.int64)
    for task in numba.prange(tasks):
        walk_rays(o, d, centers, radii, t_min, t_max, hit_only, bounds, order, huge, slots, ref, reach, stack[task],
                  entry[task], lanes[task], rows[task], single[task], marks[task], outside[task], counter,
                  tasks, best_t, index, deferred, last[task])
    return best_t, index, deferred


@template(_nrt=False)
def wide_rays(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, ref, order, huge, rays, stack, entry, task,
              tasks, best_t, index, deferred):
    """One parallel task of ``closest_bvh_wide``: ray rays[k] for every tasks-th k from ``task``, by ``walk_wide``,
    its answer at k. Without Numba's reference counting (its caller holds every array)."""
    for k in range(task, rays.shape[0], tasks):
        i = rays[k]
        dx, dy, dz, a = direction(d, i)
        lo, hi = bound_of(t_min, i), bound_of(t_max, i)
        ranged = lo == 0 and hi == np.inf
        norm_d = math.sqrt(a) if hit_only and ranged else W(0.0)  # what surely_hit reads
        best, chosen, spare = walk_wide(o, i, centers, radii, bounds, child, ref, order, huge, dx, dy, dz, a, norm_d,
                                        lo, hi, ranged, hit_only, stack, entry)
        index[k], deferred[k] = chosen, spare
        if not hit_only:
            best_t[k] = best if chosen >= 0 else W(np.inf)


@template(parallel=True)
def closest_bvh_wide(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, ref, order, huge, depth, rays):
    """``closest_bvh_walk``'s (best_t, index, deferred) for the rays it left WIDE_PENDING (indices ``rays``), by
    float64 slab tests: a kernel of its own, compiled the first time a query has such a ray."""
    m = rays.shape[0]
    best_t, index, deferred = np.empty(0 if hit_only else m, W), np.empty(m, np.int64), np.empty(m, np.int64)
    tasks = min(m, WALK_TASKS)
    size = depth * (WIDE - 1) + 2
    stack, entry = np.empty((tasks, size), np.int64), np.empty((tasks, size), np.float32)
    for task in numba.prange(tasks):
        wide_rays(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, ref, order, huge, rays, stack[task],
                  entry[task], np.int64(task), tasks, best_t, index, deferred)
    return best_t, index, deferred
