"""The closest hit through a bvh Tree (build.py) of rays from a shared origin, traced in packets: front to back, each
ray's best t shrinking as it hits (rays with an origin each walk it alone: walk.py).

A template (kernels/template.py), bound per kernel beside the brute force's loops, whose sphere test
(sphere_test.py) it shares: the same rejection tests, roots and programs, so a ray's closest hit is the brute
force's (ties between spheres at the same t go to the lower index, as brute force gives them). PACKET rays walk the
tree together: a node's boxes are tested slot by slot, each against every ray of the packet side by side in SIMD
lanes; a box is entered when one of the rays still searching enters it before its own best t, and the boxes are
taken nearest entry first (slabs.py). Every box's plane offsets from the origin are computed once per query
(``shared_planes``), in float32 and widened past the test's roundings, so a slab costs a ray two float32 multiplies
and a node's slots are tested before any is pushed; the sphere table too, unless the scene has more spheres than the
query's packets can use (ROWS_PER_PACKET each): then a row is computed where a packet tests its sphere. A leaf's
spheres (and first the huge spheres outside the tree) get the rejection tests for all the packet's rays at once, the
roots only for the rays they keep (a ray whose 1/d lies outside INVERSE32 could leave the float32 range: it tests
every sphere instead). Packets are dealt to TASKS parallel tasks in turn (a thread's share of an image
is spread over all of it, so sky and ground even out); each ray's answer depends on that ray alone."""

import math
from typing import NamedTuple

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ...kernels.template import template
from ..float_keys import FLOAT32_MAX, LARGEST32, down32, value32
from ..route import ROWS_PER_PACKET
from ..sphere_test import (
    C_HI,
    C_LO,
    COLUMNS,
    F1,
    F1_LO,
    F2,
    F2_LO,
    F3,
    F3_LO,
    S_C,
    UNSETTLED,
    C,
    E,
    K,
    better,
    direction,
    kept,
    margin_of,
    results,
    roots_shared,
    sphere_table,
    surely_hit,
    table_row,
    unsettled,
)
from .build import WIDE
from .slabs import (
    PACKET,
    agreed,
    entering_shared,
    farthest_best,
    inverse,
    inverse32,
    limits,
    push,
    shared_planes,
)

TASKS = 256  # parallel tasks, each taking every TASKS-th packet

# Bound per kernel (template.bind): the generated module's types, constants and programs.
W = ROBUST = hoisted_near = None


@template(_nrt=False)
def settled_shared(F, row, j, DX, DY, DZ, A, NORM, BEST, CHOSEN, OPEN, KEEP, lo, ranged, hit_only):
    """Sphere j (its table row F[row]) from the shared origin for the packet's searching rays, side by side in
    SIMD lanes: the rejection tests and (robust) a sure hit (hit-only) or a certain near root settle a ray here;
    KEEP marks the rays left for the roots one by one, and the result says whether there is one. Called, not
    inlined: compiled on its own, the loop vectorises; without Numba's reference counting, which would cost two
    atomic operations per array passed, per call."""
    prefer_512()
    anyone = False
    fx, fy, fz, C_j, K_j, E_j = F[row, F1], F[row, F2], F[row, F3], F[row, C], F[row, K], F[row, E]
    for i in range(PACKET):
        h = DX[i] * fx + DY[i] * fy + DZ[i] * fz
        disc = h * h - A[i] * C_j
        margin = margin_of(A[i], K_j)
        keep = kept(OPEN[i], h, disc, A[i], margin, BEST[i], lo)
        if ROBUST:
            sure = keep & surely_hit(hit_only, ranged, disc, margin, C_j, W(0.0), h, NORM[i], E_j, A[i], lo,
                                     BEST[i])
            near, certain = hoisted_near(DX[i], DY[i], DZ[i], F[row, F1], F[row, F1_LO], F[row, F2], F[row, F2_LO],
                                         F[row, F3], F[row, F3_LO], F[row, C_HI], F[row, C_LO], F[row, S_C])
            found = keep & ~sure & certain & (near >= lo)
            accept = found & better(near, j, lo, BEST[i], CHOSEN[i])
            BEST[i] = near if accept else BEST[i]
            CHOSEN[i] = j if accept | sure else CHOSEN[i]
            OPEN[i] = OPEN[i] & ~sure & ~(accept & hit_only)
            keep = keep & ~sure & ~found
        KEEP[i] = keep
        anyone |= keep
    return anyone


@template(_nrt=False)
def sphere_for_packet(o, F, ROW, lazy, centers, radii, j, DX, DY, DZ, A, NORM, BEST, CHOSEN, SPARE, OPEN, KEEP, lo,
                      ranged, hit_only):
    """Sphere j for the packet's searching rays: the rejection tests side by side, then the roots ray by ray for
    those they keep, as brute force takes them (a tie in t goes to the lower index). The sphere's row is F[j], or
    (lazy) computed here into ROW[0]. Called, not inlined, so that a trace compiles it once, not once per place it
    tests a sphere."""
    if lazy:
        table_row(o, centers, radii, j, ROW, 0)
        F, row = ROW, 0
    else:
        row = j
    if not settled_shared(F, row, j, DX, DY, DZ, A, NORM, BEST, CHOSEN, OPEN, KEEP, lo, ranged, hit_only):
        return
    fx, fy, fz, C_j, K_j, E_j = F[row, F1], F[row, F2], F[row, F3], F[row, C], F[row, K], F[row, E]
    C_margin = W(0.0) if ROBUST else K_j
    for i in range(PACKET):
        if not KEEP[i]:
            continue
        dx, dy, dz, a, best = DX[i], DY[i], DZ[i], A[i], BEST[i]
        h = dx * fx + dy * fy + dz * fz
        disc = h * h - a * C_j
        margin = margin_of(a, K_j)
        if surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, NORM[i], E_j, a, lo, best):
            CHOSEN[i], OPEN[i] = j, False
            continue
        near, far, settled = roots_shared(o, dx, dy, dz, centers, radii, F, row, j, lo)
        if not settled:
            CHOSEN[i], SPARE[i] = unsettled(CHOSEN[i], SPARE[i], j)
            OPEN[i] = CHOSEN[i] != UNSETTLED
            continue
        t = near if near >= lo else far
        if better(t, j, lo, best, CHOSEN[i]):
            BEST[i], CHOSEN[i], OPEN[i] = t, j, not hit_only


class TraceScratch(NamedTuple):
    """One task's arrays for ``trace``: the node stack (nodes and their spheres) and entries, the packet's lanes
    (in W and float32), its chosen and deferred spheres and flags, a node's slot keys and a table row."""

    nodes: np.ndarray
    entry: np.ndarray
    rays: np.ndarray
    rays32: np.ndarray
    chosen: np.ndarray
    flags: np.ndarray
    keys: np.ndarray
    row: np.ndarray


@template(inline="always")
def trace_scratch(depth):
    """A TraceScratch for a tree of ``depth``, allocated where Numba counts references (``trace`` runs without)."""
    size = depth * (WIDE - 1) + 2
    return TraceScratch(np.empty((2, size), np.int64), np.empty(size, np.float64), np.empty((6, PACKET), W),
                        np.empty((4, PACKET), np.float32),
                        np.empty((2, PACKET), np.int64), np.empty((3, PACKET), np.bool_), np.empty(WIDE, np.int32),
                        np.empty((1, COLUMNS), W))


@template(_nrt=False)
def trace(o, d, centers, radii, F, lazy, lo, hi, ranged, hit_only, planes_, child, count, order, huge, work, task,
          tasks, best_t, index, deferred):
    """One parallel task of ``closest_bvh_shared``: every tasks-th packet of rays from packet ``task``, in the arrays
    of ``work`` (a TraceScratch), each ray's best t starting at hi. Without Numba's reference counting: its caller
    holds every array, and each inlined call would count each array twice, atomically."""
    prefer_512()
    n = d.shape[0]
    packets = (n + PACKET - 1) // PACKET
    nodes, entry, RAYS, RAYS32 = work.nodes, work.entry, work.rays, work.rays32
    CHOSEN, SPARE, FLAGS, KEYS, ROW = work.chosen[0], work.chosen[1], work.flags, work.keys, work.row
    stack, held = nodes[0], nodes[1]
    DX, DY, DZ, A, NORM, BEST = RAYS[0], RAYS[1], RAYS[2], RAYS[3], RAYS[4], RAYS[5]
    JX, JY, JZ, LIMIT = RAYS32[0], RAYS32[1], RAYS32[2], RAYS32[3]
    OPEN, KEEP, SOLO = FLAGS[0], FLAGS[1], FLAGS[2]
    lo32 = max(down32(np.float64(lo)), np.float32(-FLOAT32_MAX))
    for packet in range(task, packets, tasks):
        start = packet * PACKET
        rays = min(PACKET, n - start)
        alone = False
        for i in range(PACKET):  # lanes past the last ray repeat it, closed
            ray = start + min(i, rays - 1)
            DX[i], DY[i], DZ[i], A[i] = direction(d, ray)
            NORM[i] = math.sqrt(A[i]) if hit_only else W(0.0)
            BEST[i], CHOSEN[i], SPARE[i], OPEN[i] = hi, -1, -1, i < rays
            (JX[i], x), (JY[i], y), (JZ[i], z) = (inverse32(DX[i], inverse(DX[i])), inverse32(DY[i], inverse(DY[i])),
                                                  inverse32(DZ[i], inverse(DZ[i])))  # only the float32 1/d is read
            SOLO[i] = OPEN[i] & ~(x & y & z)
            OPEN[i] &= ~SOLO[i]
            alone |= SOLO[i]
        for q in range(huge.shape[0]):
            sphere_for_packet(o, F, ROW, lazy, centers, radii, huge[q], DX, DY, DZ, A, NORM, BEST, CHOSEN, SPARE, OPEN,
                              KEEP, lo, ranged, hit_only)
        farthest = farthest_best(BEST, OPEN)
        signs = agreed(JX, JY, JZ, OPEN)
        limits(BEST, OPEN, LIMIT)
        top = 0
        if farthest >= lo and order.shape[0]:
            stack[0], held[0], entry[0], top = 0, 0, -np.inf, 1
        while top > 0:
            top -= 1
            if entry[top] > farthest:
                continue
            node, spheres = stack[top], held[top]
            if spheres:  # a leaf
                for p in range(node, node + spheres):
                    sphere_for_packet(o, F, ROW, lazy, centers, radii, order[p], DX, DY, DZ, A, NORM, BEST, CHOSEN,
                                      SPARE, OPEN, KEEP, lo, ranged, hit_only)
                farthest = farthest_best(BEST, OPEN)
                limits(BEST, OPEN, LIMIT)
                continue
            entering_shared(planes_, node, signs, JX, JY, JZ, LIMIT, lo32, KEYS)  # every slot first, overlapping
            base = top
            for s in range(WIDE):  # the slots entered, pushed farthest first: the nearest is taken next
                if child[node, s] < 0:
                    break
                if KEYS[s] != LARGEST32:
                    top = push(stack, held, entry, base, top, child[node, s], count[node, s],
                               np.float64(value32(KEYS[s])))
        if alone:  # rays whose 1/d lies outside INVERSE32: no slab test, every sphere
            for i in range(PACKET):
                OPEN[i] = SOLO[i]
            for j in range(centers.shape[0]):
                sphere_for_packet(o, F, ROW, lazy, centers, radii, j, DX, DY, DZ, A, NORM, BEST, CHOSEN, SPARE, OPEN,
                                  KEEP, lo, ranged, hit_only)
        for i in range(rays):
            index[start + i], deferred[start + i] = CHOSEN[i], SPARE[i]
            best_t[start + i] = BEST[i] if CHOSEN[i] >= 0 and not hit_only else W(np.inf)


@template(parallel=True)
def closest_bvh_shared(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, count, order, huge, depth):
    """(best_t, index) per ray from the shared origin o[0] through the tree (bvh.Tree's arrays), the huge spheres
    first; packets of rays dealt to TASKS tasks on Numba's threads."""
    n = d.shape[0]
    best_t, index, deferred, lo, hi, ranged = results(n, t_min, t_max)
    packets = (n + PACKET - 1) // PACKET
    lazy = centers.shape[0] > ROWS_PER_PACKET * packets
    F = np.empty((0, COLUMNS), W) if lazy else sphere_table(o, centers, radii)
    planes_ = shared_planes(o, bounds)
    tasks = min(packets, TASKS)
    for task in numba.prange(tasks):
        trace(o, d, centers, radii, F, lazy, lo, hi, ranged, hit_only, planes_, child, count, order, huge,
                     trace_scratch(depth), np.int64(task), tasks, best_t, index, deferred)
    return best_t, index, deferred
