"""The closest hit through a bvh Tree (build.py), rays traced in packets: front to back, each ray's best t shrinking as
it hits.

A template (kernels/template.py), bound per kernel beside the brute force's loops, whose sphere test
(sphere_test.py) it shares: the same rejection tests, roots and programs, so a ray's closest hit is the brute
force's (ties between spheres at the same t go to the lower index, as brute force gives them). PACKET rays walk the
tree together: a node's boxes are tested slot by slot, each against every ray of the packet side by side in SIMD
lanes; a box is entered when one of the rays still searching enters it before its own best t, and the boxes are
taken nearest entry first. From a shared origin every box's plane offsets are computed once per query
(``shared_planes``), in float32 and widened past the test's roundings, so a slab costs a ray two float32 multiplies
and a node's slots are tested before any is pushed; the sphere table too, unless the scene has more spheres than the
query's packets can use (ROWS_PER_PACKET each): then a row is computed where a packet tests its sphere. A leaf's
spheres (and first the huge spheres outside the tree) get the rejection tests for all the packet's rays at once, the
roots only for the rays they keep (a ray whose 1/d overflows, from a float64 subnormal component, would meet 0 · inf
on a box's plane, and from a shared origin one whose 1/d lies outside INVERSE32 could leave the float32 range: such
a ray tests every sphere instead). Packets are dealt to TASKS parallel tasks in turn (a thread's share of an image
is spread over all of it, so sky and ground even out); each ray's answer depends on that ray alone."""

import math

import numba
import numpy as np

from ...kernels.simd import prefer_512
from ...kernels.template import template
from ..float_keys import LARGEST, LARGEST32, SMALLEST, down32, key, key32, up32, value, value32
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
    TABLE_BLOCK,
    C,
    E,
    K,
    direction,
    kept,
    margin_of,
    own_quantities,
    results,
    roots_own,
    roots_shared,
    scaled,
    sphere_table,
    surely_hit,
    table_row,
)
from .build import WIDE

PACKET = 16  # rays that walk the tree together, one SIMD lane each
TASKS = 256  # parallel tasks, each taking every TASKS-th packet
SLACK = 2.0**-40  # relative widening of a box's [enter, leave]: the slab test's rounding stays inside it
SLACK32 = 2.0**-20  # the same for the float32 slab test from a shared origin
NEAR32 = 2.0**-60  # a shared origin's float32 plane offsets are moved outwards out of (−NEAR32, NEAR32) ...
FAR32 = 2.0**60  # ... and into [−FAR32, FAR32] or to ±inf, so their product with a 1/d in
INVERSE32 = 2.0**-64, 2.0**64  # this range is a normal float32; a ray with a 1/d outside it tests every sphere
FLOAT32_MAX = 3.4028234663852886e38
PARALLEL = 1e300  # the inverse of a zero direction component: finite, so 0 · it is 0, never NaN

# Bound per kernel (template.bind): the generated module's types, constants and programs.
W = ROBUST = hoisted_near = None


@template(inline="always")
def lower(x, y):
    """min(x, y) as one select (no NaN handling: none arises)."""
    return x if x < y else y


@template(inline="always")
def upper(x, y):
    """max(x, y) as one select."""
    return x if x > y else y


@template(inline="always")
def slab(low, high, origin, inverse_d):
    """[enter, leave] of a ray on one axis's slab [low, high] (float64; either sign of d)."""
    t1, t2 = (low - origin) * inverse_d, (high - origin) * inverse_d
    return lower(t1, t2), upper(t1, t2)


@template(inline="always")
def planes(low, high, origin):
    """A shared origin's offsets to one axis's slab planes as float32: low − origin moved down and high − origin up
    by SLACK32 of itself, then kept out of (−NEAR32, NEAR32) and within ±FAR32 by moving them outwards (past FAR32
    to ±inf), rounded outwards. Times a ray's float32 1/d within INVERSE32 (or inf for d = 0) they give its slab
    interval, a normal float32 and already widened past the roundings of 1/d and the product, whichever the sign
    of d, for two multiplies; the box only grows."""
    a, b = low - origin, high - origin
    a, b = a - abs(a) * SLACK32, b + abs(b) * SLACK32
    a = -NEAR32 if abs(a) < NEAR32 else (-np.inf if a < -FAR32 else min(a, FAR32))
    b = NEAR32 if abs(b) < NEAR32 else (np.inf if b > FAR32 else max(b, -FAR32))
    return down32(a), up32(b)


@template(inline="always")
def shared_planes(o, bounds):
    """Every slot's ``planes`` from the shared origin o[0], (nodes, 6, WIDE) in float32 as bounds is laid out:
    the whole tree in one pass, nodes in blocks on Numba's threads (an empty slot's are NaN: never read)."""
    nodes = bounds.shape[0]
    out = np.empty((nodes, 6, WIDE), np.float32)
    for block in numba.prange((nodes + TABLE_BLOCK - 1) // TABLE_BLOCK):
        for n in range(block * TABLE_BLOCK, min(nodes, block * TABLE_BLOCK + TABLE_BLOCK)):
            for k in range(3):
                origin = np.float64(o[0, k])
                for s in range(WIDE):
                    low, high = np.float64(bounds[n, k, s]), np.float64(bounds[n, k + 3, s])
                    if low != low:
                        out[n, k, s] = out[n, k + 3, s] = np.float32(np.nan)
                    else:
                        out[n, k, s], out[n, k + 3, s] = planes(low, high, origin)
    return out


@template(inline="always")
def entering_shared(planes_, node, signs, IX, IY, IZ, LIMIT, lo, KEYS):
    """KEYS[s]: the nearest entry into slot s's box of ``node`` of the packet's rays from the shared origin that
    enter it within [lo, LIMIT] (a ray's best t rounded up; −inf once it stops searching), as a float_keys key32:
    LARGEST32 when none does. A slab test in float32 on the slots' ``shared_planes``, the 16 lanes in one AVX-512
    register; when the packet's rays agree on the sign of 1/d per axis (``signs``, as ``agreed`` gives them)
    each axis's entry and exit planes are known, not chosen per ray. An empty slot's key is never read."""
    for s in range(WIDE):
        nearest = LARGEST32
        if signs:
            nx = planes_[node, 3 - 3 * (signs & 1), s]
            ny = planes_[node, 4 - 3 * ((signs >> 1) & 1), s]
            nz = planes_[node, 5 - 3 * ((signs >> 2) & 1), s]
            fx = planes_[node, 3 * (signs & 1), s]
            fy = planes_[node, 1 + 3 * ((signs >> 1) & 1), s]
            fz = planes_[node, 2 + 3 * ((signs >> 2) & 1), s]
            for i in range(PACKET):
                enter = upper(upper(upper(nx * IX[i], ny * IY[i]), nz * IZ[i]), lo)
                leave = lower(lower(lower(fx * IX[i], fy * IY[i]), fz * IZ[i]), LIMIT[i])
                k = key32(enter) if enter <= leave else LARGEST32
                nearest = k if k < nearest else nearest
        else:
            ax, ay, az = planes_[node, 0, s], planes_[node, 1, s], planes_[node, 2, s]
            bx, by, bz = planes_[node, 3, s], planes_[node, 4, s], planes_[node, 5, s]
            for i in range(PACKET):
                e1, l1 = lower(ax * IX[i], bx * IX[i]), upper(ax * IX[i], bx * IX[i])
                e2, l2 = lower(ay * IY[i], by * IY[i]), upper(ay * IY[i], by * IY[i])
                e3, l3 = lower(az * IZ[i], bz * IZ[i]), upper(az * IZ[i], bz * IZ[i])
                enter = upper(upper(upper(e1, e2), e3), lo)
                leave = lower(lower(lower(l1, l2), l3), LIMIT[i])
                k = key32(enter) if enter <= leave else LARGEST32
                nearest = k if k < nearest else nearest
        KEYS[s] = nearest


@template(inline="always")
def agreed(IX, IY, IZ, OPEN):
    """Bits 1, 2, 4 set for the axes x, y, z on which every searching ray's 1/d is ≥ 0 and 8 when each axis is
    agreed on (all ≥ 0 or all < 0); 0 when some axis is not (or no ray searches)."""
    plus, minus = 0, 0
    for i in range(PACKET):
        if OPEN[i]:
            plus |= (1 if IX[i] >= 0 else 0) | (2 if IY[i] >= 0 else 0) | (4 if IZ[i] >= 0 else 0)
            minus |= (1 if IX[i] < 0 else 0) | (2 if IY[i] < 0 else 0) | (4 if IZ[i] < 0 else 0)
    return plus | 8 if plus ^ minus == 7 else 0


@template(inline="always")
def limits(BEST, OPEN, LIMIT):
    """LIMIT[i]: ray i's best t rounded up to float32 while it searches, −inf once it stops."""
    for i in range(PACKET):
        LIMIT[i] = up32(np.float64(BEST[i])) if OPEN[i] else np.float32(-np.inf)


@template(inline="always")
def entering_own(bounds, node, s, OX, OY, OZ, IX, IY, IZ, BEST, OPEN, lo):
    """The nearest entry into slot s's box of ``node`` of the rays (an origin each) still searching that enter it
    within [lo, their best t], as a float_keys key: LARGEST when none does. A slab test in float64 widened by
    SLACK, branch-free across the packet's lanes."""
    ax, ay, az = np.float64(bounds[node, 0, s]), np.float64(bounds[node, 1, s]), np.float64(bounds[node, 2, s])
    bx, by, bz = np.float64(bounds[node, 3, s]), np.float64(bounds[node, 4, s]), np.float64(bounds[node, 5, s])
    nearest = LARGEST
    for i in range(PACKET):
        e1, l1 = slab(ax, bx, OX[i], IX[i])
        e2, l2 = slab(ay, by, OY[i], IY[i])
        e3, l3 = slab(az, bz, OZ[i], IZ[i])
        enter, leave = upper(upper(e1, e2), e3), lower(lower(l1, l2), l3)
        enter, leave = enter - abs(enter) * SLACK, leave + abs(leave) * SLACK
        inside = OPEN[i] & (enter <= leave) & (enter <= np.float64(BEST[i])) & (leave >= lo)
        k = key(enter) if inside else LARGEST
        nearest = k if k < nearest else nearest
    return nearest


@template(inline="always")
def farthest_best(BEST, OPEN):
    """The largest best t of the rays still searching (−inf when none is): no box beyond it is entered."""
    farthest = SMALLEST
    for i in range(PACKET):
        k = key(np.float64(BEST[i])) if OPEN[i] else SMALLEST
        farthest = k if k > farthest else farthest
    return value(farthest)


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
            sure = keep & surely_hit(hit_only, ranged, disc, margin, C_j, W(0.0), h, NORM[i], E_j)
            near, certain = hoisted_near(DX[i], DY[i], DZ[i], F[row, F1], F[row, F1_LO], F[row, F2], F[row, F2_LO],
                                         F[row, F3], F[row, F3_LO], F[row, C_HI], F[row, C_LO], F[row, S_C])
            found = keep & ~sure & certain & (near >= lo)
            better = found & (near <= BEST[i]) & ((CHOSEN[i] < 0) | (near < BEST[i]) | (j < CHOSEN[i]))
            BEST[i] = near if better else BEST[i]
            CHOSEN[i] = j if better | sure else CHOSEN[i]
            OPEN[i] = OPEN[i] & ~sure & ~(better & hit_only)
            keep = keep & ~sure & ~found
        KEEP[i] = keep
        anyone |= keep
    return anyone


@template(inline="always")
def sphere_for_packet(o, shared, F, ROW, lazy, centers, radii, j, start, DX, DY, DZ, A, NORM, OX, OY, OZ, BEST,
                      CHOSEN, OPEN, KEEP, lo, ranged, hit_only):
    """Sphere j for the packet's searching rays: the rejection tests side by side, then the roots ray by ray for
    those they keep, as brute force takes them (a tie in t goes to the lower index). From a shared origin the
    sphere's row is F[j], or (lazy) computed here into ROW[0]."""
    anyone = False
    if shared:
        if lazy:
            table_row(o, centers, radii, j, ROW, 0)
            F, row = ROW, 0
        else:
            row = j
        anyone = settled_shared(F, row, j, DX, DY, DZ, A, NORM, BEST, CHOSEN, OPEN, KEEP, lo, ranged, hit_only)
    else:
        cx, cy, cz = W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2])
        rr = W(radii[j]) * W(radii[j])
        for i in range(PACKET):
            fx, fy, fz = OX[i] - cx, OY[i] - cy, OZ[i] - cz
            ff = fx * fx + fy * fy + fz * fz
            h = DX[i] * fx + DY[i] * fy + DZ[i] * fz
            keep = kept(OPEN[i], h, h * h - A[i] * (ff - rr), A[i], margin_of(A[i], scaled(ff + rr)), BEST[i], lo)
            KEEP[i] = keep
            anyone |= keep
    if not anyone:
        return
    for i in range(PACKET):
        if not KEEP[i]:
            continue
        k = 0 if shared else start + i
        if shared:
            fx, fy, fz, C_j, K_j, E_j = F[row, F1], F[row, F2], F[row, F3], F[row, C], F[row, K], F[row, E]
            C_margin = W(0.0) if ROBUST else K_j
        else:
            fx, fy, fz, C_j, K_j, E_j, C_margin = own_quantities(o, k, centers, radii, j)
        dx, dy, dz, a, best = DX[i], DY[i], DZ[i], A[i], BEST[i]
        h = dx * fx + dy * fy + dz * fz
        disc = h * h - a * C_j
        margin = margin_of(a, K_j)
        if surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, NORM[i], E_j):
            CHOSEN[i], OPEN[i] = j, False
            continue
        if shared:
            near, far = roots_shared(o, dx, dy, dz, centers, radii, F, row, j, lo)
        else:
            near, far = roots_own(o, k, dx, dy, dz, centers, radii, j)
        t = near if near >= lo else far
        if t >= lo and t <= best and (CHOSEN[i] < 0 or t < best or j < CHOSEN[i]):
            BEST[i], CHOSEN[i], OPEN[i] = t, j, not hit_only


@template(inline="always")
def inverse(x):
    """1/x in float64, PARALLEL for x = 0."""
    x = np.float64(x)
    return 1.0 / x if x != 0 else PARALLEL


@template(inline="always")
def inverse32(x, inverse_x):
    """1/x in float32 from its float64 inverse_x, +inf for x = 0, and whether it is one the float32 slab test
    takes (x = 0 or inverse_x within INVERSE32)."""
    if x == 0:
        return np.float32(np.inf), True
    return np.float32(inverse_x), INVERSE32[0] <= abs(inverse_x) <= INVERSE32[1]


@template(inline="always")
def scratch(depth):
    """One task's arrays for ``trace``, allocated where Numba counts references (``trace`` runs without): the node
    stack and entries, the packet's lanes (W, float64, float32, chosen spheres, flags), slot keys, a table row."""
    size = depth * (WIDE - 1) + 2
    return (np.empty((2, size), np.int64), np.empty(size, np.float64), np.empty((9, PACKET), W),
            np.empty((6, PACKET), np.float64), np.empty((4, PACKET), np.float32), np.empty(PACKET, np.int64),
            np.empty((3, PACKET), np.bool_), np.empty(WIDE, np.int32), np.empty((1, COLUMNS), W))


@template(inline="always")
def trace(o, d, centers, radii, F, lazy, shared, lo, hi, ranged, hit_only, bounds, child, count, order, huge, work,
          task, tasks, best_t, index):
    """One parallel task of ``closest_bvh``: every tasks-th packet of rays from packet ``task``, in the arrays of
    ``work`` (``scratch``)."""
    n = d.shape[0]
    packets = (n + PACKET - 1) // PACKET
    nodes, entry, RAYS, RAYS64, RAYS32, CHOSEN, FLAGS, KEYS, ROW = work
    stack, held = nodes[0], nodes[1]
    DX, DY, DZ, A, NORM, BEST = RAYS[0], RAYS[1], RAYS[2], RAYS[3], RAYS[4], RAYS[5]
    OX, OY, OZ = RAYS[6], RAYS[7], RAYS[8]
    IX, IY, IZ, PX, PY, PZ = RAYS64[0], RAYS64[1], RAYS64[2], RAYS64[3], RAYS64[4], RAYS64[5]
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
            BEST[i], CHOSEN[i], OPEN[i] = hi, -1, i < rays
            if shared:  # the origin is o[0]; only the float32 1/d is read
                (JX[i], x), (JY[i], y), (JZ[i], z) = (inverse32(DX[i], inverse(DX[i])),
                                                      inverse32(DY[i], inverse(DY[i])),
                                                      inverse32(DZ[i], inverse(DZ[i])))
                SOLO[i] = OPEN[i] & ~(x & y & z)
            else:
                OX[i], OY[i], OZ[i] = W(o[ray, 0]), W(o[ray, 1]), W(o[ray, 2])
                PX[i], PY[i], PZ[i] = np.float64(o[ray, 0]), np.float64(o[ray, 1]), np.float64(o[ray, 2])
                IX[i], IY[i], IZ[i] = inverse(DX[i]), inverse(DY[i]), inverse(DZ[i])
                SOLO[i] = OPEN[i] & ((abs(IX[i]) == np.inf) | (abs(IY[i]) == np.inf) | (abs(IZ[i]) == np.inf))
            OPEN[i] &= ~SOLO[i]
            alone |= SOLO[i]
        for q in range(huge.shape[0]):
            sphere_for_packet(o, shared, F, ROW, lazy, centers, radii, huge[q], start, DX, DY, DZ, A, NORM, OX, OY, OZ,
                              BEST, CHOSEN, OPEN, KEEP, lo, ranged, hit_only)
        farthest = farthest_best(BEST, OPEN)
        if shared:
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
                    sphere_for_packet(o, shared, F, ROW, lazy, centers, radii, order[p], start, DX, DY, DZ, A, NORM,
                                      OX, OY, OZ, BEST, CHOSEN, OPEN, KEEP, lo, ranged, hit_only)
                farthest = farthest_best(BEST, OPEN)
                if shared:
                    limits(BEST, OPEN, LIMIT)
                continue
            if shared:  # every slot first, their tests overlapping
                entering_shared(bounds, node, signs, JX, JY, JZ, LIMIT, lo32, KEYS)
            base = top
            for s in range(WIDE):  # the slots entered, pushed farthest first: the nearest is taken next
                if child[node, s] < 0:
                    break
                if shared:
                    if KEYS[s] == LARGEST32:
                        continue
                    t = np.float64(value32(KEYS[s]))
                else:
                    nearest = entering_own(bounds, node, s, PX, PY, PZ, IX, IY, IZ, BEST, OPEN, lo)
                    if nearest == LARGEST:
                        continue
                    t = value(nearest)
                p = top
                while p > base and entry[p - 1] < t:
                    stack[p], held[p], entry[p] = stack[p - 1], held[p - 1], entry[p - 1]
                    p -= 1
                stack[p], held[p], entry[p] = child[node, s], count[node, s], t
                top += 1
        if alone:  # rays whose 1/d overflowed (a float64 subnormal component), or from a shared origin is outside
            # INVERSE32: no slab test, every sphere
            for i in range(PACKET):
                OPEN[i] = SOLO[i]
            for j in range(centers.shape[0]):
                sphere_for_packet(o, shared, F, ROW, lazy, centers, radii, j, start, DX, DY, DZ, A, NORM, OX, OY, OZ,
                                  BEST, CHOSEN, OPEN, KEEP, lo, ranged, hit_only)
        for i in range(rays):
            index[start + i] = CHOSEN[i]
            if CHOSEN[i] >= 0 and not hit_only:
                best_t[start + i] = BEST[i]


@template(_nrt=False)
def trace_shared(o, d, centers, radii, F, lazy, lo, hi, ranged, hit_only, bounds, child, count, order, huge, work,
                 task, tasks, best_t, index):
    """``trace`` for rays from one shared origin (its branches on ``shared`` compiled away), without Numba's reference
    counting: its caller holds every array, and each inlined call would count each array twice, atomically."""
    prefer_512()
    trace(o, d, centers, radii, F, lazy, True, lo, hi, ranged, hit_only, bounds, child, count, order, huge, work,
          task, tasks, best_t, index)


@template(_nrt=False)
def trace_own(o, d, centers, radii, F, lo, hi, ranged, hit_only, bounds, child, count, order, huge, work, task,
              tasks, best_t, index):
    """``trace`` for rays with an origin each, as ``trace_shared`` is compiled."""
    prefer_512()
    trace(o, d, centers, radii, F, False, False, lo, hi, ranged, hit_only, bounds, child, count, order, huge, work,
          task, tasks, best_t, index)


@template(parallel=True)
def closest_bvh(o, d, centers, radii, t_min, t_max, hit_only, bounds, child, count, order, huge, depth):
    """(best_t, index) per ray through the tree (bvh.Tree's arrays), the huge spheres first; packets of rays dealt
    to TASKS tasks on Numba's threads."""
    n = d.shape[0]
    shared = o.shape[0] == 1
    best_t, index, lo, hi, ranged = results(n, t_min, t_max)
    packets = (n + PACKET - 1) // PACKET
    lazy = shared and centers.shape[0] > ROWS_PER_PACKET * packets
    if shared:
        F = np.empty((0, COLUMNS), W) if lazy else sphere_table(o, centers, radii)
        planes_ = shared_planes(o, bounds)
    else:
        F, planes_ = np.empty((0, COLUMNS), W), np.empty((0, 6, WIDE), np.float32)
    tasks = min(packets, TASKS)
    for task in numba.prange(tasks):
        work = scratch(depth)
        if shared:
            trace_shared(o, d, centers, radii, F, lazy, lo, hi, ranged, hit_only, planes_, child, count, order, huge,
                         work, task, tasks, best_t, index)
        else:
            trace_own(o, d, centers, radii, F, lo, hi, ranged, hit_only, bounds, child, count, order, huge, work,
                      task, tasks, best_t, index)
    return best_t, index
