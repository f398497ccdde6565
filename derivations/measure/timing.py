"""Run time on a noisy machine: interleaved repeats (or blocks, for contenders with thread pools), medians, and
ratios taken within one run."""

import time

import numpy as np


def medians(functions, repeats, progress=None):
    """Median wall time (s) of each zero-argument function, after one warm-up call; repeats are interleaved.

    Interleaving (every function once per round) spreads the machine's drift over all of them alike, so the
    ratios between medians are fairer than back-to-back runs.
    """
    if repeats < 1:
        raise ValueError(f"repeats: expected a positive integer, got {repeats}")
    for name, function in functions.items():
        if progress is not None:
            progress(f"warm-up (compile) {name}")
        function()
    times = {name: [] for name in functions}
    for round_ in range(repeats):
        if progress is not None:
            progress(f"timing round {round_ + 1}/{repeats}")
        for name, function in functions.items():
            start = time.perf_counter()
            function()
            times[name].append(time.perf_counter() - start)
    return {name: float(np.median(values)) for name, values in times.items()}


PAUSE = 0.2  # seconds idle before a block: long enough for a thread pool's workers (OpenMP's, Dr.Jit's) to sleep


def block_rounds(functions, repeats, progress=None, rounds=2, pause=PAUSE):
    """Wall times (s) of each zero-argument function, timed in a block of its own: a pause, a warm-up call,
    ``repeats`` calls; ``rounds`` rounds over all the functions: {name: [the block's median, each round]}.

    For contenders that run on their own thread pools: interleaved call by call, one pool's workers still spin
    on the cores while the other's run, and each is timed slower than it is.
    """
    if repeats < 1 or rounds < 1:
        raise ValueError(f"repeats, rounds: expected positive integers, got {repeats}, {rounds}")
    out = {name: [] for name in functions}
    for round_ in range(rounds):
        for name, function in functions.items():
            if progress is not None:
                progress(f"block {round_ + 1}/{rounds}: {name}")
            time.sleep(pause)
            function()
            times = []
            for _ in range(repeats):
                start = time.perf_counter()
                function()
                times.append(time.perf_counter() - start)
            out[name].append(float(np.median(times)))
    return out


def paired_ratio(numerator, denominator):
    """The median of the round-by-round ratios of two functions' round times, each pair timed one block after the
    other: the host's drift over a run falls on both of a pair alike, and a noisy round counts once."""
    if len(numerator) != len(denominator) or not len(numerator):
        raise ValueError(f"numerator, denominator: expected round times of the same nonzero count, got "
                         f"{len(numerator)} and {len(denominator)}")
    return float(np.median(np.asarray(numerator) / np.asarray(denominator)))
