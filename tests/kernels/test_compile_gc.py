"""The collector's thresholds while Numba compiles: raised for the outermost compile, the caller's restored after."""

import gc

import numba
from numba.core import event

from derivations.kernels import compile_gc
from derivations.kernels.compile_gc import YOUNG, Collector


class Probe(event.Listener):
    """Records gc's thresholds at the start of every compile (registered after the installed Collector: it sees its
    thresholds)."""

    def __init__(self):
        self.seen = []

    def on_start(self, ev):
        self.seen.append(gc.get_threshold())

    def on_end(self, ev):
        pass


def _compile_fresh():
    """A function compiled on its first call, calling another that compiles nested inside it."""
    @numba.njit
    def inner(x):
        return x + 1

    @numba.njit
    def outer(x):
        return inner(x) * 2

    assert outer(3) == 8


def test_the_threshold_is_raised_while_compiling_and_restored_after():
    compile_gc.install()  # as importing the kernels does, once per process
    probe, before = Probe(), gc.get_threshold()
    event.register("numba:compile", probe)
    try:
        _compile_fresh()
    finally:
        event.unregister("numba:compile", probe)
    assert len(probe.seen) >= 2  # outer, and inner nested in it
    assert all(seen == (max(YOUNG, before[0]), *before[1:]) for seen in probe.seen)
    assert gc.get_threshold() == before and compile_gc._installed[0].depth == 0


def test_collection_turned_off_stays_off():
    collector, before = Collector(), gc.get_threshold()
    gc.set_threshold(0)
    try:
        collector.on_start(None)
        assert gc.get_threshold()[0] == 0
        collector.on_end(None)
        assert gc.get_threshold()[0] == 0
    finally:
        gc.set_threshold(*before)


def test_the_kernels_install_it_once():
    import derivations.kernels.generate  # noqa: F401  (installs on import)

    compile_gc.install()
    assert len(compile_gc._installed) == 1
    assert compile_gc._installed[0] in event._registered["numba:compile"]
