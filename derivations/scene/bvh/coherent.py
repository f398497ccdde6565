"""Hit-only rays walked through a bvh Tree PACK at a time where they are coherent (shadow rays from neighbouring hits
toward one light): the packet takes a node's WIDE boxes in one float32 step for all its rays (slab_lanes.py's
``entered_interval``), so it reads each node once where the rays alone would read it once each.

Templates (kernels/template.py), bound per kernel with walk.py: ``closest_bvh_coherent`` is a kernel of its own, so that
a query that has no use for packets never compiles them (route.coherent says which do). Each task sets up its blocks of
rays side by side (ray_setup.py), hands each to ``walk_packets``, which reads those rows and walks each PACK consecutive
rays together only where each ray is one the float32 step takes, their 1/d agree in sign per axis and their float32
origins lie within COHERENT of the root's largest side per axis, and leaves them all otherwise; a packet past STEPS node
steps leaves its open rays. The interval step sets the bit of every slot some ray's own step would set, so each ray
meets every leaf it would meet alone; at a leaf, every open ray's rejection test runs side by side (the same arithmetic
as ``sphere_for_ray``'s), and ``sphere_for_ray`` then takes the rays it keeps; the rays a block's packets leave walk
alone from the same rows (walk.py's ``walk_block``). A ray stops at its first confirmed hit; the packet, once every ray
has. So each ray's answer is one its own walk could give (a sphere it hits, or none where brute force finds none), and
the same for any thread count."""

import numba
import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ...kernels.template import template
from ..float_keys import down32, key, key32, up32, value, value32
from ..sphere_test import quantities_from
from .build import WIDE
from .leaf_tests import HUGE_LIST, descend_any, rejection, sphere_for_ray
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
    NORM,
    OX,
    OY,
    OZ,
    QX,
    QY,
    QZ,
    RANGED,
    SETUP_ROWS,
    SINGLE_ROWS,
    TAKEN,
    WIDEN,
    A,
    block_setup,
)
from .slab_lanes import ELIGIBLE, entered_interval
from .walk import ALONE, WALK_BLOCK, WALK_TASKS, walk_block

PACK = 8  # hit-only rays a packet walks together
COHERENT = 2.0**-4  # a packet's origins span at most this fraction of the root box's largest side per axis
STEPS = 2 * PACK  # node steps a packet may take before its open rays walk alone instead

# Bound per kernel (template.bind): the generated module's types.
W = None


@template(inline="always")
def packet_spread(bounds, slots, share):
    """``share`` times the largest side of the root's box (its slots' boxes together): how far apart a packet's
    origins may be per axis."""
    side = 0.0
    for axis in range(3):
        low, high = np.inf, -np.inf
        for s in range(bounds.shape[2]):
            if (slots[0] >> s) & 1:
                low, high = min(low, np.float64(bounds[0, axis, s])), max(high, np.float64(bounds[0, axis + 3, s]))
        side = max(side, high - low)
    return share * side


@template()
def packet_rays(rows, single):
    """From the setup rows of a packet's PACK rays (``block_setup``'s, as views from its first ray's): (bit k set
    where ray k is one the float32 step takes, then per axis the least and largest float32 1/d, o·(1/d) and origin,
    the largest widening, the least lo and the largest t_max), by one pass over the rays that stores nothing, its
    extremes taken on float_keys' integer keys, so that it vectorises."""
    fine, most, least = 0, np.int32(0x7FFFFFFF), np.int32(-0x80000000)
    ix0, iy0, iz0, qx0, qy0, qz0, sx0, sy0, sz0 = most, most, most, most, most, most, most, most, most
    ix1, iy1, iz1, qx1, qy1, qz1, sx1, sy1, sz1 = least, least, least, least, least, least, least, least, least
    widest, lo, hi = np.int32(0), key(np.inf), key(-np.inf)
    for k in range(PACK):
        fine |= (1 << k) if np.int64(rows[CODE + k]) & TAKEN else 0
        x, y, z = key32(single[IX + k]), key32(single[IY + k]), key32(single[IZ + k])
        ix0, iy0, iz0, ix1, iy1, iz1 = min(ix0, x), min(iy0, y), min(iz0, z), max(ix1, x), max(iy1, y), max(iz1, z)
        x, y, z = key32(single[QX + k]), key32(single[QY + k]), key32(single[QZ + k])
        qx0, qy0, qz0, qx1, qy1, qz1 = min(qx0, x), min(qy0, y), min(qz0, z), max(qx1, x), max(qy1, y), max(qz1, z)
        x, y, z = key32(np.float32(rows[OX + k])), key32(np.float32(rows[OY + k])), key32(np.float32(rows[OZ + k]))
        sx0, sy0, sz0, sx1, sy1, sz1 = min(sx0, x), min(sy0, y), min(sz0, z), max(sx1, x), max(sy1, y), max(sz1, z)
        widest = max(widest, key32(single[WIDEN + k]))
        lo, hi = min(lo, key(np.float64(rows[LO + k]))), max(hi, key(np.float64(rows[HI + k])))
    return (fine, (value32(ix0), value32(iy0), value32(iz0)), (value32(ix1), value32(iy1), value32(iz1)),
            (value32(qx0), value32(qy0), value32(qz0)), (value32(qx1), value32(qy1), value32(qz1)),
            (value32(sx0), value32(sy0), value32(sz0)), (value32(sx1), value32(sy1), value32(sz1)), value32(widest),
            value(lo), value(hi))


@template(inline="always")
def packet_leaf(o, g, centers, radii, listed, r, rows, best, ints, live):
    """The spheres of leaf r (Tree.ref's ~(first << 3 | count) of ``listed``, or all of it for HUGE_LIST) for the
    packet's rays g + k (``rows``: their setup rows, a view from ray g's) with bit k of ``live`` set: each sphere's
    rejection test for every ray side by side, then ``sphere_for_ray`` for the rays it keeps, a ray's bit cleared
    once it stops searching. ``best`` and ``ints`` (chosen, spare) per ray. Returns the bits left."""
    q = ~r
    first = q >> 3 if q & 7 else 0
    last = first + (q & 7) if q & 7 else listed.shape[0]
    for p in range(first, last):
        j = listed[p]
        keep = 0
        for k in range(PACK):  # branch-free, storing nothing, from rows: the rays' tests vectorise
            fx, fy, fz, C_j, K_j, _, _ = quantities_from(rows[OX + k], rows[OY + k], rows[OZ + k], centers, radii, j)
            open_ = ((live >> k) & 1) != 0
            kept_k = rejection(fx, fy, fz, C_j, K_j, rows[DX + k], rows[DY + k], rows[DZ + k], rows[A + k], open_,
                               rows[LO + k], best[k])[3]
            keep |= (1 << k) if kept_k else 0
        while keep:
            k = trailing_zeros(keep)
            keep &= keep - 1
            ranged = (np.int64(rows[CODE + k]) & RANGED) != 0
            best[k], ints[0, k], ints[1, k], searching = sphere_for_ray(
                o, g + k, centers, radii, j, rows[DX + k], rows[DY + k], rows[DZ + k], rows[A + k], rows[NORM + k],
                rows[LO + k], best[k], ints[0, k], ints[1, k], ranged, True)
            live &= ~(1 << k) if not searching else ~0
        if not live:
            break
    return live


@template(_nrt=False)
def walk_packets(o, d, centers, radii, bounds, order, huge, slots, ref, spread, stack, lanes, first, start, end, rows,
                 single, best, ints, best_t, index, deferred):
    """Hit-only rays start .. end − 1 (at most WALK_BLOCK, set up by ``block_setup`` in ``rows`` and ``single``),
    PACK at a time, each PACK walked together where they are coherent (the module's rule): their (best_t, index,
    deferred), from the huge spheres (``first``'s: the last ray's hit, then the huge ones) through the tree by
    ``entered_interval``, one entered child taken next and the others on ``stack`` in any order (a hit-only walk's
    bound never shrinks); ``first``[0] then the last ray's hit. Returns bit i − start set for each ray i it leaves
    to walk alone: every ray of a packet whose rays are not coherent, the rays still open past STEPS node steps,
    and the last rays short of PACK. best (PACK,) in W and ints (2, PACK): scratch per ray. Without Numba's
    reference counting (its caller holds every array)."""
    every, alone = (1 << PACK) - 1, 0
    for g in range(start, end, PACK):
        last = g + PACK - 1
        ready = last < end
        for axis in range(3 if ready else 0):  # the first and last rays alone can show the packet is not coherent
            ready &= abs(np.float64(o[last, axis]) - np.float64(o[g, axis])) <= spread
            ready &= (d[g, axis] < 0) == (d[last, axis] < 0)
        if not ready:
            alone |= every << (g - start)
            continue
        b = g - start
        lane_rows, lane_single = rows[b:], single[b:]  # the packet's setup rows, from its first ray
        fine, low_i, high_i, low_q, high_q, low_s, high_s, widen, lo, hi = packet_rays(lane_rows, lane_single)
        ready = fine == every
        for axis in range(3):  # origins near enough, 1/d of one sign
            ready &= (high_s[axis] - low_s[axis] <= spread) & ((low_i[axis] >= 0) | (high_i[axis] < 0))
        if not ready:
            alone |= every << b
            continue
        for k in range(PACK):
            best[k], ints[0, k], ints[1, k] = lane_rows[HI + k], -1, -1
        near = (0 if low_i[0] >= 0 else 3, 1 if low_i[1] >= 0 else 4, 2 if low_i[2] >= 0 else 5)
        lo32, limit, live = down32(lo), up32(hi), every
        listed = first if first[0] >= 0 else huge  # outside the tree, then the root
        r, top, searching, steps = HUGE_LIST, 0, True, 0
        while searching:
            if r < 0:
                live = packet_leaf(o, g, centers, radii, order if r != HUGE_LIST else listed, r, lane_rows, best,
                                   ints, live)
                if not live:
                    break
                if r == HUGE_LIST:
                    r = 0
                    continue
            else:
                steps += 1
                if steps > STEPS:
                    break
                mask = entered_interval(bounds, r, near, low_i, high_i, low_q, high_q, lo32, limit, widen, lanes)
                mask &= slots[r]
                if mask:
                    r, top = descend_any(mask, r, ref, stack, top)
                    continue
            searching = top > 0
            if searching:  # a pushed node: the packet's bound never shrinks, so every one stays open
                top -= 1
                r = stack[top]
        for k in range(PACK):
            best_t[g + k], index[g + k], deferred[g + k] = W(np.inf), ints[0, k], ints[1, k]
            if ints[0, k] >= 0:  # the packet's occluder: the next rays test it first
                first[0] = ints[0, k]
        alone |= (live if steps > STEPS else 0) << b
    return alone


@template(_nrt=False)
def coherent_rays(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots, ref, reach, spread, stack, entry,
                  lanes, first, best, ints, setup, task, tasks, best_t, index, deferred):
    """One parallel task of ``closest_bvh_coherent``: every tasks-th block of rays from block ``task``, set up side
    by side (``block_setup`` into ``setup``'s rows, single, marks; outside: walk_block's), through ``walk_packets``,
    then the rays it leaves, index ALONE, alone by ``walk_block``. ``first`` as walk_packets keeps it. Without
    Numba's reference counting (its caller holds every array)."""
    n = d.shape[0]
    rows, single, marks, outside = setup
    planes_fit = reach <= ELIGIBLE[2]
    flat_o, flat_d = o.reshape(-1), d.reshape(-1)
    yes = n >= 0  # True, typed as closest_bvh_walk's flags are (a literal True would compile walk_block again)
    first[0] = -1
    for p in range(huge.shape[0]):
        first[p + 1] = huge[p]
    for block in range(task, (n + WALK_BLOCK - 1) // WALK_BLOCK, tasks):
        start, end = block * WALK_BLOCK, min(n, block * WALK_BLOCK + WALK_BLOCK)
        block_setup(flat_o, flat_d, t_min, t_max, yes, centers, radii, huge, planes_fit, start, end, rows, single,
                    marks)
        alone = -1 if spread <= 0 else walk_packets(o, d, centers, radii, bounds, order, huge, slots, ref, spread,
                                                    stack, lanes, first, start, end, rows, single, best, ints,
                                                    best_t, index, deferred)
        if alone:
            for i in range(start, end):
                if (alone >> (i - start)) & 1:
                    index[i] = ALONE
            walk_block(o, centers, radii, yes, bounds, order, huge, slots, ref, stack, entry, lanes, rows, single,
                       marks, outside, start, end, yes, best_t, index, deferred, first)


@template(parallel=True)
def closest_bvh_coherent(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots, ref, reach, depth):
    """``closest_bvh_walk``'s (best_t in W, index, deferred) for a hit-only query, its coherent rays walked as
    packets (``walk_packets``) and the others alone, in each task: packets are tried where the tree's planes are
    within the float32 step's range and it has a node."""
    n = d.shape[0]
    best_t, index, deferred = np.empty(n, W), np.empty(n, np.int64), np.empty(n, np.int64)
    spread = packet_spread(bounds, slots, COHERENT) if reach <= ELIGIBLE[2] and order.shape[0] else 0.0
    tasks = min((n + WALK_BLOCK - 1) // WALK_BLOCK, WALK_TASKS)
    size = depth * (WIDE - 1) + 2
    stack, entry = np.empty((tasks, size), np.int64), np.empty((tasks, size), np.float32)
    lanes, first = np.empty((tasks, WIDE), np.float32), np.empty((tasks, huge.shape[0] + 1), np.int64)
    best, ints = np.empty((tasks, PACK), W), np.empty((tasks, 2, PACK), np.int64)
    rows, single = (np.empty((tasks, SETUP_ROWS * WALK_BLOCK), W),
                    np.empty((tasks, SINGLE_ROWS * WALK_BLOCK), np.float32))
    marks, outside = np.empty((tasks, WALK_BLOCK), np.int64), np.empty((tasks, huge.shape[0] + 1), np.int64)
    for task in numba.prange(tasks):
        coherent_rays(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots, ref, reach, spread,
                      stack[task], entry[task], lanes[task], first[task], best[task], ints[task],
                      (rows[task], single[task], marks[task], outside[task]), np.int64(task), tasks, best_t, index,
                      deferred)
    return best_t, index, deferred
