"""Python's cyclic garbage collector runs less often while Numba compiles.

A cold compile makes millions of short-lived IR objects (Numba deep-copies a function's IR for every inlined call
site), and at Python's default thresholds that triggers a dozen full collections, each walking the whole heap:
1–2 s of a 10 s first camera query. ``install`` listens to Numba's compile events and raises the first
generation's threshold for the outermost compile, restoring the caller's thresholds when it ends; loads from the
kernel cache are not compiles and are untouched.
"""

import gc

from numba.core import event

YOUNG = 10_000  # allocations between young collections while compiling (Python's default: 700)


class Collector(event.Listener):
    """Raises gc's first threshold to YOUNG for the outermost compile and restores the thresholds after it."""

    def __init__(self):
        self.depth, self.saved = 0, None

    def on_start(self, ev):
        self.depth += 1
        if self.depth == 1:
            self.saved = gc.get_threshold()
            if self.saved[0]:  # a threshold of 0 turns collection off: keep it off
                gc.set_threshold(max(YOUNG, self.saved[0]), *self.saved[1:])

    def on_end(self, ev):
        self.depth -= 1
        if self.depth == 0:
            gc.set_threshold(*self.saved)


_installed = []


def install():
    """Listen to Numba's compiles in this process (once)."""
    if not _installed:
        _installed.append(Collector())
        event.register("numba:compile", _installed[0])
