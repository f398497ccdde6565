"""Brute force: every ray against every sphere, the nearest root in [t_min, t_max], by the shared sphere test.

Templates (kernels/template.py), bound per kernel; each takes (o, d, centers, radii, t_min, t_max, hit_only) with
o of shape (1, 3) (one shared origin) or (N, 3) and returns (best_t, index). ``closest_ray_by_ray`` goes ray by
ray; ``closest_sweep`` takes SWEEP rays at a time, sphere by sphere, the rejection tests vectorised across the
rays; the same tests, roots and order as ray by ray, so the same answers (route.py picks one). A pair whose roots
robust's first program leaves unsettled is deferred (settle.py).
"""

import math

import numba
import numpy as np

from ..kernels.simd import prefer_512
from ..kernels.template import template
from .sphere_test import (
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
    kept,
    margin_of,
    own_quantities,
    rejected,
    results,
    roots_own,
    roots_shared,
    scaled,
    sphere_table,
    surely_hit,
    unsettled,
)

SWEEP = 256  # camera rays per block of the sweep: its per-ray state stays in L1
SWEEP_TASKS = 64  # parallel tasks of a sweep, each taking every SWEEP_TASKS-th block: spread over the image

# Bound per kernel (template.bind): the generated module's types and constants; SHARED_ORIGIN and the functions per
# variant.
W = ROBUST = SHARED_ORIGIN = None
sweep_shared_task = sweep_own_task = None


@template(parallel=True)
def closest_ray_by_ray(o, d, centers, radii, t_min, t_max, hit_only):
    """From the shared origin, ray by ray, sphere by sphere, rejection tests first (hit-only: stop at a hit)."""
    prefer_512()
    n, m = d.shape[0], centers.shape[0]
    best_t, index, deferred, lo, hi, ranged = results(n, t_min, t_max)
    F = sphere_table(o, centers, radii)
    for i in numba.prange(n):
        dx, dy, dz, a = direction(d, i)
        best, chosen, spare = hi, -1, -1
        norm_d = math.sqrt(a) if hit_only else W(0.0)
        for j in range(m):
            C_margin = W(0.0) if ROBUST else F[j, K]
            h = dx * F[j, F1] + dy * F[j, F2] + dz * F[j, F3]
            disc = h * h - a * F[j, C]
            margin = margin_of(a, F[j, K])
            if rejected(h, disc, a, margin, best, lo):
                continue
            if surely_hit(hit_only, ranged, disc, margin, F[j, C], C_margin, h, norm_d, F[j, E], a, lo,
                          best):
                chosen = j
                break
            near, far, settled = roots_shared(o, dx, dy, dz, centers, radii, F, j, j, lo)
            if not settled:
                chosen, spare = unsettled(chosen, spare, j)
                if chosen == UNSETTLED:
                    break
                continue
            t = near if near >= lo else far
            if better(t, j, lo, best, chosen):
                best, chosen = t, j
                if hit_only:
                    break
        index[i], deferred[i] = chosen, spare
        best_t[i] = best if chosen >= 0 and not hit_only else W(np.inf)
    return best_t, index, deferred


@template(variants={"sweep_shared_task": {"SHARED_ORIGIN": True}, "sweep_own_task": {"SHARED_ORIGIN": False}})
def sweep_task(o, d, centers, radii, F, best_t, index, deferred, lo, hi, ranged, hit_only, task, tasks):
    """One parallel task of ``closest_sweep`` (sweep_shared_task) or ``closest_own_origins`` (sweep_own_task): every
    tasks-th block of SWEEP rays from block ``task``; from the shared origin o[0] through its sphere table F
    (``SHARED_ORIGIN``), else (o (N, 3), F empty) with each sphere's quantities per ray."""
    prefer_512()
    n, m = d.shape[0], centers.shape[0]
    blocks = (n + SWEEP - 1) // SWEEP
    DX, DY, DZ, A, NORM, BEST, OX, OY, OZ = [np.empty(SWEEP, W) for _ in range(9)]
    CHOSEN, SPARE = np.empty(SWEEP, np.int64), np.empty(SWEEP, np.int64)
    OPEN, KEEP = np.empty(SWEEP, np.bool_), np.empty(SWEEP, np.bool_)
    for block in range(task, blocks, tasks):
        start = block * SWEEP
        rays = min(SWEEP, n - start)
        for i in range(rays):
            DX[i], DY[i], DZ[i], A[i] = direction(d, start + i)
            NORM[i] = math.sqrt(A[i]) if hit_only else W(0.0)
            BEST[i], CHOSEN[i], SPARE[i], OPEN[i] = hi, -1, -1, True
            if not SHARED_ORIGIN:
                OX[i], OY[i], OZ[i] = W(o[start + i, 0]), W(o[start + i, 1]), W(o[start + i, 2])
        for j in range(m):
            anyone = False
            if SHARED_ORIGIN:
                fx, fy, fz, C_j, K_j, E_j = F[j, F1], F[j, F2], F[j, F3], F[j, C], F[j, K], F[j, E]
                C_margin = W(0.0) if ROBUST else K_j
                for i in range(rays):  # branch-free: vectorised across the block's rays
                    h = DX[i] * fx + DY[i] * fy + DZ[i] * fz
                    disc = h * h - A[i] * C_j
                    keep = kept(OPEN[i], h, disc, A[i], margin_of(A[i], K_j), BEST[i], lo)
                    KEEP[i] = keep
                    anyone |= keep
            else:
                cx, cy, cz = W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2])
                rr = W(radii[j]) * W(radii[j])
                for i in range(rays):  # branch-free: vectorised across the block's rays
                    fx, fy, fz = OX[i] - cx, OY[i] - cy, OZ[i] - cz
                    ff = fx * fx + fy * fy + fz * fz
                    h = DX[i] * fx + DY[i] * fy + DZ[i] * fz
                    disc = h * h - A[i] * (ff - rr)
                    keep = kept(OPEN[i], h, disc, A[i], margin_of(A[i], scaled(ff + rr)), BEST[i], lo)
                    KEEP[i] = keep
                    anyone |= keep
            if not anyone:
                continue
            for i in range(rays):
                if not KEEP[i]:
                    continue
                k = start + i
                if not SHARED_ORIGIN:
                    fx, fy, fz, C_j, K_j, S_j, C_margin = own_quantities(o, k, centers, radii, j)
                    E_j = extent(S_j)
                dx, dy, dz, a, norm_d, best = DX[i], DY[i], DZ[i], A[i], NORM[i], BEST[i]
                h = dx * fx + dy * fy + dz * fz
                disc = h * h - a * C_j
                margin = margin_of(a, K_j)
                if surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, norm_d, E_j, a, lo, best):
                    CHOSEN[i], OPEN[i] = j, False
                    continue
                if SHARED_ORIGIN:
                    near, far, settled = roots_shared(o, dx, dy, dz, centers, radii, F, j, j, lo)
                else:
                    near, far, settled = roots_own(o, k, dx, dy, dz, centers, radii, j)
                if not settled:
                    CHOSEN[i], SPARE[i] = unsettled(CHOSEN[i], SPARE[i], j)
                    OPEN[i] = CHOSEN[i] != UNSETTLED
                    continue
                t = near if near >= lo else far
                if better(t, j, lo, best, CHOSEN[i]):
                    BEST[i], CHOSEN[i], OPEN[i] = t, j, not hit_only
        for i in range(rays):
            index[start + i], deferred[start + i] = CHOSEN[i], SPARE[i]
            best_t[start + i] = BEST[i] if CHOSEN[i] >= 0 and not hit_only else W(np.inf)


@template(parallel=True)
def closest_sweep(o, d, centers, radii, t_min, t_max, hit_only):
    """From the shared origin, SWEEP rays at a time: sphere by sphere, the rejection tests for every ray of the
    block in one branch-free pass; only the rays they keep go through the roots, one by one."""
    prefer_512()
    n = d.shape[0]
    best_t, index, deferred, lo, hi, ranged = results(n, t_min, t_max)
    F = sphere_table(o, centers, radii)
    tasks = min((n + SWEEP - 1) // SWEEP, SWEEP_TASKS)
    for task in numba.prange(tasks):  # each task takes every tasks-th block, with its own buffers
        sweep_shared_task(o, d, centers, radii, F, best_t, index, deferred, lo, hi, ranged, hit_only, np.int64(task),
                          tasks)
    return best_t, index, deferred


@template(parallel=True)
def closest_own_origins(o, d, centers, radii, t_min, t_max, hit_only):
    """Rays with an origin each, SWEEP at a time as ``closest_sweep``, the sphere's quantities per ray."""
    prefer_512()
    n = d.shape[0]
    best_t, index, deferred, lo, hi, ranged = results(n, t_min, t_max)
    F = np.empty((0, COLUMNS), W)
    tasks = min((n + SWEEP - 1) // SWEEP, SWEEP_TASKS)
    for task in numba.prange(tasks):  # each task takes every tasks-th block, with its own buffers
        sweep_own_task(o, d, centers, radii, F, best_t, index, deferred, lo, hi, ranged, hit_only, np.int64(task),
                       tasks)
    return best_t, index, deferred

