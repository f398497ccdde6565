"""The closest hit through a grid (build.py) cell by cell: each block of rays sorted by cell, then each cell's
spheres tested against all of its rays at once, a vectorised pass per sphere.

A template (template.py), bound per kernel beside rays.py, for a query whose cells hold many rays each:
each ray goes through the same tests, roots and order as in ``rays.grid_task`` (its cell's list nearest
first, up to the first entry whose distance bound lies beyond its best t), so its answer is the same; lanes whose
near root is not certain, or lies before t_min, take the scalar ``entry_root`` after the pass. The sort is a
counting sort that keeps the rays' order within a cell; every ray's answer depends on that ray alone, not on the
block, packet or thread it shares."""

import math
from typing import NamedTuple

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ...kernels.template import template
from ..claim import claim
from ..float_keys import key, value
from ..prefetch import prefetch_row
from ..sphere_test import (
    C_HI,
    C_LO,
    F1,
    F1_LO,
    F2,
    F2_LO,
    F3,
    F3_LO,
    S_C,
    UNSETTLED,
    C,
    K,
    better,
    kept,
    margin_of,
    unsettled,
)
from .frame import (
    CELLS_U,
    CELLS_V,
    E1X,
    E1Y,
    E1Z,
    E2X,
    E2Y,
    E2Z,
    PER_U,
    PER_V,
    U0,
    V0,
    WX,
    WY,
    WZ,
    cell_of,
    column32,
)
from .rays import REACH, entry_root

CELL_PACKET = 64  # lanes of one cell tested at once
REGISTER = 8  # float64 lanes of an AVX-512 register: each cell's lanes are padded to a multiple
SORT_BLOCK = 16384  # rays sorted by cell together, at most: a block's rays, order and answers stay in the core's cache
RUN = 16  # cells whose rays are gathered into the scratch lanes together
AHEAD = 8  # entries of the next cell whose sphere-table rows are fetched ahead

# Bound per kernel (template.bind).
W = hoisted_near = FLOAT32 = None


@template()
def cells_of(flat, frame, cell):
    """cell[i] of each ray of flat rows (3n,): a constant stride and the frame in registers, so that it
    vectorises. Float32 rays are projected in float32 as the grid's view pass projected them, 16 to a register
    (frame.PROJECTION_PAD covers that rounding: the grid of a float32 query is built only on that pass's view)."""
    prefer_512()
    if FLOAT32:
        f0, f1, f2 = np.float32(frame[WX]), np.float32(frame[WY]), np.float32(frame[WZ])
        f3, f4, f5 = np.float32(frame[E1X]), np.float32(frame[E1Y]), np.float32(frame[E1Z])
        f6, f7, f8 = np.float32(frame[E2X]), np.float32(frame[E2Y]), np.float32(frame[E2Z])
        u0, v0 = np.float32(frame[U0]), np.float32(frame[V0])
        su, sv = np.float32(frame[PER_U]), np.float32(frame[PER_V])
        gu, gv = np.float32(frame[CELLS_U]), np.float32(frame[CELLS_V])
        for i in range(flat.shape[0] // 3):
            x, y, z = flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]
            inverse = np.float32(1.0) / (x * f0 + y * f1 + z * f2)
            u, v = (x * f3 + y * f4 + z * f5) * inverse, (x * f6 + y * f7 + z * f8) * inverse
            cell[i] = column32(u, u0, su, gu) + np.int32(gu) * column32(v, v0, sv, gv)
        return
    f = (frame[WX], frame[WY], frame[WZ], frame[E1X], frame[E1Y], frame[E1Z], frame[E2X], frame[E2Y], frame[E2Z],
         frame[U0], frame[V0], frame[PER_U], frame[PER_V], frame[CELLS_U],
         frame[CELLS_V])  # a tuple, its slots in frame order: the stores to cell cannot alias it
    for i in range(flat.shape[0] // 3):
        cell[i] = cell_of(f, np.float64(flat[3 * i]), np.float64(flat[3 * i + 1]), np.float64(flat[3 * i + 2]))


@template(_nrt=False)
def by_cell(flat, frame, start, cell, run, count, cells, begin, order):
    """Sorts a block's rays (flat rows (3k,)) by cell, keeping their order within one, and returns m, the number of
    cells it meets whose list (start) holds a sphere: cells[g] (g < m, ascending) holds the rays
    order[begin[g]:begin[g + 1]] (indices in the block); a ray whose cell lists none misses, and is left out.
    cell, cells, order (k,), run and begin (k + 1,) are scratch, and so is count (cells + 1,), touched only in the
    block's range of cells."""
    k = flat.shape[0] // 3
    cells_of(flat, frame, cell[:k])
    runs = 1  # runs of neighbouring rays in one cell (as an image's rows give them), from run[r] to run[r + 1]
    run[0] = 0
    for i in range(1, k):
        run[runs] = i  # branch-free: always stored, counted where the cell changes
        runs += cell[i] != cell[i - 1]
    run[runs] = k
    lowest, highest = cell[0], cell[0]
    for r in range(runs):
        lowest, highest = min(lowest, cell[run[r]]), max(highest, cell[run[r]])
    for c in range(lowest, highest + 2):
        count[c] = 0
    for r in range(runs):  # a count per run: no chain of increments to one cell's count ray after ray
        count[np.uint64(cell[run[r]]) + np.uint64(1)] += run[r + 1] - run[r]  # unsigned: no wraparound
    m = total = 0
    for c in range(lowest, highest + 1):  # the cells met, in a list: the rest of the range costs no more
        rays_in = count[c + 1] * (start[c + 1] > start[c])  # none where the cell lists no sphere
        cells[m], begin[m] = c, total  # branch-free: always stored, counted where the cell has rays
        m += rays_in > 0
        count[c] = total if rays_in > 0 else -1  # where its rays go (−1: nowhere); count[c + 1] is read first
        total += rays_in
    begin[m] = total
    for r in range(runs):
        first, end = run[r], run[r + 1]
        c = np.uint64(cell[first])
        if count[c] < 0:
            continue
        rays = order[count[c]:count[c] + end - first]
        for q in range(end - first):
            rays[q] = first + q
        count[c] += end - first
    return m


@template(_nrt=False)
def packet(o, centers, radii, F, held, sphere, near, e0, e1, dx, dy, dz, a, reach, best, chosen, spare, flag, first,
           last, lo, hit_only):
    """The packet's lanes first..last through a cell's entries e0..e1 nearest first, until the next entry's
    distance bound lies beyond every lane's best·reach. Each entry's pass is branch-free across the lanes: a lane
    still open whose near root is certain and ≥ lo takes it as the brute force would; a lane still open whose
    roots decide otherwise is flagged, and takes the scalar ``entry_root`` after the pass. ``hit_only``: after
    each entry's passes, a lane with a hit closes (best = −∞)."""
    prefer_512()
    dx, dy, dz, a, reach = dx[first:last], dy[first:last], dz[first:last], a[first:last], reach[first:last]
    best, chosen, flag = best[first:last], chosen[first:last], flag[first:last]  # lanes from 0: no wraparound
    spare = spare[first:last]
    reach_most = np.inf
    for e in range(e0, e1):
        bound = np.float64(near[e])
        if bound > reach_most:
            break
        j = sphere[e]
        fx, fx_lo, fy, fy_lo, fz, fz_lo = F[j, F1], F[j, F1_LO], F[j, F2], F[j, F2_LO], F[j, F3], F[j, F3_LO]
        c_hi, c_lo, s_c, C_j, K_j = F[j, C_HI], F[j, C_LO], F[j, S_C], F[j, C], F[j, K]
        flagged = False
        most = key(0.0)  # of the greatest best·reach: an integer max vectorises where a float one does not
        for q in range(dx.shape[0]):
            h = dx[q] * fx + dy[q] * fy + dz[q] * fz
            disc = h * h - a[q] * C_j
            keep = kept(not bound > best[q] * reach[q], h, disc, a[q], margin_of(a[q], K_j), best[q], lo)
            near_root = hoisted_near(dx[q], dy[q], dz[q], fx, fx_lo, fy, fy_lo, fz, fz_lo, c_hi, c_lo, s_c)
            t, certain = near_root[0], near_root[1] & (near_root[0] >= lo)
            accept = keep & certain & better(t, j, lo, best[q], chosen[q])
            b = t if accept else best[q]  # in a register: a reload after the masked store would stall
            best[q] = b
            chosen[q] = j if accept else chosen[q]
            flag[q] = keep & ~certain
            flagged |= flag[q]
            most = max(most, key(b * reach[q]))
        reach_most = value(most)
        if flagged:
            for q in range(dx.shape[0]):
                if flag[q]:
                    t, settled = entry_root(o, centers, radii, F, False, held, j, dx[q], dy[q], dz[q], lo)
                    if not settled:  # an UNSETTLED lane closes (best = −∞)
                        chosen[q], spare[q] = unsettled(chosen[q], spare[q], j)
                        best[q] = -np.inf if chosen[q] == UNSETTLED else best[q]
                    elif better(t, j, lo, best[q], chosen[q]):
                        best[q], chosen[q] = t, j  # reach_most stays an upper bound
        if hit_only:  # a pass of its own: the closest-hit query's pass stays as it is
            most = key(-np.inf)
            for q in range(dx.shape[0]):
                b = -np.inf if chosen[q] >= 0 else best[q]
                best[q] = b
                most = max(most, key(b * reach[q]))
            reach_most = value(most)


@template(_nrt=False)
def packet_gather(flat, order, begin, c0, c1, hi, at, dx, dy, dz, a, reach, best, chosen, spare):
    """The scratch lanes of cells c0..c1's sorted rays (flat rows): cell c's from at[c - c0], a multiple of REGISTER,
    padded to the next with lanes that are never open (best = -∞); then ‖d‖², ‖d‖·REACH, best = hi and
    chosen = spare = -1 in a loop of their own, which vectorises."""
    prefer_512()
    p = 0
    for c in range(c0, c1):
        at[c - c0] = p
        rays = order[begin[c]:begin[c + 1]]
        x, y, z = dx[p:], dy[p:], dz[p:]
        for q in range(rays.shape[0]):
            i = np.uint64(rays[q])  # unsigned: no negative-index wraparound in the loads
            x[q] = W(flat[np.uint64(3) * i])
            y[q] = W(flat[np.uint64(3) * i + np.uint64(1)])
            z[q] = W(flat[np.uint64(3) * i + np.uint64(2)])
        for q in range(rays.shape[0], (rays.shape[0] + REGISTER - 1) // REGISTER * REGISTER):
            x[q], y[q], z[q] = W(1.0), W(1.0), W(1.0)
        p += (rays.shape[0] + REGISTER - 1) // REGISTER * REGISTER
    at[c1 - c0] = p
    for q in range(p):
        a[q] = dx[q] * dx[q] + dy[q] * dy[q] + dz[q] * dz[q]
        reach[q] = math.sqrt(np.float64(a[q])) * REACH
        best[q], chosen[q], spare[q] = hi, -1, -1
    for c in range(c0, c1):
        for q in range(at[c - c0] + begin[c + 1] - begin[c], at[c - c0 + 1]):
            best[q] = -np.inf


@template(_nrt=False)
def packet_scatter(order, begin, c0, c1, at, best, chosen, spare, best_t, index, deferred, hit):
    """The answers of cells c0..c1's scratch lanes back to their rays (a miss keeps best_t = ∞); a hit-only
    query's (hit given, best_t empty) as hit flags, with the indices and deferred spheres that settle.py reads."""
    prefer_512()
    for c in range(c0, c1):
        rays = order[begin[c]:begin[c + 1]]
        b, k, x = best[at[c - c0]:], chosen[at[c - c0]:], spare[at[c - c0]:]
        if hit.shape[0]:
            for q in range(rays.shape[0]):
                i = np.uint64(rays[q])
                hit[i], index[i], deferred[i] = k[q] >= 0, k[q], x[q]
            continue
        for q in range(rays.shape[0]):
            i = np.uint64(rays[q])
            index[i], deferred[i] = k[q], x[q]
            best_t[i] = b[q] if k[q] >= 0 else W(np.inf)


class CellScratch(NamedTuple):
    """One task's scratch arrays: a block's cells, runs, counts, cells met, their first rays and its rays' order
    (``by_cell``); a run of cells' first lanes and its lanes (``packet_gather``, ``packet``); table rows held."""

    cell: np.ndarray
    run: np.ndarray
    count: np.ndarray
    cells: np.ndarray
    begin: np.ndarray
    order: np.ndarray
    at: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    dz: np.ndarray
    a: np.ndarray
    reach: np.ndarray
    best: np.ndarray
    chosen: np.ndarray
    spare: np.ndarray
    flag: np.ndarray
    held: np.ndarray


@template()
def cell_scratch(k, all_cells):
    """A CellScratch for blocks of k rays through a grid of ``all_cells`` cells, allocated where Numba counts
    references (``packet_task`` runs without): lanes for a run of cells, each cell's padded to a multiple of
    REGISTER."""
    most = k + (REGISTER - 1) * RUN
    return CellScratch(np.empty(k, np.int32), np.empty(k + 1, np.int32), np.empty(all_cells + 1, np.int64),
                       np.empty(k, np.int32), np.empty(k + 1, np.int64), np.empty(k, np.int32),
                       np.empty(RUN + 1, np.int64), np.empty(most, W), np.empty(most, W), np.empty(most, W),
                       np.empty(most, W), np.empty(most), np.empty(most, W), np.empty(most, np.int64),
                       np.empty(most, np.int64), np.empty(most, np.bool_), np.empty(0, np.int64))


@template()
def scratch_task(o, flat, centers, radii, F, frame, start, sphere, near, lo, hi, counter, size, best_t, index,
                 deferred, hit):
    """``packet_task`` with its CellScratch allocated here (a function of its own: an allocation in a parallel
    loop's body, and a tuple of arrays passed into it, make the loop compile seconds slower)."""
    packet_task(o, flat, centers, radii, F, frame, start, sphere, near, lo, hi, counter, size,
                cell_scratch(size, start.shape[0] - 1), best_t, index, deferred, hit)


@template(_nrt=False)
def packet_task(o, flat, centers, radii, F, frame, start, sphere, near, lo, hi, counter, size, work, best_t, index,
                deferred, hit):
    """One parallel task of ``closest_packets``: the blocks of ``size`` rays it claims from ``counter`` (``claim``)
    until none is left, each sorted by cell, its cells in runs of RUN gathered into the scratch lanes of ``work`` (a
    CellScratch), each cell's lanes in packets of CELL_PACKET, each packet through its cell's entries nearest first
    until every lane's best t lies before the next bound (hit-only, hit given: until each lane's first hit)."""
    n, hit_only = flat.shape[0] // 3, hit.shape[0] > 0
    cells, begin, order, at = work.cells, work.begin, work.order, work.at
    dx, dy, dz, a, reach, best, chosen = work.dx, work.dy, work.dz, work.a, work.reach, work.best, work.chosen
    block = claim(counter)
    while block < (n + size - 1) // size:
        r0, r1 = block * size, min(n, block * size + size)
        rays = flat[3 * r0:3 * r1]
        t_out, i_out, h_out = best_t[r0:r1], index[r0:r1], hit[r0:r1]  # the ones not asked for: empty
        s_out = deferred[r0:r1]
        for q in range(t_out.shape[0]):  # in order first (a ray in a cell without spheres keeps its miss), so
            t_out[q] = W(np.inf)  # that the scatter's stores find the lines in the cache
        for q in range(i_out.shape[0]):
            i_out[q], s_out[q] = -1, -1
        for q in range(h_out.shape[0]):
            h_out[q] = False
        m = by_cell(rays, frame, start, work.cell, work.run, work.count, cells, begin, order)
        for c0 in range(0, m, RUN):
            c1 = min(m, c0 + RUN)
            packet_gather(rays, order, begin, c0, c1, hi, at, dx, dy, dz, a, reach, best, chosen, work.spare)
            for g in range(c0, c1):
                c = cells[g]
                if g + 1 < m:  # the next cell's rows of the table, read at random: fetched while this one runs
                    following = cells[g + 1]
                    for e in range(start[following], min(start[following + 1], start[following] + AHEAD)):
                        prefetch_row(F, sphere[e])
                for lane in range(at[g - c0], at[g - c0 + 1], CELL_PACKET):
                    packet(o, centers, radii, F, work.held, sphere, near, start[c], start[c + 1], dx, dy, dz, a,
                           reach, best, chosen, work.spare, work.flag, lane, min(lane + CELL_PACKET, at[g - c0 + 1]),
                           lo, hit_only)
            packet_scatter(order, begin, c0, c1, at, best, chosen, work.spare, t_out, i_out, s_out, h_out)
        block = claim(counter)


@template(parallel=True)
def closest_packets(o, flat, centers, radii, F, t_min, t_max, hit_only, threads, frame, start, sphere, near):
    """``closest_grid``'s (best_t, index, deferred, hit) for a query that goes cell by cell (route.CELLS), through
    the sphere table F of the shared origin (``camera_table``), its rays given as flat rows (3n,): hit empty, or
    hit-only, hit too (best_t empty). Blocks of rays, a multiple of the tasks and as many rays each as rounding
    allows, which a task per thread claims until none is left (claim.py: a band of sky costs less than one of
    spheres), each block sorted by cell and its cells' rays tested together."""
    n, lo, hi = flat.shape[0] // 3, W(t_min), W(t_max)
    best_t, index, deferred = np.empty(n * (1 - hit_only), W), np.empty(n, np.int64), np.empty(n, np.int32)
    hit = np.empty(n * hit_only, np.bool_)
    tasks = max(1, min((n + SORT_BLOCK - 1) // SORT_BLOCK, threads))
    # a block or more per task, each of at most SORT_BLOCK rays and as many as another, give or take one
    blocks = max(1, (n + SORT_BLOCK * tasks - 1) // (SORT_BLOCK * tasks)) * tasks
    size = max(1, (n + blocks - 1) // blocks)
    counter = np.zeros(1, np.int64)
    for _ in numba.prange(tasks):
        scratch_task(o, flat, centers, radii, F, frame, start, sphere, near, lo, hi, counter, size, best_t, index,
                     deferred, hit)
    return best_t, index, deferred, hit
