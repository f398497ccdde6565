"""Batcher's odd–even merge sorting network for up to UPTO keys: a fixed list of comparators per length, so that a
short list is sorted without a branch on its keys (an insertion sort mispredicts about once a key).

A comparator (i, j), i < j, puts the lesser of keys i and j at i. The network for the next power of two sorts any
n keys padded with keys above them all, and the pad never moves, so a comparator that touches it is left out.
"""

import numpy as np

UPTO = 16  # the longest list a network sorts


def comparators(n):
    """The comparators (i, j) that sort n keys, in order."""
    width = 1 << max(0, (n - 1).bit_length())
    out, p = [], 1
    while p < width:
        k = p
        while k >= 1:
            for j in range(k % p, width - k, 2 * k):
                for i in range(min(k, width - j - k)):
                    if (i + j) // (2 * p) == (i + j + k) // (2 * p) and i + j + k < n:
                        out.append((i + j, i + j + k))
            k //= 2
        p *= 2
    return out


_ALL = [comparators(n) for n in range(UPTO + 1)]
FIRST = np.cumsum([0] + [len(c) for c in _ALL])  # the comparators of n keys: FIRST[n] to FIRST[n + 1]
LOW = np.array([i for c in _ALL for i, _ in c], np.int64)
HIGH = np.array([j for c in _ALL for _, j in c], np.int64)
