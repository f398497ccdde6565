"""Hit-only rays walked through a bvh Tree PACK at a time where they are coherent (shadow rays from neighbouring hits
toward one light): the packet takes a node's WIDE boxes in one float32 step for all its rays (slab_lanes.py's
``entered_interval``), so it reads each node once where the rays alone would read it once each.

Templates (kernels/template.py), bound per kernel with walk.py: ``closest_bvh_coherent`` is a kernel of its own, so
that a query that has no use for packets never compiles them (route.coherent says which do); each task walks the
rays its packets leave alone, by walk.py's ``walk_rays``. Each task hands ``walk_packets`` its blocks of rays, which
walks each PACK consecutive rays together only where each ray is one the float32 step takes, their 1/d agree in sign
per axis and their float32 origins lie within COHERENT of the root's largest side per axis, and leaves them all
otherwise; a packet past STEPS node steps leaves its open rays. The interval step sets the bit of every slot some
ray's own step would set, so each ray meets every leaf it would meet alone; at a leaf, every open ray's rejection
test runs side by side (the same arithmetic as ``sphere_for_ray``'s), and ``sphere_for_ray`` then takes the rays it
keeps. A ray stops at its first confirmed hit; the packet, once every ray has. So each ray's answer is one its own
walk could give (a sphere it hits, or none where brute force finds none), and the same for any thread count."""

import math

import numba
import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ...kernels.template import template
from ..float_keys import down32, key, key32, up32, value, value32
from ..sphere_test import bound_of, direction, quantities_from
from .build import WIDE
from .leaf_tests import HUGE_LIST, descend_any, rejection, sphere_for_ray
from .ray_setup import SETUP_ROWS, SINGLE_ROWS
from .slab_lanes import ELIGIBLE, entered_interval, lane_widening, takes_lanes
from .walk import ALONE, WALK_BLOCK, WALK_TASKS, walk_rays

PACK = 8  # hit-only rays a packet walks together
COHERENT = 2.0**-4  # a packet's origins span at most this fraction of the root box's largest side per axis
STEPS = 2 * PACK  # node steps a packet may take before its open rays walk alone instead
PACKET_ROWS = 10, 3  # rows per ray of a packet's W and int64 scratch (``walk_packets``)

# Bound per kernel (template.bind): the generated module's types.
W = None


@template(inline="always")
def packet_spread(bounds, slots):
    """COHERENT times the largest side of the root's box (its slots' boxes together): how far apart a packet's
    origins may be per axis."""
    side = 0.0
    for axis in range(3):
        low, high = np.inf, -np.inf
        for s in range(bounds.shape[2]):
            if (slots[0] >> s) & 1:
                low, high = min(low, np.float64(bounds[0, axis, s])), max(high, np.float64(bounds[0, axis + 3, s]))
        side = max(side, high - low)
    return COHERENT * side


@template()
def packet_rays(wide):
    """From the packet's rays as ``walk_packets`` lays them out in ``wide``: (bit k set where ray k is one the float32
    step takes, then per axis the least and largest float32 1/d, o·(1/d) and origin, the largest widening, the
    least lo and the largest t_max), by one pass over the rays that stores nothing, its extremes taken on float_keys'
    integer keys, so that it vectorises."""
    fine, most, least = 0, np.int32(0x7FFFFFFF), np.int32(-0x80000000)
    ix0, iy0, iz0, qx0, qy0, qz0, sx0, sy0, sz0 = most, most, most, most, most, most, most, most, most
    ix1, iy1, iz1, qx1, qy1, qz1, sx1, sy1, sz1 = least, least, least, least, least, least, least, least, least
    widest, lo, hi = np.int32(0), key(np.inf), key(-np.inf)
    for k in range(PACK):
        origin = np.float64(wide[7, k]), np.float64(wide[8, k]), np.float64(wide[9, k])
        single = np.float32(origin[0]), np.float32(origin[1]), np.float32(origin[2])
        inverse = (np.float32(1.0) / np.float32(wide[0, k]), np.float32(1.0) / np.float32(wide[1, k]),
                   np.float32(1.0) / np.float32(wide[2, k]))
        offset = single[0] * inverse[0], single[1] * inverse[1], single[2] * inverse[2]
        fine |= (1 << k) if (wide[4, k] >= 0) & takes_lanes(single, inverse) else 0
        x, y, z = key32(inverse[0]), key32(inverse[1]), key32(inverse[2])
        ix0, iy0, iz0, ix1, iy1, iz1 = min(ix0, x), min(iy0, y), min(iz0, z), max(ix1, x), max(iy1, y), max(iz1, z)
        x, y, z = key32(offset[0]), key32(offset[1]), key32(offset[2])
        qx0, qy0, qz0, qx1, qy1, qz1 = min(qx0, x), min(qy0, y), min(qz0, z), max(qx1, x), max(qy1, y), max(qz1, z)
        x, y, z = key32(single[0]), key32(single[1]), key32(single[2])
        sx0, sy0, sz0, sx1, sy1, sz1 = min(sx0, x), min(sy0, y), min(sz0, z), max(sx1, x), max(sy1, y), max(sz1, z)
        widest = max(widest, key32(lane_widening(origin, single, inverse, offset)))
        lo, hi = min(lo, key(np.float64(wide[4, k]))), max(hi, key(np.float64(wide[5, k])))
    return (fine, (value32(ix0), value32(iy0), value32(iz0)), (value32(ix1), value32(iy1), value32(iz1)),
            (value32(qx0), value32(qy0), value32(qz0)), (value32(qx1), value32(qy1), value32(qz1)),
            (value32(sx0), value32(sy0), value32(sz0)), (value32(sx1), value32(sy1), value32(sz1)), value32(widest),
            value(lo), value(hi))


@template(inline="always")
def packet_leaf(o, g, centers, radii, listed, r, wide, ints, live):
    """The spheres of leaf r (Tree.ref's ~(first << 3 | count) of ``listed``, or all of it for HUGE_LIST) for the
    packet's rays g + k with bit k of ``live`` set: each sphere's rejection test for every ray side by side, then
    ``sphere_for_ray`` for the rays it keeps, a ray's bit cleared once it stops searching. Returns the bits left."""
    q = ~r
    first = q >> 3 if q & 7 else 0
    last = first + (q & 7) if q & 7 else listed.shape[0]
    for p in range(first, last):
        j = listed[p]
        keep = 0
        for k in range(PACK):  # branch-free, storing nothing, from rows of one array: the rays' tests vectorise
            fx, fy, fz, C_j, K_j, _, _ = quantities_from(wide[7, k], wide[8, k], wide[9, k], centers, radii, j)
            open_ = ((live >> k) & 1) != 0
            kept_k = rejection(fx, fy, fz, C_j, K_j, wide[0, k], wide[1, k], wide[2, k], wide[3, k], open_, wide[4, k],
                               wide[6, k])[3]
            keep |= (1 << k) if kept_k else 0
        while keep:
            k = trailing_zeros(keep)
            keep &= keep - 1
            ranged = ints[2, k] != 0
            norm_d = math.sqrt(wide[3, k]) if ranged else W(0.0)  # what surely_hit reads
            best, chosen, spare, searching = sphere_for_ray(
                o, g + k, centers, radii, j, wide[0, k], wide[1, k], wide[2, k], wide[3, k], norm_d, wide[4, k],
                wide[6, k], ints[0, k], ints[1, k], ranged, True)
            wide[6, k], ints[0, k], ints[1, k] = best, chosen, spare
            live &= ~(1 << k) if not searching else ~0
        if not live:
            break
    return live


@template(_nrt=False)
def walk_packets(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots, ref, spread, stack, lanes,
                 first, start, end, wide, ints, best_t, index, deferred):
    """Hit-only rays start .. end − 1 (at most 64), PACK at a time, each PACK walked together where they are coherent
    (the module's rule): their (best_t, index, deferred), from the huge spheres (``first``'s, as walk_rays keeps it)
    through the tree by ``entered_interval``, one entered child taken next and the others on ``stack`` in any order
    (a hit-only walk's bound never shrinks); ``first``[0] then the last ray's hit. Returns bit i − start set for each
    ray i it leaves to walk alone: every ray of a packet whose rays are not coherent, the rays still open past STEPS
    node steps, and the last rays short of PACK. wide and ints: (PACKET_ROWS[k], PACK) scratch per ray in W and
    int64. Without Numba's reference counting (its caller holds every array)."""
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
        for k in range(PACK):  # the rays as rows
            i = g + k
            dx, dy, dz, a = direction(d, i)
            lo, hi = bound_of(t_min, i), bound_of(t_max, i)
            wide[0, k], wide[1, k], wide[2, k], wide[3, k] = dx, dy, dz, a
            wide[4, k], wide[5, k], wide[6, k] = lo, hi, hi
            wide[7, k], wide[8, k], wide[9, k] = W(o[i, 0]), W(o[i, 1]), W(o[i, 2])
            ints[0, k], ints[1, k], ints[2, k] = -1, -1, 1 if lo == 0 and hi == np.inf else 0
        fine, low_i, high_i, low_q, high_q, low_s, high_s, widen, lo, hi = packet_rays(wide)
        ready = fine == every
        for axis in range(3):  # origins near enough, 1/d of one sign
            ready &= (high_s[axis] - low_s[axis] <= spread) & ((low_i[axis] >= 0) | (high_i[axis] < 0))
        if not ready:
            alone |= every << (g - start)
            continue
        near = (0 if low_i[0] >= 0 else 3, 1 if low_i[1] >= 0 else 4, 2 if low_i[2] >= 0 else 5)
        lo32, limit, live = down32(lo), up32(hi), every
        listed = first if first[0] >= 0 else huge  # outside the tree, then the root
        r, top, searching, steps = HUGE_LIST, 0, True, 0
        while searching:
            if r < 0:
                live = packet_leaf(o, g, centers, radii, order if r != HUGE_LIST else listed, r, wide, ints, live)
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
        alone |= (live if steps > STEPS else 0) << (g - start)
    return alone


@template(_nrt=False)
def coherent_rays(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots, ref, reach, spread, stack, entry,
                  lanes, first, wide, ints, setup, task, tasks, best_t, index, deferred):
    """One parallel task of ``closest_bvh_coherent``: every tasks-th block of rays from block ``task`` through
    ``walk_packets``, index ALONE for each ray it leaves, then those alone by ``walk_rays``. ``first`` as walk_rays
    keeps it. Without Numba's reference counting (its caller holds every array)."""
    n = d.shape[0]
    first[0] = -1
    for p in range(huge.shape[0]):
        first[p + 1] = huge[p]
    for block in range(task, (n + WALK_BLOCK - 1) // WALK_BLOCK, tasks):
        start, end = block * WALK_BLOCK, min(n, block * WALK_BLOCK + WALK_BLOCK)
        alone = -1 if spread <= 0 else walk_packets(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots,
                                                    ref, spread, stack, lanes, first, start, end, wide, ints,
                                                    best_t, index, deferred)
        for i in range(start, end):
            if (alone >> (i - start)) & 1:
                index[i] = ALONE
    yes = n >= 0  # True, typed as closest_bvh_walk's flags are (a literal True would compile walk_rays again)
    walk_rays(o, d, centers, radii, t_min, t_max, yes, bounds, order, huge, slots, ref, reach, stack, entry, lanes,
              setup[0], setup[1], setup[2], setup[3], task, tasks, yes, best_t, index, deferred, first)


@template(parallel=True)
def closest_bvh_coherent(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots, ref, reach, depth):
    """``closest_bvh_walk``'s (best_t in W, index, deferred) for a hit-only query, its coherent rays walked as
    packets (``walk_packets``) and the others alone, in each task: packets are tried where the tree's planes are
    within the float32 step's range and it has a node."""
    n = d.shape[0]
    best_t, index, deferred = np.empty(n, W), np.empty(n, np.int64), np.empty(n, np.int64)
    spread = packet_spread(bounds, slots) if reach <= ELIGIBLE[2] and order.shape[0] else 0.0
    tasks = min((n + WALK_BLOCK - 1) // WALK_BLOCK, WALK_TASKS)
    size = depth * (WIDE - 1) + 2
    stack, entry = np.empty((tasks, size), np.int64), np.empty((tasks, size), np.float32)
    lanes, first = np.empty((tasks, WIDE), np.float32), np.empty((tasks, huge.shape[0] + 1), np.int64)
    wide, ints = np.empty((tasks, PACKET_ROWS[0], PACK), W), np.empty((tasks, PACKET_ROWS[1], PACK), np.int64)
    rows, single = (np.empty((tasks, SETUP_ROWS * WALK_BLOCK), W),
                    np.empty((tasks, SINGLE_ROWS * WALK_BLOCK), np.float32))
    marks, outside = np.empty((tasks, WALK_BLOCK), np.int64), np.empty((tasks, huge.shape[0] + 1), np.int64)
    for task in numba.prange(tasks):
        coherent_rays(o, d, centers, radii, t_min, t_max, bounds, order, huge, slots, ref, reach, spread,
                      stack[task], entry[task], lanes[task], first[task], wide[task], ints[task],
                      (rows[task], single[task], marks[task], outside[task]), np.int64(task), tasks, best_t, index,
                      deferred)
    return best_t, index, deferred
