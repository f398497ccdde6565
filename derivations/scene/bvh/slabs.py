"""The slab tests of a packet of rays from a shared origin against a node's boxes (bvh/build.py's layout), in float32
on planes offset once per query, nearest entry first.

Templates (kernels/template.py), bound per kernel with traverse.py, which walks the tree with them (walk.py takes
``inverse``, SLACK and the selects too). PACKET rays side by side in SIMD lanes; every
interval is widened past the test's roundings, so a box a ray enters before its best t is never missed (a box only
grows).
"""

import numba
import numpy as np

from ...kernels.template import template
from ..float_keys import LARGEST32, SMALLEST, down32, key, key32, up32, value
from ..sphere_test import TABLE_BLOCK
from .build import WIDE

PACKET = 16  # rays that walk the tree together, one SIMD lane each
SLACK = 2.0**-40  # relative widening of a box's [enter, leave]: the slab test's rounding stays inside it
SLACK32 = 2.0**-20  # the same for the float32 slab test from a shared origin
NEAR32 = 2.0**-60  # a shared origin's float32 plane offsets are moved outwards out of (−NEAR32, NEAR32) ...
FAR32 = 2.0**60  # ... and into [−FAR32, FAR32] or to ±inf, so their product with a 1/d in
INVERSE32 = 2.0**-64, 2.0**64  # this range is a normal float32; a ray with a 1/d outside it tests every sphere
PARALLEL = 1e300  # the inverse of a zero direction component: finite, so 0 · it is 0, never NaN


@template(inline="always")
def lower(x, y):
    """min(x, y) as one select (no NaN handling: none arises)."""
    return x if x < y else y


@template(inline="always")
def upper(x, y):
    """max(x, y) as one select."""
    return x if x > y else y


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
def farthest_best(BEST, OPEN):
    """The largest best t of the rays still searching (−inf when none is): no box beyond it is entered."""
    farthest = SMALLEST
    for i in range(PACKET):
        k = key(np.float64(BEST[i])) if OPEN[i] else SMALLEST
        farthest = k if k > farthest else farthest
    return value(farthest)


@template(inline="always")
def push(stack, held, entry, base, top, node, spheres, t):
    """(node, its spheres, its entry t) pushed on the stack above ``base``, entries kept farthest first so that the
    nearest is taken next; the new top."""
    p = top
    while p > base and entry[p - 1] < t:
        stack[p], held[p], entry[p] = stack[p - 1], held[p - 1], entry[p - 1]
        p -= 1
    stack[p], held[p], entry[p] = node, spheres, t
    return top + 1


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
