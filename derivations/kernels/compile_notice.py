"""One line on stderr when a first call compiles kernels for more than a second: what, and that it happens once.

Numba compiles a kernel the first time it is called with new types and keeps the machine code in the kernel
cache, so only a fresh machine (or a fresh cache) waits. ``install`` listens to Numba's compile events; a compile
that is still running ``DERIVATIONS_COMPILE_NOTICE`` seconds (default 1; ``off`` for never) after it started
prints what is being compiled, and ends the line with how long it took. Loads from the cache print nothing.
"""

import os
import sys
import threading
import time

from numba.core import event

ENVIRONMENT = "DERIVATIONS_COMPILE_NOTICE"
DEFAULT_AFTER = 1.0  # seconds of compiling before the line is shown
GENERATED = "derivations_kernel_"  # the module names of generated kernels (generate._module)


def after():
    """Seconds of compiling before the notice, from the environment; None when it is turned off."""
    value = os.environ.get(ENVIRONMENT, "").strip().lower()
    if value in ("off", "never", "none"):
        return None
    try:
        return float(value) if value else DEFAULT_AFTER
    except ValueError:
        raise ValueError(f"{ENVIRONMENT}: expected seconds (a number) or 'off', got {value!r}") from None


def describe(dispatcher):
    """What a compile is for: a generated kernel's title (its module docstring's first line) and the function, or
    the function's module and name."""
    function = dispatcher.py_func
    if function.__module__.startswith(GENERATED):
        title = (function.__globals__.get("__doc__") or "").splitlines()[0].split(":")[0].strip()
        return f"{title} ({function.__name__})"
    return f"{function.__module__}.{function.__qualname__}"


class Notice(event.Listener):
    """Prints the notice for the outermost compile of a call (nested compiles belong to it)."""

    def __init__(self, cache, wait, stream=None):
        self.cache, self.wait, self.stream = cache, wait, stream
        self.depth, self.timer, self.shown, self.started = 0, None, False, 0.0

    def _write(self, text, end="\n"):
        print(text, file=self.stream or sys.stderr, end=end, flush=True)

    def _show(self, what):
        self.shown = True
        self._write(f"derivations: compiling {what}, once per machine (kept in {self.cache}) …", end="")

    def on_start(self, ev):
        self.depth += 1
        if self.depth == 1:
            self.started, self.shown = time.perf_counter(), False
            self.timer = threading.Timer(self.wait, self._show, (describe(ev.data["dispatcher"]),))
            self.timer.daemon = True
            self.timer.start()

    def on_end(self, ev):
        self.depth -= 1
        if self.depth == 0 and self.timer is not None:
            self.timer.cancel()
            self.timer.join()
            if self.shown:
                self._write(f" {time.perf_counter() - self.started:.0f} s")


_installed = []


def install(cache):
    """Listen to Numba's compiles in this process (once), unless the notice is turned off."""
    wait = after()
    if wait is None or _installed:
        return
    _installed.append(Notice(cache, wait))
    event.register("numba:compile", _installed[0])
