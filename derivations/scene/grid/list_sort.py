"""A cell's list of distinct entry keys sorted in place: a short one by its sorting network (network.py: no branch
on its keys), a longer one by a heapsort. NumPy's sort would do the same in a parallel pass, but compiles in
seconds there; this compiles in a fraction, and distinct keys have one order whichever sort takes them."""

import numba

from .network import FIRST, HIGH, LOW, UPTO


@numba.njit(cache=True)
def sort_list(keys, a, n):
    """keys[a:a + n] in order, in place: by the sorting network of n keys, or a heapsort past UPTO."""
    if n > UPTO:
        for root in range(n // 2 - 1, -1, -1):
            _sift(keys, a, root, n)
        for end in range(n - 1, 0, -1):
            keys[a], keys[a + end] = keys[a + end], keys[a]
            _sift(keys, a, 0, end)
        return
    for q in range(FIRST[n], FIRST[n + 1]):
        i, j = a + LOW[q], a + HIGH[q]
        x, y = keys[i], keys[j]
        keys[i], keys[j] = min(x, y), max(x, y)


@numba.njit(cache=True)
def _sift(keys, a, root, n):
    """The heap keys[a:a + n] (largest first) mended below ``root``."""
    while 2 * root + 1 < n:
        child = 2 * root + 1
        if child + 1 < n and keys[a + child] < keys[a + child + 1]:
            child += 1
        if keys[a + root] >= keys[a + child]:
            return
        keys[a + root], keys[a + child] = keys[a + child], keys[a + root]
        root = child
