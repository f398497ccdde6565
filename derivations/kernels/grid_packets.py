"""The closest hit through a direction_grid.Grid cell by cell: the rays sorted by cell, then each cell's spheres
tested against all of its rays at once, a vectorised pass per sphere.

A template (template.py), bound per kernel beside grid_traversal.py, for a query whose cells hold many rays each:
each ray goes through the same tests, roots and order as in ``grid_traversal.grid_task`` (its cell's list nearest
first, up to the first entry whose distance bound lies beyond its best t), so its answer is the same; lanes whose
near root is not certain, or lies before t_min, take the scalar ``entry_root`` after the pass. The sort is a
counting sort that keeps the rays' order within a cell; every ray's answer depends on that ray alone."""

import math

import numba
import numpy as np

from .closest_hit import (
    C_HI,
    C_LO,
    F1,
    F1_LO,
    F2,
    F2_LO,
    F3,
    F3_LO,
    S_C,
    C,
    K,
    kept,
    margin_of,
    results,
    sphere_table,
)
from .float_keys import key, value
from .grid_cells import cell_of
from .grid_traversal import LAZY_FROM, REACH, entry_root
from .simd import prefer_512
from .template import template

PACKET = 64  # rays of one cell tested at once
PACKET_FROM = 8  # rays per cell on average from which a query may go cell by cell,
ENTRIES_FROM = 1  # and entries per cell
PACKET_TASKS = 64  # parallel tasks, each taking every PACKET_TASKS-th run of cells
RUN = 16  # cells per run dealt to a task
SORT_TASKS = 8  # parallel tasks of the counting sort, each over its share of the rays

# Bound per kernel (template.bind).
W = hoisted_near = None


@template()
def cells_of(flat, frame, cell):
    """cell[i] of each ray of flat rows (3n,): a constant stride and the frame in registers, so that it
    vectorises."""
    prefer_512()
    f = (frame[0], frame[1], frame[2], frame[3], frame[4], frame[5], frame[6], frame[7], frame[8], frame[9],
         frame[10], frame[11], frame[12], frame[13], frame[14])  # a tuple: the stores to cell cannot alias it
    for i in range(flat.shape[0] // 3):
        cell[i] = cell_of(f, np.float64(flat[3 * i]), np.float64(flat[3 * i + 1]), np.float64(flat[3 * i + 2]))


@template(parallel=True)
def by_cell(flat, frame, cells):
    """(the indices of rays flat (3n,) sorted by cell, keeping their order within one; the cells' first positions,
    cells + 1)."""
    n = flat.shape[0] // 3
    cell = np.empty(n, np.int32)
    share = (n + SORT_TASKS - 1) // SORT_TASKS
    count = np.zeros((cells, SORT_TASKS), np.int32)  # a cell's counts side by side: the prefix reads in order
    for task in numba.prange(SORT_TASKS):
        first, last = task * share, min(n, task * share + share)
        cells_of(flat[3 * first:3 * last], frame, cell[first:last])
        for i in range(first, last):
            count[cell[i], task] += 1
    begin = np.empty(cells + 1, np.int64)
    at = 0
    for c in range(cells):  # each task's run of a cell follows the earlier tasks' runs: the rays' order
        begin[c] = at
        for task in range(SORT_TASKS):
            at, count[c, task] = at + count[c, task], at
    begin[cells] = at
    order = np.empty(n, np.int32)
    for task in numba.prange(SORT_TASKS):
        first, last = task * share, min(n, task * share + share)
        while first < last:  # runs of neighbouring rays in one cell, as an image's rows give them
            c, end = cell[first], first + 1
            while end < last and cell[end] == c:
                end += 1
            at = count[c, task]
            for q in range(end - first):
                order[at + q] = first + q
            count[c, task] = at + end - first
            first = end
    return order, begin


@template(_nrt=False)
def packet_pass(F, j, bound, dx, dy, dz, a, reach, best, chosen, flag, k, lo):
    """Sphere j's entry (distance bound ``bound``) against the packet's k rays, branch-free: a lane still open
    whose near root is certain and ≥ lo takes it as the brute force would; a lane still open whose roots decide
    otherwise is flagged. Whether some lane is flagged, and the packet's greatest best·reach after the pass."""
    prefer_512()
    fx, fx_lo, fy, fy_lo, fz, fz_lo = F[j, F1], F[j, F1_LO], F[j, F2], F[j, F2_LO], F[j, F3], F[j, F3_LO]
    c_hi, c_lo, s_c, C_j, K_j = F[j, C_HI], F[j, C_LO], F[j, S_C], F[j, C], F[j, K]
    flagged = False
    most = key(0.0)  # of the greatest best·reach: an integer max vectorises where a float one does not
    for q in range(k):
        h = dx[q] * fx + dy[q] * fy + dz[q] * fz
        disc = h * h - a[q] * C_j
        keep = kept(not bound > best[q] * reach[q], h, disc, a[q], margin_of(a[q], K_j), best[q], lo)
        near = hoisted_near(dx[q], dy[q], dz[q], fx, fx_lo, fy, fy_lo, fz, fz_lo, c_hi, c_lo, s_c)
        t, certain = near[0], near[1] & (near[0] >= lo)
        better = keep & certain & (t <= best[q]) & ((chosen[q] < 0) | (t < best[q]) | (j < chosen[q]))
        best[q] = t if better else best[q]
        chosen[q] = j if better else chosen[q]
        flag[q] = keep & ~certain
        flagged |= flag[q]
        most = max(most, key(best[q] * reach[q]))
    return flagged, value(most)


@template(_nrt=False)
def packet_task(o, d, centers, radii, F, start, sphere, near, order, begin, lo, hi, task, tasks, dx, dy, dz, a,
                reach, best, chosen, flag, held, best_t, index):
    """One parallel task of ``closest_packets``: its runs of cells, each cell's rays in packets of PACKET, each
    packet through its cell's entries nearest first until every lane's best t lies before the next bound."""
    cells = begin.shape[0] - 1
    for run in range(task, (cells + RUN - 1) // RUN, tasks):
        for c in range(run * RUN, min(cells, run * RUN + RUN)):
            for first in range(begin[c], begin[c + 1], PACKET):
                k = min(PACKET, begin[c + 1] - first)
                for q in range(k):
                    i = order[first + q]
                    dx[q], dy[q], dz[q] = W(d[i, 0]), W(d[i, 1]), W(d[i, 2])
                    a[q] = dx[q] * dx[q] + dy[q] * dy[q] + dz[q] * dz[q]
                    reach[q] = math.sqrt(np.float64(a[q])) * REACH
                    best[q], chosen[q] = hi, -1
                reach_most = np.inf
                for e in range(start[c], start[c + 1]):
                    bound = np.float64(near[e])
                    if bound > reach_most:
                        break
                    j = sphere[e]
                    flagged, reach_most = packet_pass(F, j, bound, dx, dy, dz, a, reach, best, chosen, flag, k, lo)
                    if not flagged:
                        continue
                    for q in range(k):
                        if flag[q]:
                            t = entry_root(o, centers, radii, F, False, held, j, dx[q], dy[q], dz[q], lo)
                            if t >= lo and t <= best[q] and (chosen[q] < 0 or t < best[q] or j < chosen[q]):
                                best[q], chosen[q] = t, j  # reach_most stays an upper bound
                for q in range(k):
                    i = order[first + q]
                    index[i] = chosen[q]
                    if chosen[q] >= 0:
                        best_t[i] = best[q]


def suits(rays, spheres, grid, hit_only):
    """Whether a query through the grid goes cell by cell: a closest-hit query (not hit-only) with PACKET_FROM
    rays and ENTRIES_FROM entries per cell or more (rays that mostly meet a sphere; where most miss, the
    ray-by-ray walk costs less than the sort), its sphere table computed whole."""
    cells = grid.start.shape[0] - 1
    return not hit_only and rays >= PACKET_FROM * cells and grid.start[-1] >= ENTRIES_FROM * cells and \
        spheres < LAZY_FROM * rays


@template(parallel=True)
def closest_packets(o, d, flat, centers, radii, t_min, t_max, frame, start, sphere, near):
    """``closest_grid``'s (best_t, index) for a query that ``suits`` (flat: d's rows, C-contiguous, (3n,)): the rays
    sorted by cell, then runs of cells dealt to PACKET_TASKS tasks on Numba's threads."""
    best_t, index, lo, hi, _ = results(d.shape[0], t_min, t_max)
    F = sphere_table(o, centers, radii)
    order, begin = by_cell(flat, frame, start.shape[0] - 1)
    tasks = min((start.shape[0] - 1 + RUN - 1) // RUN, PACKET_TASKS)
    for task in numba.prange(tasks):
        dx, dy, dz, a, reach = np.empty(PACKET, W), np.empty(PACKET, W), np.empty(PACKET, W), np.empty(PACKET, W), \
            np.empty(PACKET)
        best, chosen, flag = np.empty(PACKET, W), np.empty(PACKET, np.int64), np.empty(PACKET, np.bool_)
        packet_task(o, d, centers, radii, F, start, sphere, near, order, begin, lo, hi, task, tasks, dx, dy, dz, a,
                    reach, best, chosen, flag, np.empty(0, np.int64), best_t, index)
    return best_t, index
