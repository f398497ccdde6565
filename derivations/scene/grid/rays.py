"""The closest hit through a grid (build.py): each ray from the shared origin reads its cell's spheres nearest first,
and stops at the first whose distance bound lies beyond its best t.

A template (kernels/template.py), bound per kernel beside the brute force's loops, whose sphere test
(sphere_test.py) it shares: the same rejection tests, roots and programs, so a ray's closest hit is the brute
force's (ties between spheres at the same t go to the lower index, as brute force gives them). A sphere is skipped
only where the ray cannot reach it: outside its cone, or with its entry's distance bound beyond t·‖d‖ for a t no
later than the ray's best. Blocks of GRID_BLOCK rays are dealt to GRID_TASKS parallel tasks in turn; each ray's
answer depends on that ray alone."""

import math

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ...kernels.template import template
from ..sphere_test import (
    COLUMNS,
    F1,
    F2,
    F3,
    UNSETTLED,
    C,
    E,
    K,
    better,
    direction,
    extent,
    margin_of,
    own_quantities,
    rejected,
    results,
    roots_shared,
    surely_hit,
    table_row,
    unsettled,
)
from .frame import cell_of

GRID_BLOCK = 64  # rays per block dealt to a task: neighbours in an image, so mostly one cell's spheres
GRID_TASKS = 64  # parallel tasks, each taking every GRID_TASKS-th block
SLOTS = 256  # such a task's cache of table rows, by sphere index modulo SLOTS
REACH = 1.0 + 2.0**-20  # ‖d‖'s widening: its float rounding and the t's 0.52 ULP stay inside it
REJECTED, SURE, ROOTS = range(3)  # what a sphere is to a ray (entry_test)

# Bound per kernel (template.bind).
W = ROBUST = None


@template(inline="always")
def entry_test(o, centers, radii, F, lazy, j, dx, dy, dz, a, best, lo, hit_only, ranged, norm_d):
    """What sphere j is to the ray: REJECTED (no root in [lo, best]), SURE (a hit-only query may stop) or ROOTS
    (its roots decide)."""
    if lazy:
        fx, fy, fz, C_j, K_j, S_j, C_margin = own_quantities(o, 0, centers, radii, j)
        E_j = extent(S_j)
    else:
        fx, fy, fz, C_j, K_j, E_j = F[j, F1], F[j, F2], F[j, F3], F[j, C], F[j, K], F[j, E]
        C_margin = W(0.0) if ROBUST else K_j
    h = dx * fx + dy * fy + dz * fz
    disc = h * h - a * C_j
    margin = margin_of(a, K_j)
    if rejected(h, disc, a, margin, best, lo):
        return REJECTED
    if surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, norm_d, E_j, a, lo, best):
        return SURE
    return ROOTS


@template(inline="always")
def entry_root(o, centers, radii, F, lazy, held, j, dx, dy, dz, lo):
    """The ray's root on sphere j that counts (the near one, else the far one where the near lies before lo) and
    whether it is settled (sphere_test.roots_shared); in a lazy task its table row is computed into the cache first
    where another sphere holds the slot."""
    row = j % SLOTS if lazy else j
    if lazy and held[row] != j:
        table_row(o, centers, radii, j, F, row)
        held[row] = j
    t_near, t_far, settled = roots_shared(o, dx, dy, dz, centers, radii, F, row, j, lo)
    return (t_near if t_near >= lo else t_far), settled


@template(_nrt=False)
def grid_task(o, d, centers, radii, frame, start, sphere, near, lo, hi, ranged, hit_only, task, tasks, lazy, F, held,
              slot, found, best_t, index, deferred):
    """One parallel task of ``closest_grid``, without Numba's reference counting (its caller holds every array): F is
    the sphere table, or (lazy) holds the rows of the spheres in ``held`` (−1: none); ``slot`` (cell, entry,
    settled) and ``found`` are scratch rows for a block's rays. A block runs in passes, so that its rays' latencies
    overlap: their cells, each ray's list up to its first sphere whose roots decide, those roots, then the rest of
    each list."""
    prefer_512()
    n = d.shape[0]
    for block in range(task, (n + GRID_BLOCK - 1) // GRID_BLOCK, tasks):
        first, k = block * GRID_BLOCK, min(GRID_BLOCK, n - block * GRID_BLOCK)
        for q in range(k):
            slot[0, q] = cell_of(frame, np.float64(d[first + q, 0]), np.float64(d[first + q, 1]),
                                 np.float64(d[first + q, 2]))
        for q in range(k):  # up to the first entry whose roots decide: its index, or −1 (−2 − j: sphere j sure)
            dx, dy, dz, a = direction(d, first + q)
            reach = math.sqrt(np.float64(a)) * REACH
            norm_d = math.sqrt(a) if hit_only else W(0.0)
            slot[1, q] = -1
            for e in range(start[slot[0, q]], start[slot[0, q] + 1]):
                if np.float64(near[e]) > np.float64(hi) * reach:
                    break
                verdict = entry_test(o, centers, radii, F, lazy, sphere[e], dx, dy, dz, a, hi, lo, hit_only, ranged,
                                     norm_d)
                if verdict != REJECTED:
                    slot[1, q] = e if verdict == ROOTS else -2 - sphere[e]
                    break
        for q in range(k):
            if slot[1, q] >= 0:
                dx, dy, dz, a = direction(d, first + q)
                found[q], settled = entry_root(o, centers, radii, F, lazy, held, sphere[slot[1, q]], dx, dy, dz, lo)
                slot[2, q] = settled
        for q in range(k):
            i, e = first + q, slot[1, q]
            best, chosen, spare = hi, -1 if e >= -1 else -2 - e, -1
            if e >= 0:
                t = found[q]
                if not slot[2, q]:
                    spare = sphere[e]
                elif better(t, sphere[e], lo, best, chosen):
                    best, chosen = t, sphere[e]
            if e >= 0 and not (hit_only and chosen >= 0):
                dx, dy, dz, a = direction(d, i)
                reach = math.sqrt(np.float64(a)) * REACH
                norm_d = math.sqrt(a) if hit_only else W(0.0)
                for f in range(e + 1, start[slot[0, q] + 1]):
                    if np.float64(near[f]) > np.float64(best) * reach:
                        break
                    j = sphere[f]
                    verdict = entry_test(o, centers, radii, F, lazy, j, dx, dy, dz, a, best, lo, hit_only, ranged,
                                         norm_d)
                    if verdict == REJECTED:
                        continue
                    if verdict == SURE:
                        chosen = j
                        break
                    t, settled = entry_root(o, centers, radii, F, lazy, held, j, dx, dy, dz, lo)
                    if not settled:
                        chosen, spare = unsettled(chosen, spare, j)
                        if chosen == UNSETTLED:
                            break
                        continue
                    if better(t, j, lo, best, chosen):
                        best, chosen = t, j
                        if hit_only:
                            break
            index[i], deferred[i] = chosen, spare
            best_t[i] = best if chosen >= 0 and not hit_only else W(np.inf)


@template(parallel=True)
def closest_grid(o, d, centers, radii, table, t_min, t_max, hit_only, frame, start, sphere, near):
    """(best_t, index) per ray from the shared origin o[0] through the grid's arrays and the sphere table of o
    (``camera_table``); blocks of rays dealt to GRID_TASKS tasks on Numba's threads. An empty table (a query
    with LAZY_FROM spheres per ray or more): each task computes a row where a ray of it first needs it."""
    n = d.shape[0]
    best_t, index, deferred, lo, hi, ranged = results(n, t_min, t_max)
    lazy = table.shape[0] == 0
    tasks = min((n + GRID_BLOCK - 1) // GRID_BLOCK, GRID_TASKS)
    for task in numba.prange(tasks):
        F = np.empty((SLOTS, COLUMNS), W) if lazy else table
        held = np.full(SLOTS if lazy else 0, -1, np.int64)
        slot, found = np.empty((3, GRID_BLOCK), np.int64), np.empty(GRID_BLOCK, W)
        grid_task(o, d, centers, radii, frame, start, sphere, near, lo, hi, ranged, hit_only, np.int64(task), tasks,
                  lazy, F, held, slot, found, best_t, index, deferred)
    return best_t, index, deferred
