"""The sphere test every closest-hit loop shares: the sphere table of a shared origin, the rejection tests, the
roots and the rule that accepts a root, so that every route gives brute force's hits.

Templates (kernels/template.py), bound per kernel. From a shared origin the per-sphere quantities are computed
once into a table (columns named below): f = o − c exact and c = ‖f‖² − r² precise (robust's ``sphere``
program). A sphere costs no square root when it certainly misses, its near root certainly lies beyond the best t
so far, or its far root certainly lies before t_min: tests on Δ with a margin a·MARGIN(‖f‖² + r²) ≥ its error.
A root counts where ``better`` accepts it, the one rule every route takes. Where robust's first program cannot
settle a pair's roots, a loop defers it (a ray's first such sphere) or leaves the ray UNSETTLED (its second), and
settle.py finishes them with the later tiers: the loops never compile those. A hit-only query stops at the first
sphere whose root in [t_min, t_max] is confirmed, or certain without the root: over [0, ∞) from signs alone, or a
root inside [t_min, t_max] by more than any tier's error, from Δ's tests mirrored (index is then some sphere hit).
"""

import math

import numba
import numpy as np

from ..kernels.robust.programs import HIGH, LOW
from ..kernels.simd import prefer_512
from ..kernels.template import template

TABLE_BLOCK = 2048  # spheres per parallel block of the sphere table
MARGIN = 2.0**-39  # relative error bound of Δ's rejection tests, times ‖f‖² + r²
EXTENT = 2.0**-45  # of h's sign test, times √(‖f‖² + r²)
FLOOR = 2.0**-1000  # the margins' absolute part: what underflow can cost (nothing in range: it rounds away)
SURE_GAP, TINY_GAP = 2.0**-20, 2.0**-140  # how far inside [lo, hi] a sure root lies: relative, absolute

# The sphere table: robust's sphere program's outputs (robust.SPHERE_ARGS, in order), then three derived columns.
F1, F1_LO, F2, F2_LO, F3, F3_LO, C_HI, C_LO, S_C, K, C, E = range(12)
COLUMNS = 12
UNSETTLED = -2  # the index a loop leaves for a ray with a second sphere whose roots its first program left unsettled

# Bound per kernel (template.bind): the generated module's programs and types, and the kernel's constants.
W = None
fast = middle = precise = scalar = sphere = sphere_lanes = hoisted = hoisted_near = None
ROBUST = UNIT = None


@template(inline="always")
def sphere_table(o, centers, radii):
    """Per sphere, from the shared origin o[0], its ``table_row``: rows in blocks of TABLE_BLOCK on Numba's
    threads, each block by ``table_block``."""
    m = centers.shape[0]
    F = np.empty((m, COLUMNS), W)
    rows, flat = F.reshape(-1), np.ascontiguousarray(centers).reshape(-1)
    for block in numba.prange((m + TABLE_BLOCK - 1) // TABLE_BLOCK):
        first, last = block * TABLE_BLOCK, min(m, block * TABLE_BLOCK + TABLE_BLOCK)
        table_block(o, flat[3 * first:3 * last], radii[first:last], rows[COLUMNS * first:COLUMNS * last])
    return F


@template(parallel=True)
def camera_table(o, centers, radii):
    """``sphere_table`` on its own: for a caller that keeps it across the queries from one origin."""
    return sphere_table(o, centers, radii)


@template()
def camera_table_block(o, centers, radii):
    """``camera_table`` of at most TABLE_BLOCK spheres: their one block on this thread, no parallel loop to
    compile."""
    F = np.empty((centers.shape[0], COLUMNS), W)
    table_block(o, np.ascontiguousarray(centers).reshape(-1), radii, F.reshape(-1))
    return F


@template()
def table_block(o, flat, radii, rows):
    """``table_row``'s row of each sphere j of the views given (from 0; centres as flat rows (3k,)) into
    rows[COLUMNS·j:COLUMNS·(j + 1)]: the sphere program inlined (``sphere_lanes``, the same as ``sphere``) and
    every stride a constant, so that the loop vectorises across spheres."""
    prefer_512()
    o1, o2, o3 = W(o[0, 0]), W(o[0, 1]), W(o[0, 2])
    for j in range(radii.shape[0]):
        c1, c2, c3, r = W(flat[3 * j]), W(flat[3 * j + 1]), W(flat[3 * j + 2]), W(radii[j])
        if ROBUST:
            values = row_values(sphere_lanes(o1, o2, o3, c1, c2, c3, r))
        else:
            values = row_values(plain_sphere(o1, o2, o3, c1, c2, c3, r))
        at = np.uint64(COLUMNS) * np.uint64(j)  # unsigned: no wraparound (a view of the row stops the vectoriser)
        for q in range(COLUMNS):
            rows[at + np.uint64(q)] = values[q]


@template(inline="always")
def table_row(o, centers, radii, j, F, row):
    """F[row] for sphere j from the shared origin o[0]: ``row_values`` of its sphere program's outputs."""
    o1, o2, o3 = W(o[0, 0]), W(o[0, 1]), W(o[0, 2])
    c1, c2, c3, r = W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2]), W(radii[j])
    if ROBUST:
        values = row_values(sphere(o1, o2, o3, c1, c2, c3, r))
    else:
        values = row_values(plain_sphere(o1, o2, o3, c1, c2, c3, r))
    for q in range(COLUMNS):
        F[row, q] = values[q]


@template(inline="always")
def plain_sphere(o1, o2, o3, c1, c2, c3, r):
    """The sphere program's outputs (robust.SPHERE_ARGS) for a plain method, in its working type alone: f = o − c
    and c = ‖f‖² − r², every low part 0."""
    fx, fy, fz = o1 - c1, o2 - c2, o3 - c3
    ff, rr = fx * fx + fy * fy + fz * fz, r * r
    return fx, W(0.0), fy, W(0.0), fz, W(0.0), ff - rr, W(0.0), ff + rr


@template(inline="always")
def row_values(out):
    """A sphere's table row from its sphere program's outputs (robust.SPHERE_ARGS, the columns F1 .. S_C), then
    K = scaled(S_c), C = c rounded, E = EXTENT·√S_c."""
    S = out[S_C]
    return (out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7], S, scaled(S), out[C_HI] + out[C_LO],
            extent(S))


@template(inline="always")
def scaled(S):
    """K = MARGIN·S, S = ‖f‖² + r²; inf where S is out of robust's range, so that no test rejects or confirms."""
    return W(MARGIN) * S if W(LOW) <= S <= W(HIGH) else W(np.inf)


@template(inline="always")
def margin_of(a, K):
    """The margin of Δ: robust's a·K plus what underflow can cost where a or K is tiny; 0 for a plain method."""
    if ROBUST:
        return (a + W(FLOOR)) * K + W(FLOOR)
    return W(0.0)


@template(inline="always")
def direction(d, i):
    """Ray i's direction in W and a = ‖d‖² (1 when declared unit)."""
    dx, dy, dz = W(d[i, 0]), W(d[i, 1]), W(d[i, 2])
    return dx, dy, dz, (W(1.0) if UNIT else dx * dx + dy * dy + dz * dz)


@template(inline="always")
def full_inputs(o, k, dx, dy, dz, centers, j, radii):
    """The program inputs of ray (o[k], d) and sphere j."""
    return (W(o[k, 0]), W(o[k, 1]), W(o[k, 2]), dx, dy, dz, W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2]),
            W(radii[j]))


@template(inline="always")
def roots_shared(o, dx, dy, dz, centers, radii, F, row, j, lo):
    """(t_near, t_far, settled) of a ray from the shared origin on sphere j, from its row F[row] of the table
    (robust: the near root alone when it is certain and ≥ lo; one division, no far root). Not settled where robust's
    first program flags the pair: the caller defers it."""
    if ROBUST:
        near = near_root(dx, dy, dz, F[row, F1], F[row, F1_LO], F[row, F2], F[row, F2_LO], F[row, F3], F[row, F3_LO],
                         F[row, C_HI], F[row, C_LO], F[row, S_C])
        if near[1] and near[0] >= lo:
            return near[0], near[0], True
        res = hoisted(dx, dy, dz, F[row, F1], F[row, F1_LO], F[row, F2], F[row, F2_LO], F[row, F3], F[row, F3_LO],
                      F[row, C_HI], F[row, C_LO], F[row, S_C])
        return res[0], res[1], res[2]
    x = full_inputs(o, 0, dx, dy, dz, centers, j, radii)
    res = scalar(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9])
    return res[0], res[1], True


@template()
def near_root(dx, dy, dz, f1, f1_lo, f2, f2_lo, f3, f3_lo, c_hi, c_lo, s_c):
    """``hoisted_near`` (t_near, certain) called, not inlined: a ray-by-ray loop compiles it once, not once per
    place it takes a root (the loops that take it across rays side by side inline it)."""
    return hoisted_near(dx, dy, dz, f1, f1_lo, f2, f2_lo, f3, f3_lo, c_hi, c_lo, s_c)


@template(inline="always")
def roots_own(o, k, dx, dy, dz, centers, radii, j):
    """(t_near, t_far, settled) of a ray from its own origin o[k] on sphere j, settled as in ``roots_shared``."""
    x = full_inputs(o, k, dx, dy, dz, centers, j, radii)
    if ROBUST:
        return first_roots(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9])
    res = scalar(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9])
    return res[0], res[1], True


@template(inline="always")
def lane_roots(ox, oy, oz, dx, dy, dz, centers, radii, j):
    """``roots_own``'s (t_near, t_far, settled) for a ray from (ox, oy, oz), already in W, inlined and branch-free
    (robust's first program, or a plain method's roots): a loop over a packet's rays takes them side by side."""
    cx, cy, cz, r = W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2]), W(radii[j])
    if ROBUST:
        res = fast(ox, oy, oz, dx, dy, dz, cx, cy, cz, r)
        return res[0], res[1], res[2]
    res = scalar(ox, oy, oz, dx, dy, dz, cx, cy, cz, r)
    return res[0], res[1], True


@template()
def first_roots(ox, oy, oz, dx, dy, dz, cx, cy, cz, r):
    """Robust's first program's (t_near, t_far, settled) called, not inlined: a ray-by-ray loop compiles it once."""
    res = fast(ox, oy, oz, dx, dy, dz, cx, cy, cz, r)
    return res[0], res[1], res[2]


@template(inline="always")
def unsettled(chosen, spare, j):
    """A ray's (chosen, spare) once its roots on sphere j are left unsettled: j deferred as its spare sphere, or,
    where it has one already, the ray UNSETTLED (its loop stops it; settle.py redoes it)."""
    return (UNSETTLED, spare) if spare >= 0 else (chosen, j)


@template()
def flagged_roots(x):
    """(t_near, t_far) of program inputs x whose first program's bound flagged them: robust's middle program, and
    where it still flags them the precise one, as the row loops take flagged lanes (called, not inlined)."""
    res = middle(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9])
    if not res[2]:
        res = precise(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9])
    return res[0], res[1]


@template(inline="always")
def own_quantities(o, k, centers, radii, j):
    """f = o[k] − c, c = ‖f‖² − r², K, S = ‖f‖² + r² (``extent`` of it is E) and the margin on c's sign, for a ray
    from its own origin."""
    return quantities_from(W(o[k, 0]), W(o[k, 1]), W(o[k, 2]), centers, radii, j)


@template(inline="always")
def quantities_from(ox, oy, oz, centers, radii, j):
    """``own_quantities`` of sphere j for a ray from (ox, oy, oz), already in W."""
    fx, fy, fz = ox - W(centers[j, 0]), oy - W(centers[j, 1]), oz - W(centers[j, 2])
    ff, rr = fx * fx + fy * fy + fz * fz, W(radii[j]) * W(radii[j])
    K_j = scaled(ff + rr)
    return fx, fy, fz, ff - rr, K_j, ff + rr, K_j


@template(inline="always")
def extent(S):
    """E = EXTENT·√S: what ``surely_hit`` reads; a loop that tests it only sometimes takes the root only then."""
    return W(EXTENT) * math.sqrt(S)


@template(inline="always")
def rejected(h, disc, a, margin, best, lo):
    """The sphere certainly gives no root in [lo, best]: Δ < 0, the near root beyond best, or the far before lo."""
    if disc < -margin:
        return True
    g = -h - a * best
    if g > 0 and g * g > disc + margin:
        return True
    g = a * lo + h
    return g > 0 and g * g > disc + margin


@template(inline="always")
def kept(open_, h, disc, a, margin, best, lo):
    """``not rejected(...)`` for an open ray, branch-free (so that it vectorises across rays)."""
    g, e = -h - a * best, a * lo + h
    return open_ & ~(disc < -margin) & ~((g > 0) & (g * g > disc + margin)) & ~((e > 0) & (e * e > disc + margin))


@template()
def surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, norm_d, E_j, a, lo, best):
    """A hit-only query may stop here: t_far > 0 certainly (the origin is inside, or the ray heads to the centre)
    over [0, ∞), or (robust) a root certainly inside [lo, best] (``root_inside``; a hit-only ray's best is its
    t_max while it searches). Branch-free, so that it vectorises across rays; a plain function that LLVM inlines, so
    that Numba types it once, not at each of the loops that inline it."""
    sure = ranged & (disc > margin) & ((C_j < -C_margin) | (h < -norm_d * E_j))
    if ROBUST:
        sure |= root_inside(disc, margin, h, a, lo, best)
    return hit_only & sure


@template()
def root_inside(disc, margin, h, a, lo, hi):
    """t_near or t_far certainly lies in [lo, hi] shrunk at each end by SURE_GAP of it and TINY_GAP, so that the
    root any tier of robust computes for it (within 2 ULP) lies in [lo, hi] too: the tests of ``kept`` mirrored,
    on Δ with its margin. Branch-free; a plain function that LLVM inlines."""
    inner_lo = lo * (W(1.0 + SURE_GAP) if lo > 0 else W(1.0 - SURE_GAP)) + W(TINY_GAP)
    inner_hi = hi * (W(1.0 - SURE_GAP) if hi > 0 else W(1.0 + SURE_GAP)) - W(TINY_GAP)
    e, g = a * inner_lo + h, a * inner_hi + h  # t_near ≥ inner_lo: e < 0, e² > Δ; t_far ≤ inner_hi: g > 0, g² > Δ
    near_after_lo, far_before_hi = (e < 0) & (e * e > disc + margin), (g > 0) & (g * g > disc + margin)
    near_before_hi, far_after_lo = (g > 0) | (g * g < disc - margin), (e < 0) | (e * e < disc - margin)
    return (disc > margin) & ((near_after_lo & near_before_hi) | (far_after_lo & far_before_hi))


@template()
def better(t, j, lo, best, chosen):
    """Whether root t of sphere j is the closest hit so far: in [lo, best], and before best or, at the same t, of a
    lower index than ``chosen`` (or none chosen, −1), so that the hit is brute force's in whatever order the
    spheres come. Branch-free, so that it vectorises across rays; a plain function that LLVM inlines."""
    return (t >= lo) & (t <= best) & ((chosen < 0) | (t < best) | (j < chosen))


@template(inline="always")
def bound_of(bounds, i):
    """Ray i's bound from a per-ray bound array: bounds[i], or bounds[0] when one (shape (1,)) serves every ray."""
    return bounds[min(i, bounds.shape[0] - 1)]


@template(inline="always")
def results(n, t_min, t_max):
    """best_t (in W: settle.py compares it exactly), index and deferred, which every loop writes for every ray (∞ where
    it has no hit or a hit-only query; the sphere whose roots it deferred, else −1), lo, hi and whether [lo, hi] is
    [0, ∞). Allocated, not filled: a fill in a parallel loop is a parallel region of its own to compile."""
    lo, hi = W(t_min), W(t_max)
    return (np.empty(n, W), np.empty(n, np.int64), np.empty(n, np.int64), lo, hi,
            lo == 0 and hi == np.inf)
