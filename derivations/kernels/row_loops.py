"""The loops of ``kernel(...)``: one ray per row, each row through the module's straight-line programs.

Templates (template.py), bound per kernel. Inputs are flat rows (generate.rows): element k of row i of o sits at
``OS·i + k``, so a shared origin (OS = 0) is read once and never copied; likewise the centre (CS) and radius (RS).
Plain methods call ``scalar`` per row. ``robust``, per block of LANES rows: the branch-free ``fast`` program
with the bound's verdict per lane, the flagged rows listed; then, only where a call flagged any (``settle``, compiled
on its first use, so that a first call on ordinary rays compiles the fast pass alone), the flagged rows gathered
and passed to ``middle`` (float32: compensated float64 judged against float32's tolerance; float64: precise,
vectorised), and the rows it still flags to ``precise``, lane by lane. ``loop_parallel`` and ``settle_parallel``
run chunks of CHUNK rows on Numba's threads; every row's result depends on that row alone, so it is the same for
any thread count.
"""

import numba
import numpy as np

from .simd import prefer_512
from .template import template

LANES = 2048  # rows per block of robust's first pass: its verdicts stay in L1, the scan of them is short
CHUNK = 8 * LANES  # rows per parallel task

# Bound per kernel (template.bind): the generated module's programs and types, and the kernel's constants.
T = W = None
fast = middle = precise = scalar = sphere = hoisted = None
ROBUST = FLOAT32 = HOISTED = NEED_HIT = NEED_NEAR = NEED_FAR = None
HIT_AT = NEAR_AT = FAR_AT = VERDICT_AT = OS = CS = RS = None


@template(inline="always")
def row(o, d, c, r, i):
    """The program inputs (o1, o2, o3, d1, d2, d3, c1, c2, c3, r) of row i, in the working type W (a program
    inlined by Numba takes no *args: call it as program(x[0], …, x[9]))."""
    return (W(o[OS * i]), W(o[OS * i + 1]), W(o[OS * i + 2]), W(d[3 * i]), W(d[3 * i + 1]), W(d[3 * i + 2]),
            W(c[CS * i]), W(c[CS * i + 1]), W(c[CS * i + 2]), W(r[RS * i]))


@template(inline="always")
def admissible(x):
    """Row inputs x (as ``row`` gives them) look valid: finite (x − x is 0 for a finite x, NaN for NaN and ±inf,
    and the sum of the inputs times 0 is 0 unless one is not finite or the sum overflows), the direction not
    zero (nor underflowing in ‖d‖₁) and the radius positive. False is certain only after an exact check."""
    total = (x[0] - x[6]) + (x[1] - x[7]) + (x[2] - x[8]) + x[3] + x[4] + x[5] + x[9]
    return (total * W(0.0) == 0) & (abs(x[3]) + abs(x[4]) + abs(x[5]) > 0) & (x[9] > 0)


@template(inline="always")
def shared_sphere(o, c, r):
    """HOISTED (origin and sphere shared by every row): robust's sphere program once, f = o − c exact and
    c = ‖f‖² − r² precise, as the hoisted program takes them (robust.SPHERE_ARGS); otherwise zeros, unused."""
    if HOISTED:
        return sphere(W(o[0]), W(o[1]), W(o[2]), W(c[0]), W(c[1]), W(c[2]), W(r[0]))
    zero = W(0.0)
    return zero, zero, zero, zero, zero, zero, zero, zero, zero


@template(inline="always")
def store(hit, near, far, i, res):
    """A program's needed outputs into row i of the output arrays."""
    if NEED_HIT:
        hit[i] = res[HIT_AT]
    if NEED_NEAR:
        near[i] = res[NEAR_AT]
    if NEED_FAR:
        far[i] = res[FAR_AT]


@template(inline="always")
def outputs(n):
    """The output arrays of n rows (length 0 for an output not needed)."""
    return np.empty(n * NEED_HIT, np.bool_), np.empty(n * NEED_NEAR, T), np.empty(n * NEED_FAR, T)


@template(inline="always")
def rows_of(x, stride, width, start, stop):
    """The view of rows start..stop of a flat input (a shared row, stride 0: the row itself)."""
    if stride == 0:
        return x[0:width]
    return x[stride * start:stride * stop]


@template(inline="always")
def gather(x, buffer, stride, width, index, m):
    """The rows index[:m] of a flat input, copied into buffer (a shared row, stride 0: the row itself)."""
    if stride == 0:
        return x[0:width]
    for j in range(m):
        for k in range(stride):
            buffer[stride * j + k] = x[stride * index[j] + k]
    return buffer[0:stride * m]


@template()
def plain_block(o, d, c, r, hit, near, far):
    """``scalar`` over views of flat rows, from 0: indices known non-negative, so the loop vectorises."""
    prefer_512()
    valid = True
    for i in range(d.shape[0] // 3):
        x = row(o, d, c, r, i)
        store(hit, near, far, i, scalar(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]))
        valid &= admissible(x)
    return valid


@template(fastmath=lambda scope: {"contract"} if scope["FLOAT32"] else False)
def fast_block(o, d, c, r, hit, near, far, verdict, s):
    """robust's branch-free first pass over views of flat rows: outputs and the bound's verdict per lane (float32:
    plain float64 with FMA contraction; HOISTED: the hoisted program on the shared sphere's quantities s), and
    whether every row is admissible."""
    prefer_512()
    valid = True
    for i in range(d.shape[0] // 3):
        x = row(o, d, c, r, i)
        if HOISTED:
            res = hoisted(x[3], x[4], x[5], s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8])
        else:
            res = fast(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9])
        store(hit, near, far, i, res)
        verdict[i] = res[VERDICT_AT]
        valid &= admissible(x)
    return valid


@template()
def middle_block(o, d, c, r, hit, near, far, verdict):
    """robust's second program over the gathered flagged lanes, vectorised too: outputs and verdicts."""
    prefer_512()
    for i in range(d.shape[0] // 3):
        x = row(o, d, c, r, i)
        res = middle(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9])
        store(hit, near, far, i, res)
        verdict[i] = res[VERDICT_AT]


@template(inline="always")
def plain_rows(o, d, c, r, hit, near, far, first, last):
    """Rows first..last of a plain method; whether every one is admissible."""
    return plain_block(rows_of(o, OS, 3, first, last), rows_of(d, 3, 3, first, last), rows_of(c, CS, 3, first, last),
                rows_of(r, RS, 1, first, last), hit[first * NEED_HIT:last * NEED_HIT],
                near[first * NEED_NEAR:last * NEED_NEAR], far[first * NEED_FAR:last * NEED_FAR])


@template()
def robust_rows(o, d, c, r, hit, near, far, first, last, flagged):
    """Rows first..last of robust's fast pass, block by block; the rows its bound flags are listed from
    flagged[first] on. Returns whether every row is admissible and how many rows were flagged."""
    s = shared_sphere(o, c, r)
    valid = True
    verdict = np.empty(LANES, np.bool_)  # one block's verdicts: they stay in cache
    m = first
    for start in range(first, last, LANES):
        stop = min(start + LANES, last)
        valid &= fast_block(rows_of(o, OS, 3, start, stop), rows_of(d, 3, 3, start, stop),
                            rows_of(c, CS, 3, start, stop), rows_of(r, RS, 1, start, stop),
                            hit[start * NEED_HIT:stop * NEED_HIT], near[start * NEED_NEAR:stop * NEED_NEAR],
                            far[start * NEED_FAR:stop * NEED_FAR], verdict, s)
        every = True
        for i in range(stop - start):  # a vectorised AND of the block's verdicts
            every &= verdict[i]
        if every:
            continue
        for i in range(start, stop):
            if not verdict[i - start]:
                flagged[m] = i
                m += 1
    return valid, m - first


@template()
def settle_rows(o, d, c, r, hit, near, far, index):
    """The rows ``index`` that robust's fast pass flagged, block by block: gathered and passed to ``middle``, and
    what it still flags to ``precise``, lane by lane. Compiled only when a call first flags a row."""
    verdict = np.empty(LANES, np.bool_)
    go, gd, gc, gr = np.empty(3 * LANES, T), np.empty(3 * LANES, T), np.empty(3 * LANES, T), np.empty(LANES, T)
    g_hit, g_near, g_far = outputs(LANES)
    for start in range(0, index.shape[0], LANES):
        block = index[start:min(start + LANES, index.shape[0])]
        m = block.shape[0]
        middle_block(gather(o, go, OS, 3, block, m), gather(d, gd, 3, 3, block, m), gather(c, gc, CS, 3, block, m),
                     gather(r, gr, RS, 1, block, m), g_hit[:m * NEED_HIT], g_near[:m * NEED_NEAR],
                     g_far[:m * NEED_FAR], verdict[:m])
        for j in range(m):
            i = block[j]
            if verdict[j]:
                if NEED_HIT:
                    hit[i] = g_hit[j]
                if NEED_NEAR:
                    near[i] = g_near[j]
                if NEED_FAR:
                    far[i] = g_far[j]
            else:  # what middle still flags (float32 only: float64's middle is precise): precise, lane by lane
                x = row(o, d, c, r, i)
                store(hit, near, far, i, precise(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]))


@template(inline="always")
def rows_range(o, d, c, r, hit, near, far, first, last, flagged):
    """Rows first..last by the kernel's method: whether every one is admissible, and how many robust flagged
    (listed from flagged[first] on; a plain method flags none)."""
    if ROBUST:
        return robust_rows(o, d, c, r, hit, near, far, first, last, flagged)
    return plain_rows(o, d, c, r, hit, near, far, first, last), 0


@template()
def loop(o, d, c, r):
    """(hit, t_near, t_far, valid, flagged, counts) of every row on the calling thread; an output not needed has
    length 0, valid says whether every row is admissible (finite, nonzero direction, positive radius); robust's
    flagged rows are flagged[:counts[0]], for ``settle``."""
    n = d.shape[0] // 3
    hit, near, far = outputs(n)
    flagged = np.empty(n if ROBUST else 0, np.int64)
    valid, count = rows_range(o, d, c, r, hit, near, far, 0, n, flagged)
    counts = np.empty(1, np.int64)
    counts[0] = count
    return hit, near, far, valid, flagged, counts


@template(parallel=True)
def loop_parallel(o, d, c, r):
    """``loop`` with chunks of CHUNK rows on Numba's threads: chunk k's flagged rows start at flagged[k·CHUNK]."""
    n = d.shape[0] // 3
    hit, near, far = outputs(n)
    flagged = np.empty(n if ROBUST else 0, np.int64)
    chunks = (n + CHUNK - 1) // CHUNK
    valid, counts = np.empty(chunks, np.bool_), np.empty(chunks, np.int64)
    for chunk in numba.prange(chunks):
        first = np.int64(chunk) * CHUNK  # the same type in the loop and in its gufunc: one compile of the rows
        valid[chunk], counts[chunk] = rows_range(o, d, c, r, hit, near, far, first, min(first + CHUNK, n), flagged)
    return hit, near, far, valid.all(), flagged, counts


@template()
def settle(o, d, c, r, hit, near, far, flagged, counts):
    """The flagged rows ``loop`` listed (chunk k's from flagged[k·CHUNK]) settled in place, on this thread."""
    for k in range(counts.shape[0]):
        settle_rows(o, d, c, r, hit, near, far, flagged[k * CHUNK:k * CHUNK + counts[k]])


@template(parallel=True)
def settle_parallel(o, d, c, r, hit, near, far, flagged, counts):
    """``settle`` with the chunks on Numba's threads."""
    for k in numba.prange(counts.shape[0]):
        settle_rows(o, d, c, r, hit, near, far, flagged[k * CHUNK:k * CHUNK + counts[k]])


@template()
def first_pass(o, d, c, r):
    """robust's fast pass alone: (hit, t_near, t_far, verdict); lanes with verdict False are what ``loop`` redoes."""
    n = d.shape[0] // 3
    hit, near, far = outputs(n)
    verdict = np.empty(n, np.bool_)
    fast_block(o, d, c, r, hit, near, far, verdict, shared_sphere(o, c, r))
    return hit, near, far, verdict
