"""A block of rays' quantities for the walk through a bvh Tree (walk.py), computed side by side before any ray walks:
its direction and bounds, the float32 step's 1/d, o·(1/d), widening and bounds (slab_lanes.py), whether the step
takes the ray, and which spheres outside the tree (the huge ones) it may hit.

Templates (kernels/template.py), bound per kernel with walk.py. Each loop stores rows of one array per quantity,
branch-free, so that it vectorises across the block's rays: a ray alone would take the same arithmetic one lane at
a time. A huge sphere is marked rejected (``huge_marks``, for the rays that walk alone) only where ``kept`` rejects it
within [t_min, t_max], which holds for any smaller best t too, so skipping it changes no ray's hit."""

import math

import numpy as np

from ...kernels.template import template
from ..float_keys import down32
from ..prefetch import prefetch_span
from ..sphere_test import kept, margin_of, quantities_from
from .slab_lanes import lane_widening, takes_lanes

WALK_BLOCK = 64  # rays per block: neighbours in a batch (a bounce from each pixel) share the nodes they read
SETUP_ROWS, SINGLE_ROWS = 11, 8  # rows of a block's setup (``block_setup``) in W and in float32, WALK_BLOCK long each
DX, DY, DZ, A, LO, HI, NORM, CODE, OX, OY, OZ = (WALK_BLOCK * row for row in range(SETUP_ROWS))  # where each W row
# starts: d, a = ‖d‖², lo, hi, √a, the code and o
IX, IY, IZ, QX, QY, QZ, WIDEN, LO32 = (WALK_BLOCK * row for row in range(SINGLE_ROWS))  # and each float32 row: the
# float32 step's 1/d, o·(1/d), widening and lo
TAKEN, RANGED = 1, 1 << 4  # the code's bits: the float32 step takes the ray, [lo, hi] is [0, ∞); bits 1-3: its
# 1/d is negative in x, y, z
MARKED = 63  # huge spheres whose rejection ``huge_marks`` marks (a later one is always tested)

# Bound per kernel (template.bind): the generated module's types and constants.
W = UNIT = None


@template(inline="always")
def near_rows(code):
    """The rows of the planes a ray enters a box by per axis (0 or 3, 1 or 4, 2 or 5), from ``block_setup``'s
    code: the far one where its 1/d is negative."""
    return 3 * ((code >> 1) & 1), 1 + 3 * ((code >> 2) & 1), 2 + 3 * ((code >> 3) & 1)


@template(inline="always")
def bound_rows(bounds, start, count, rows, row):
    """rows[row + k] = ray start + k's bound for k < count (``bound_of``), in a loop per shape that vectorises."""
    if bounds.shape[0] == 1:
        for k in range(count):
            rows[row + k] = bounds[0]
    else:
        for k in range(count):  # unsigned: no wraparound, so the loads vectorise, not gather
            rows[row + k] = bounds[np.uint64(start + k)]


@template(inline="always")
def prefetch_block(flat_o, flat_d, t_min, t_max, start, end):
    """Asks for the cache lines that ``block_setup`` reads for rays start .. end − 1 (none where start ≥ end): a
    task's next block, while it walks this one."""
    if start < end:
        prefetch_span(flat_o, 3 * start, 3 * end)
        prefetch_span(flat_d, 3 * start, 3 * end)
        if t_min.shape[0] > 1:
            prefetch_span(t_min, start, end)
        if t_max.shape[0] > 1:
            prefetch_span(t_max, start, end)


@template(inline="always")
def set_up_block(flat_o, flat_d, t_min, t_max, hit_only, planes_fit, block, stop, rows, single):
    """Block ``block`` of a run of blocks that ends before ``stop``: (start, end) of its rays, set up by
    ``block_setup``, with the run's next block's cache lines asked for (``prefetch_block``)."""
    n = flat_d.shape[0] // 3
    start, end = block * WALK_BLOCK, min(n, block * WALK_BLOCK + WALK_BLOCK)
    block_setup(flat_o, flat_d, t_min, t_max, hit_only, planes_fit, start, end, rows, single)
    prefetch_block(flat_o, flat_d, t_min, t_max, end, min(n, end + WALK_BLOCK) if block + 1 < stop else end)
    return start, end


@template(_nrt=False)
def block_setup(flat_o, flat_d, t_min, t_max, hit_only, planes_fit, start, end, rows, single):
    """Rays start .. end − 1 (at most WALK_BLOCK; origins and directions as flat rows (3N,)) as the walk reads
    them, ray k − start at k of each WALK_BLOCK-long row (flat arrays, so that rows lie a constant apart): in
    ``rows``, d, a = ‖d‖², lo, hi, √a where a hit-only ray's bound is [0, ∞) (NORM) and the code (TAKEN where the
    tree's planes fit the step, ``planes_fit``, and it takes the ray; RANGED; 1/d's signs) and o, each exact in W; in
    ``single``, the float32 step's 1/d, o·(1/d), widening and lo rounded down. Branch-free, so that the loops
    vectorise; without Numba's reference counting (its caller holds every array)."""
    count = end - start
    bound_rows(t_min, start, count, rows, LO)
    bound_rows(t_max, start, count, rows, HI)
    for k in range(count):
        at = np.uint64(3) * np.uint64(start + k)  # unsigned, constant strides: the loads vectorise
        dx, dy, dz = W(flat_d[at]), W(flat_d[at + np.uint64(1)]), W(flat_d[at + np.uint64(2)])
        a = W(1.0) if UNIT else dx * dx + dy * dy + dz * dz
        lo, hi = rows[LO + k], rows[HI + k]
        ranged = (lo == 0) & (hi == np.inf)
        origin = np.float64(flat_o[at]), np.float64(flat_o[at + np.uint64(1)]), np.float64(flat_o[at + np.uint64(2)])
        near = np.float32(origin[0]), np.float32(origin[1]), np.float32(origin[2])
        inverse = np.float32(1.0) / np.float32(dx), np.float32(1.0) / np.float32(dy), np.float32(1.0) / np.float32(dz)
        offset = near[0] * inverse[0], near[1] * inverse[1], near[2] * inverse[2]
        taken = planes_fit & (lo >= 0) & takes_lanes(near, inverse)
        rows[DX + k], rows[DY + k], rows[DZ + k], rows[A + k] = dx, dy, dz, a
        rows[OX + k], rows[OY + k], rows[OZ + k] = W(origin[0]), W(origin[1]), W(origin[2])
        rows[NORM + k] = math.sqrt(a) if hit_only & ranged else W(0.0)
        single[IX + k], single[IY + k], single[IZ + k] = inverse
        single[QX + k], single[QY + k], single[QZ + k] = offset
        single[WIDEN + k] = lane_widening(origin, near, inverse, offset)
        single[LO32 + k] = down32(lo)
        rows[CODE + k] = W((TAKEN if taken else 0) | (RANGED if ranged else 0) | (2 if inverse[0] < 0 else 0)
                          | (4 if inverse[1] < 0 else 0) | (8 if inverse[2] < 0 else 0))


@template(_nrt=False)
def huge_marks(rows, centers, radii, huge, count, marks):
    """marks[k] for the block's first ``count`` rays (``block_setup``'s rows): bit p set for each huge sphere p <
    MARKED that ``kept`` keeps. Branch-free, so that the loops vectorise; without Numba's reference counting (its
    caller holds every array)."""
    for k in range(count):
        marks[k] = 0
    for p in range(min(huge.shape[0], MARKED)):
        j, bit = huge[p], 1 << p
        for k in range(count):
            fx, fy, fz, C_j, K_j, _, _ = quantities_from(rows[OX + k], rows[OY + k], rows[OZ + k], centers, radii, j)
            a = rows[A + k]
            h = rows[DX + k] * fx + rows[DY + k] * fy + rows[DZ + k] * fz
            keep = kept(True, h, h * h - a * C_j, a, margin_of(a, K_j), rows[HI + k], rows[LO + k])
            marks[k] |= bit if keep else 0
