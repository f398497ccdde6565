"""Rays with origins of their own walked through a bvh Tree LANES at a time, one ray per SIMD lane: the packet reads
each node once for all its rays where alone each ray would read it.

Templates (kernels/template.py), bound per kernel with walk.py: ``closest_bvh_hybrid`` is a kernel of its own, so that a
query that has no use for packets never compiles it (route.coherent says which do). Each task sets up its blocks of rays
side by side (ray_setup.py) and takes each LANES consecutive rays of a block together, wherever their origins lie: rays
that part on the way down cost the packet a lane each, where alone each would cost its own walk (bounces and shadow rays
from neighbouring hits share most of their nodes; a closest-hit query most of whose packets' origins lie apart walks
alone, closest.py, and a hit-only one is sorted by origin, ray_order.py). A packet's rays go through the huge spheres
each (and, hit-only, the sphere its task's last shadow ray hit), then from the root together: at a node each ray's slab
test of the WIDE boxes is its own (packet_lanes.py's ``node_lanes``), so a ray enters exactly the boxes it would enter
alone; the child some ray enters first is taken next and the others are pushed with each ray's entry, and a ray takes a
pushed node only while its entry there is within its best t (hit-only, whose bounds never shrink: the first child
entered is taken, the others pushed with the bits of the rays that enter them, and a ray takes a pushed node while it
still searches). At a leaf every sphere's rejection test (hit-only, where it keeps some ray, and the sure test) runs for
all the packet's rays side by side, then where it keeps SIDE_BY_SIDE rays or more robust's first program too, else each
kept ray's alone, and each kept ray's ``verdict`` (as ``sphere_for_ray`` gives it); a hit-only ray stops at its first
sure or confirmed hit. A ray's hit is thus the one ``better`` picks among the spheres it meets, brute force's, whatever
the order the packet takes the nodes in (a hit-only ray's, some sphere it hits, on its task's rays before it), and the
same for any thread count."""

import numba
import numpy as np
from numba.cpython.unsafe.numbers import leading_zeros, trailing_zeros

from ...kernels.simd import prefer_512
from ...kernels.template import template
from ..float_keys import up32
from ..sphere_test import extent, lane_roots, quantities_from, roots_own, surely_hit
from .build import WIDE
from .leaf_tests import HUGE_LIST, rejection, verdict
from .packet_lanes import LANES, copy_lanes, lane_count, lanes_within, least_entry, node_lanes
from .ray_setup import (
    CODE,
    DX,
    DY,
    DZ,
    HI,
    LO,
    NORM,
    OX,
    OY,
    OZ,
    SETUP_ROWS,
    SINGLE_ROWS,
    TAKEN,
    WALK_BLOCK,
    A,
    set_up_block,
)
from .slab_lanes import ELIGIBLE
from .walk import WIDE_PENDING, claimed_run, task_count

OCCLUDER = ~(2 << 3)  # the leaf ref (of no count) of a hit-only packet's last occluder, ``last``
SIDE_BY_SIDE = 12  # rays a sphere's rejection test keeps from which the packet takes their roots side by side:
# packet_roots runs every lane in turn (robust's program does not vectorise), which pays only where nearly all need it

# Bound per kernel (template.bind): the generated module's types.
W = None


@template(inline="always")
def record_best(k, t, searching, hit_only, best, limit):
    """best[k] = t and limit[k] (t rounded up, −inf once the ray stops searching) after a sphere, for a closest-hit
    packet; a hit-only ray's bound never changes while it searches, and once it stops its bit is off wherever limit
    is read, so nothing is stored: a vector load of best or limit just after a lane's store would wait for it."""
    if not hit_only:
        best[k], limit[k] = t, (up32(t) if searching else np.float32(-np.inf))


@template(inline="always")
def lane_hit(j, k, settled, near, far, lo, hit_only, best, ints, limit):
    """``sphere_for_ray``'s answer on sphere j for the packet's ray k, which its rejection test keeps and
    ``surely_hit`` does not (``lanes_spheres``), from robust's first program's settled and roots: best[k], ints[:, k]
    (chosen, spare) and limit[k] by ``record_best``; whether the ray still searches."""
    t, ints[0, k], ints[1, k], searching = verdict(j, settled, near, far, lo, best[k], ints[0, k], ints[1, k],
                                                  hit_only)
    record_best(k, t, searching, hit_only, best, limit)
    return searching


@template(inline="always")
def packet_start(rows, count, tree, best, ints, limit):
    """The packet of the first min(count, LANES) rays of ``rows`` (a view from the first's): best[k], ints[:, k]
    (chosen, spare) and limit[k] (its best t rounded up, −inf for a ray that is not walking) before any sphere,
    branch-free; a ray the float32 step does not take (or past ``count``) is left WIDE_PENDING. Returns the bits of
    the rays that walk."""
    live = 0
    for k in range(LANES):
        there = k < count
        code = np.int64(rows[CODE + k] if there else W(0.0))
        walks = there & ((not tree) | ((code & TAKEN) != 0))
        best[k], ints[0, k], ints[1, k] = rows[HI + k], -1 if walks else WIDE_PENDING, -1
        limit[k] = up32(rows[HI + k]) if walks else np.float32(-np.inf)
        live |= (1 << k) if walks else 0
    return live


@template(inline="always")
def packet_end(g, count, hit_only, best, ints, best_t, index, deferred, last):
    """The answers of the packet's first ``count`` rays g + k (at most LANES): (best_t, index, deferred) as
    ``walk_block`` writes them, last[0] the last one's hit of a hit-only packet that has one."""
    hits = 0
    for k in range(min(LANES, count)):  # unsigned: no wraparound, so the stores vectorise, not scatter
        i, chosen = np.uint64(g + k), ints[0, k]
        index[i], deferred[i] = chosen, ints[1, k]
        if not hit_only:
            best_t[i] = best[k] if chosen >= 0 else W(np.inf)
        hits |= (1 << k) if chosen >= 0 else 0
    if hit_only and hits:
        last[0] = ints[0, 63 - leading_zeros(hits)]


@template(_nrt=False)
def packet_roots(rows, centers, radii, j, roots):
    """roots[:, k] (t_near, t_far) of sphere j for each of the packet's rays k (``rows``: their setup rows, a view
    from the first's) by ``lane_roots``, side by side; returns the bits of the rays whose roots are settled. A
    function of its own, not inlined: it compiles once, and its call is one per sphere that many rays keep."""
    settled = 0
    for k in range(LANES):
        roots[0, k], roots[1, k], settled_k = lane_roots(rows[OX + k], rows[OY + k], rows[OZ + k], rows[DX + k],
                                                         rows[DY + k], rows[DZ + k], centers, radii, j)
        settled |= (1 << k) if settled_k else 0
    return settled


@template(inline="always")
def lane_rejection(centers, radii, j, rows, k, open_, best):
    """Sphere j's ``quantities_from`` the packet's ray k (``rows``) and its ``rejection`` test: (C, the margin on
    C's sign, S, h, Δ, Δ's margin, kept)."""
    fx, fy, fz, C_j, K_j, S_j, C_margin = quantities_from(rows[OX + k], rows[OY + k], rows[OZ + k], centers, radii, j)
    h, disc, margin, kept_k = rejection(fx, fy, fz, C_j, K_j, rows[DX + k], rows[DY + k], rows[DZ + k], rows[A + k],
                                        open_, rows[LO + k], best[k])
    return C_j, C_margin, S_j, h, disc, margin, kept_k


@template(inline="always")
def kept_lanes(centers, radii, j, rows, active, hit_only, best):
    """The bits of the packet's rays (``rows``, bit k of ``active`` set) whose rejection test keeps sphere j, and
    (hit-only, where it keeps some) of those ``surely_hit`` finds hit: every ray side by side, branch-free, storing
    nothing; the sure test a second pass, as most spheres a shadow packet meets keep none of its rays. hit_only a
    constant at each call, so that a closest-hit packet's loop has no sure test."""
    keep, sure = 0, 0
    for k in range(LANES):
        kept_k = lane_rejection(centers, radii, j, rows, k, ((active >> k) & 1) != 0, best)[6]
        keep |= (1 << k) if kept_k else 0
    if hit_only and keep:
        for k in range(LANES):
            C_j, C_margin, S_j, h, disc, margin, kept_k = lane_rejection(centers, radii, j, rows, k,
                                                                         ((keep >> k) & 1) != 0, best)
            ranged = (rows[LO + k] == 0) & (rows[HI + k] == np.inf)
            sure |= (1 << k) if kept_k & surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h,
                                                    rows[NORM + k], extent(S_j), rows[A + k], rows[LO + k],
                                                    best[k]) else 0
    return keep, sure


@template(inline="always")
def lanes_spheres(o, g, centers, radii, listed, first, end, rows, active, hit_only, best, ints, limit, roots):
    """Spheres listed[first:end] for the packet's rays g + k (``rows``: their setup rows, a view from ray g's) with bit
    k of ``active`` set: each sphere's rejection test and (hit-only) ``surely_hit`` for every ray side by side,
    branch-free (``kept_lanes``), the rays surely hit stopped there; where the test keeps SIDE_BY_SIDE others or more,
    robust's first program for every ray side by side too (``roots``: (2, LANES) scratch in W), else for each kept ray
    alone (``roots_own``: its rejection and sure tests are the packet's), and ``lane_hit`` for each kept ray; best, ints
    (chosen, spare) and limit per ray as ``walk_packets`` keeps them. Returns the bits of the rays still searching."""
    for p in range(first, end):
        j = listed[p]
        keep, sure = (kept_lanes(centers, radii, j, rows, active, True, best) if hit_only else
                      kept_lanes(centers, radii, j, rows, active, False, best))
        keep &= ~sure
        if sure:  # hit-only rays that certainly hit it stop here, no root taken
            active &= ~sure
            while sure:
                k = trailing_zeros(sure)
                sure &= sure - 1
                ints[0, k] = j
        if not keep:
            continue
        if lane_count(keep) < SIDE_BY_SIDE:  # a few rays: each ray's own roots and verdict
            while keep:
                k = trailing_zeros(keep)
                keep &= keep - 1
                near, far, settled = roots_own(o, g + k, rows[DX + k], rows[DY + k], rows[DZ + k], centers, radii, j)
                if not lane_hit(j, k, settled, near, far, rows[LO + k], hit_only, best, ints, limit):
                    active &= ~(1 << k)
            continue
        settled = packet_roots(rows, centers, radii, j, roots)
        while keep:
            k = trailing_zeros(keep)
            keep &= keep - 1
            if not lane_hit(j, k, (settled >> k) & 1, roots[0, k], roots[1, k], rows[LO + k], hit_only, best, ints,
                            limit):
                active &= ~(1 << k)
    return active


@template(inline="always")
def farthest_slot(rest, nearest):
    """The slot of ``rest``'s bits whose nearest entry is the largest."""
    far, far_t = -1, np.float32(-np.inf)
    while rest:
        s = trailing_zeros(rest)
        rest &= rest - 1
        if nearest[s] >= far_t:
            far, far_t = s, nearest[s]
    return far


@template(inline="always")
def nearest_slot(entered, entries, nearest):
    """The slot of ``entered``'s bits (two or more) whose nearest entry (``least_entry`` of entries, kept in
    nearest[s] for each) is the least."""
    rest, near = entered, -1
    while rest:
        s = trailing_zeros(rest)
        rest &= rest - 1
        nearest[s] = least_entry(entries, s)
        near = s if near < 0 or nearest[s] < nearest[near] else near
    return near


@template(inline="always")
def walk_packets(o, centers, radii, hit_only, bounds, order, huge, slots, ref, rows, single, last, start, end, best_t,
                 index, deferred, packet):
    """Rays start .. end − 1 of a block (set up by ``block_setup`` in rows, single), LANES at a time (the module's
    walk): their (best_t, index, deferred). ``packet`` as ``walk_hybrid`` holds it."""
    nodes, rays, entries, limit, best, ints, masks, nearest, scratch, roots = packet
    tree = order.shape[0] > 0
    count = end - start
    for b in range(0, count, LANES):
        active = packet_start(rows[b:], count - b, tree, best, ints, limit)
        live = active
        r, top = HUGE_LIST, 0  # the spheres outside the tree first, then (hit-only) the last occluder, the root
        while active:
            if r < 0:  # a leaf (Tree.ref's ~(first << 3 | count) of order), the huge spheres or the last occluder
                q = ~r
                listed = huge if r == HUGE_LIST else (last if r == OCCLUDER else order)
                first = q >> 3 if q & 7 else 0
                searching = lanes_spheres(o, start + b, centers, radii, listed, first,
                                          first + (q & 7) if q & 7 else listed.shape[0], rows[b:], active, hit_only,
                                          best, ints, limit, roots)
                live, active = live & (searching | ~active), searching
                if r == HUGE_LIST or r == OCCLUDER:  # one lanes_spheres inlined for all three
                    r = OCCLUDER if r == HUGE_LIST and hit_only and last[0] >= 0 else 0
                    active = active if tree else 0
                    continue
                active = 0
            else:
                entered = node_lanes(bounds, r, single, b, limit, active, slots[r], masks, scratch) & slots[r]
                if hit_only and entered:  # no bound shrinks: the first slot taken, the others pushed with their rays
                    near = trailing_zeros(entered)
                    rest = entered & (entered - 1)
                    while rest:
                        s = trailing_zeros(rest)
                        rest &= rest - 1
                        nodes[top], rays[top] = ref[r, s], masks[s]
                        top += 1
                    r, active = ref[r, near], masks[near]
                    continue
                if entered & (entered - 1):  # two or more: the nearest taken next, the others pushed farthest first
                    near = nearest_slot(entered, scratch, nearest)
                    rest = entered & ~(1 << near)
                    while rest:
                        far = farthest_slot(rest, nearest)
                        rest &= ~(1 << far)
                        nodes[top] = ref[r, far]
                        copy_lanes(scratch, far, entries, top)
                        top += 1
                    r, active = ref[r, near], masks[near]
                    continue
                if entered:
                    near = trailing_zeros(entered)
                    r, active = ref[r, near], masks[near]
                    continue
                active = 0
            while top > 0 and not active:  # the nearest pushed node some ray may still enter (hit-only: the top)
                top -= 1
                active = rays[top] & live if hit_only else lanes_within(entries, top, limit)
                r = nodes[top]
        packet_end(start + b, count - b, hit_only, best, ints, best_t, index, deferred, last)


@template(_nrt=False)
def walk_hybrid(o, d, centers, radii, t_min, t_max, hit_only, bounds, order, huge, slots, ref, reach, setup, packet,
                counter, tasks, best_t, index, deferred):
    """One iteration of ``closest_bvh_hybrid``'s parallel loop: the runs of blocks of the tasks it claims from
    ``counter`` until none of ``tasks`` is left (``claimed_run``), each block set up side by side (``set_up_block`` into
    ``setup``'s rows and single) and walked by ``walk_packets`` (setup's last: the task's last hit-only ray's hit, from
    −1 at each task's start). ``packet``: (node stack, its rays (size,) and (size, LANES) entries, limit (LANES,), best
    (LANES,) in W, ints (2, LANES), masks (WIDE,), nearest (WIDE,), scratch (WIDE, LANES), roots (2, LANES) in W).
    Without Numba's reference counting (its caller holds every array)."""
    prefer_512()
    n = d.shape[0]
    rows, single, last = setup
    planes_fit = reach <= ELIGIBLE[2]
    flat_o, flat_d = o.reshape(-1), d.reshape(-1)
    first, stop = claimed_run(counter, tasks, n, last)
    while first < stop:
        for block in range(first, stop):
            start, end = set_up_block(flat_o, flat_d, t_min, t_max, hit_only, planes_fit, block, stop, rows, single)
            walk_packets(o, centers, radii, hit_only, bounds, order, huge, slots, ref, rows, single, last, start, end,
                         best_t, index, deferred, packet)
        first, stop = claimed_run(counter, tasks, n, last)


@template(parallel=True)
def closest_bvh_hybrid(o, d, centers, radii, t_min, t_max, hit_only, bounds, order, huge, slots, ref, reach, depth):
    """``closest_bvh_walk``'s (best_t in W, index, deferred), LANES rays at a time (``walk_hybrid``), each iteration of
    the parallel loop claiming tasks until none is left, its buffers a row allocated before the loop."""
    n = d.shape[0]
    best_t, index, deferred = np.empty(0 if hit_only else n, W), np.empty(n, np.int64), np.empty(n, np.int64)
    tasks = task_count((n + WALK_BLOCK - 1) // WALK_BLOCK)
    counter = np.zeros(1, np.int64)
    size = depth * (WIDE - 1) + 2
    rows, single = (np.empty((tasks, SETUP_ROWS * WALK_BLOCK), W),
                    np.empty((tasks, SINGLE_ROWS * WALK_BLOCK), np.float32))
    last = np.empty((tasks, 1), np.int64)
    nodes, rays = np.empty((tasks, size), np.int64), np.empty((tasks, size), np.int64)
    entries = np.empty((tasks, size, LANES), np.float32)
    limit, best = np.empty((tasks, LANES), np.float32), np.empty((tasks, LANES), W)
    ints = np.empty((tasks, 2, LANES), np.int64)
    masks, nearest, scratch = (np.empty((tasks, WIDE), np.int64), np.empty((tasks, WIDE), np.float32),
                               np.empty((tasks, WIDE, LANES), np.float32))
    roots = np.empty((tasks, 2, LANES), W)
    for task in numba.prange(tasks):
        walk_hybrid(o, d, centers, radii, t_min, t_max, hit_only, bounds, order, huge, slots, ref, reach,
                    (rows[task], single[task], last[task]),
                    (nodes[task], rays[task], entries[task], limit[task], best[task], ints[task], masks[task],
                     nearest[task], scratch[task], roots[task]), counter, tasks, best_t, index, deferred)
    return best_t, index, deferred
