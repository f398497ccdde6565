"""Run time on a noisy machine: interleaved repeats, medians, and ratios taken within one run."""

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
