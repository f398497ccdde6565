"""A bounding-volume hierarchy over spheres: a binary tree built in Numba by binned SAH, collapsed into WIDE-way nodes.

``Tree.build(centers, radii)``: each sphere's box is c ± r widened by a relative 2⁻⁴⁰ (so it holds the sphere
whatever the rounding); huge spheres (radius above HUGE times the median, such as a ground sphere of radius 1000
beside spheres of 0.2) stay out of the tree, in ``huge``, tested by every ray: in a box they would cover the
whole scene. The binary tree is collapsed top-down (a node's largest inner child is replaced by its two children
until it has WIDE), so a ray tests a node's children's boxes side by side, one per SIMD lane: node n's slot s
holds a box ``bounds[n, :, s]`` (lo xyz, hi xyz, float32 rounded outwards) and either a leaf, the spheres
``order[child:child + count]`` (count > 0), or the inner node ``child`` (count = 0); an empty slot (child −1)
has an inside-out box that no ray enters. Node 0 is the root.
"""

from dataclasses import dataclass

import numba
import numpy as np

BINS = 16  # candidate split planes per axis: SAH cost at BINS − 1 bin boundaries
LEAF = 1  # spheres at most in a leaf that SAH would still split
MAX_LEAF = 4  # a leaf of up to this many spheres is kept when splitting costs more than testing them
TRAVERSAL = 1.0  # SAH cost of a node visit, in sphere tests
WIDE = 8  # children per node of the collapsed tree
HUGE = 64.0  # radius / median radius above which a sphere stays out of the tree
BOX_PAD = 2.0**-40  # relative widening of a sphere's box


@dataclass(frozen=True)
class Tree:
    """The collapsed hierarchy: bounds (nodes, 6, WIDE), child and count (nodes, WIDE) per slot; order (spheres
    in leaf order); huge (spheres outside the tree); depth (nodes on the longest root-to-leaf path); slots (nodes,),
    bit s set where slot s holds a child; ref (nodes, WIDE), each slot's inner node (≥ 0) or leaf as ~(first << 3 |
    count) (< 0); reach, the largest |bound| of a slot that holds a child (0 for no node)."""

    bounds: np.ndarray
    child: np.ndarray
    count: np.ndarray
    order: np.ndarray
    huge: np.ndarray
    depth: int
    slots: np.ndarray
    ref: np.ndarray
    reach: float

    @classmethod
    def build(cls, centers, radii):
        """The hierarchy of spheres (centers (M, 3), radii (M,), finite, radii > 0)."""
        centers, radii = np.asarray(centers, np.float64), np.asarray(radii, np.float64)
        huge = radii > HUGE * np.median(radii)
        inside = np.flatnonzero(~huge)
        spread = (np.abs(centers[inside]) + radii[inside, None]) * BOX_PAD
        lo = centers[inside] - radii[inside, None] - spread
        hi = centers[inside] + radii[inside, None] + spread
        box, right, first, count, order = _build(lo, hi, centers[inside])
        boxes, child, count, depth = _collapse(box, right, first, count)
        bounds = _outwards(boxes.reshape(-1, 6)).reshape(boxes.shape).transpose(0, 2, 1).copy()
        filled = child >= 0
        slots = (filled << np.arange(WIDE)).sum(axis=1)
        reach = float(np.abs(bounds.transpose(0, 2, 1)[filled]).max(initial=0.0))
        ref = np.where(count > 0, ~((child << 3) | count), child)
        return cls(bounds, child, count, inside[order], np.flatnonzero(huge), int(depth), slots, ref, reach)


def _outwards(box):
    """Boxes (n, 6) in float32, each bound rounded away from the box's inside (an inside-out box stays so)."""
    single = box.astype(np.float32)
    low, high = single[:, :3], single[:, 3:]
    low[...] = np.where(low > box[:, :3], np.nextafter(low, np.float32(-np.inf)), low)
    high[...] = np.where(high < box[:, 3:], np.nextafter(high, np.float32(np.inf)), high)
    return single


@numba.njit(cache=True)
def _area(b):
    """Half the surface area of a box b (lo xyz, hi xyz; SAH compares ratios)."""
    x, y, z = max(b[3] - b[0], 0.0), max(b[4] - b[1], 0.0), max(b[5] - b[2], 0.0)
    return x * y + y * z + z * x


@numba.njit(cache=True)
def _empty_box(b):
    """b (lo xyz, hi xyz) set to the inside-out box that any box's union replaces."""
    for k in range(3):
        b[k], b[3 + k] = np.inf, -np.inf


@numba.njit(cache=True)
def _grow(b, lo, hi, s):
    """b widened to hold sphere s's box (lo[s], hi[s])."""
    for k in range(3):
        b[k], b[3 + k] = min(b[k], lo[s, k]), max(b[3 + k], hi[s, k])


@numba.njit(cache=True)
def _split(lo, hi, mid, order, start, end, parent_area):
    """Binned SAH over the centres of order[start:end]: (axis, plane, cost) of the cheapest split; axis −1 if the
    centres coincide. Scalar loops and np.empty alone: Numba compiles them in a fraction of array expressions' time."""
    low, high = np.empty(3), np.empty(3)
    for k in range(3):
        low[k], high[k] = np.inf, -np.inf
    for p in range(start, end):
        for k in range(3):
            low[k], high[k] = min(low[k], mid[order[p], k]), max(high[k], mid[order[p], k])
    best_axis, best_plane, best_cost = -1, 0.0, np.inf
    counts, boxes, left = np.empty(BINS, np.int64), np.empty((BINS, 6)), np.empty(BINS)
    acc = np.empty(6)
    for axis in range(3):
        extent = high[axis] - low[axis]
        if not extent > 0:
            continue
        for b in range(BINS):
            counts[b] = 0
            _empty_box(boxes[b])
        for p in range(start, end):
            s = order[p]
            b = min(int((mid[s, axis] - low[axis]) / extent * BINS), BINS - 1)
            counts[b] += 1
            _grow(boxes[b], lo, hi, s)
        _empty_box(acc)
        for b in range(BINS - 1):  # left[b]: the area of the box of bins 0..b
            for k in range(6):
                acc[k] = min(acc[k], boxes[b, k]) if k < 3 else max(acc[k], boxes[b, k])
            left[b] = _area(acc)
        _empty_box(acc)
        running, before = 0, end - start
        for b in range(BINS - 1, 0, -1):
            for k in range(6):
                acc[k] = min(acc[k], boxes[b, k]) if k < 3 else max(acc[k], boxes[b, k])
            running += counts[b]
            before -= counts[b]
            if before == 0 or running == 0:
                continue
            cost = TRAVERSAL + (left[b - 1] * before + _area(acc) * running) / parent_area
            if cost < best_cost:
                best_axis, best_plane, best_cost = axis, low[axis] + extent * b / BINS, cost
    return best_axis, best_plane, best_cost


@numba.njit(cache=True)
def _build(lo, hi, mid):
    """The binary tree in depth-first order from an explicit stack of (start, end, parent) ranges of ``order``:
    box (lo xyz, hi xyz), right child (the left one is the next node; −1: a leaf), first and count of a leaf."""
    m = lo.shape[0]
    nodes = max(2 * m - 1, 1)
    box, right = np.empty((nodes, 6)), np.empty(nodes, np.int64)
    first, count = np.empty(nodes, np.int64), np.empty(nodes, np.int64)
    order = np.empty(m, np.int64)
    for p in range(m):
        order[p] = p
    stack = np.empty((nodes + 1, 3), np.int64)
    stack[0, 0], stack[0, 1], stack[0, 2] = 0, m, -1
    top, used = 1, 0
    while top:
        top -= 1
        start, end, parent = stack[top, 0], stack[top, 1], stack[top, 2]
        node = used
        used += 1
        right[node], first[node], count[node] = -1, 0, 0
        if parent >= 0 and parent + 1 != node:
            right[parent] = node
        _empty_box(box[node])
        for p in range(start, end):
            _grow(box[node], lo, hi, order[p])
        n = end - start
        axis, plane, cost = (-1, 0.0, np.inf) if n <= LEAF else _split(lo, hi, mid, order, start, end,
                                                                        max(_area(box[node]), 1e-300))
        if n <= LEAF or (n <= MAX_LEAF and cost >= n):
            first[node], count[node] = start, n
            continue
        split = start
        if axis >= 0:  # partition by the plane: centres below it first
            for p in range(start, end):
                if mid[order[p], axis] < plane:
                    order[p], order[split] = order[split], order[p]
                    split += 1
        if split == start or split == end:  # coincident centres: halve by position in order
            split = start + n // 2
        stack[top, 0], stack[top, 1], stack[top, 2] = split, end, node
        stack[top + 1, 0], stack[top + 1, 1], stack[top + 1, 2] = start, split, node
        top += 2
    return box[:used], right[:used], first[:used], count[:used], order


@numba.njit(cache=True)
def _collapse(box, right, first, count):
    """The binary tree's nodes gathered WIDE at a time, top-down: (boxes (nodes, WIDE, 6), child, count, depth)."""
    binary = box.shape[0]
    boxes = np.empty((binary, WIDE, 6))
    child, held = np.empty((binary, WIDE), np.int64), np.empty((binary, WIDE), np.int64)
    todo, level = np.empty(binary, np.int64), np.empty(binary, np.int64)  # wide node w gathers binary node todo[w]
    slots = np.empty(WIDE, np.int64)
    todo[0], level[0] = 0, 1
    made, depth = 1, 1
    for w in range(binary):
        if w == made:
            break
        b = todo[w]
        depth = max(depth, level[w])
        slots[0], filled = b, 1
        while filled < WIDE:  # open the largest inner slot into its two children
            widest, area = -1, -1.0
            for s in range(filled):
                if right[slots[s]] >= 0 and _area(box[slots[s]]) > area:
                    widest, area = s, _area(box[slots[s]])
            if widest < 0:
                break
            x = slots[widest]
            slots[widest], slots[filled] = x + 1, right[x]
            filled += 1
        for s in range(WIDE):
            child[w, s], held[w, s] = -1, 0
            if s >= filled:
                _empty_box(boxes[w, s])
                continue
            x = slots[s]
            for k in range(6):  # element by element: a row assigned an array compiles Numba's shape check, seconds
                boxes[w, s, k] = box[x, k]
            if right[x] < 0:
                child[w, s], held[w, s] = first[x], count[x]
            else:
                child[w, s], todo[made], level[made] = made, x, level[w] + 1
                made += 1
    return boxes[:made], child[:made], held[:made], depth
