"""Throughput of the teaching side: variants generated and decided per second, a class's CSV graded per second.

Run ``python -m derivations.measure.variants_bench [--count 40] [--workers N] [--repeats 3] [--json]``.
Each repeat starts from empty caches (every variant built and decided again); medians are reported, and
grading on N workers is compared with one worker in the same run.
"""

import argparse
import json
import multiprocessing
import os
import random
import resource
import statistics
import time

from ..answers.grade import grade, parse_submissions
from ..sheet import exercise1, exercise2_numbers
from ..sheet.variants import variants
from .machine import describe


def _clear_caches():
    """Forget every built derivation, so that the next variants are built and decided from scratch."""
    exercise1._derivation.cache_clear()
    exercise2_numbers._derivation.cache_clear()
    from ..answers import variant

    variant.question.cache_clear()


def class_csv(found, seed=0):
    """A class's submissions: one student per variant, every quantity answered right, wrong, forward or badly."""
    rng = random.Random(seed)
    lines = ["student,variant,quantity,answer"]
    for n, v in enumerate(found):
        for quantity, answer in v.answers.items():
            kind = rng.random()
            if kind < 0.6:
                given = answer
            elif kind < 0.85:
                given = f"2*({answer})" if quantity != "exercise2.case" else "secant"
            elif kind < 0.95:
                given = f"-({answer})" if quantity != "exercise2.case" else "miss"
            else:
                given = rng.choice(["", "sqrt(", "__import__('os')", "1/0", "x" * 50])
            lines.append(f'student{n},{v.id},{quantity},"{given}"')
    return "\n".join(lines) + "\n"


def _cpu_seconds():
    """CPU time (user + system) of this process and of every child it has waited for, forked checks included."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _burn(n):
    """Pure-Python arithmetic: a task every core runs alike."""
    total = 0
    for i in range(n):
        total += i * i
    return total


def machine_speedup(workers, tasks=8, size=2_000_000):
    """The speed-up ``workers`` processes get on independent CPU-bound tasks now: the most grading can get."""
    start = time.perf_counter()
    for _ in range(tasks):
        _burn(size)
    alone = time.perf_counter() - start
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        start = time.perf_counter()
        pool.map(_burn, [size] * tasks)
        together = time.perf_counter() - start
    return alone / together


def measure(count=40, workers=None, repeats=3, seed=0):
    """Median seconds to generate and decide ``count`` variants; rows per second graded on 1 and on N workers."""
    workers = workers or os.cpu_count() or 1
    generate = []
    for _ in range(repeats):
        _clear_caches()
        start = time.perf_counter()
        found = variants(count, seed)
        generate.append(time.perf_counter() - start)
    header, rows = parse_submissions(class_csv(found, seed))
    grading, cpu = {1: [], workers: []}, []
    for _ in range(repeats):
        for n in grading:
            _clear_caches()
            start, busy = time.perf_counter(), _cpu_seconds()
            grade(header, rows, workers=n)
            grading[n].append(time.perf_counter() - start)
            cpu.append(_cpu_seconds() - busy)
    medians = {n: statistics.median(times) for n, times in grading.items()}
    return {"machine": describe(), "count": count, "rows": len(rows), "workers": workers, "repeats": repeats,
            "generate_seconds": statistics.median(generate), "generate_all": generate,
            "rows_per_second": {str(n): len(rows) / t for n, t in medians.items()},
            "speedup": medians[1] / medians[workers], "machine_speedup": machine_speedup(workers),
            "cpu_seconds_per_row": statistics.median(cpu) / len(rows),
            "load_average": os.getloadavg()}


def text(result):
    """The measurements as a few lines of plain text."""
    per_second = result["rows_per_second"]
    lines = [f"{result['count']} variants generated and decided: {result['generate_seconds']:.1f} s "
             f"(median of {result['repeats']}; each {', '.join(f'{t:.1f}' for t in result['generate_all'])} s)",
             f"grading {result['rows']} rows: " + ", ".join(f"{per_second[n]:.0f} rows/s on {n} worker(s)"
                                                           for n in per_second)
             + f"; speed-up {result['speedup']:.2f}× (a pure CPU task gets {result['machine_speedup']:.2f}× here now)",
             f"CPU per row {1000 * result['cpu_seconds_per_row']:.0f} ms: {result['workers']} idle cores would grade "
             f"about {result['workers'] / result['cpu_seconds_per_row']:.0f} rows/s; load average "
             + ", ".join(f"{x:.1f}" for x in result["load_average"]),
             f"machine: {result['machine']['cpu']}, {result['machine']['cores']} cores"]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m derivations.measure.variants_bench", description=__doc__)
    parser.add_argument("--count", type=int, default=40, help="variants to generate (40)")
    parser.add_argument("--workers", type=int, default=None, help="grading processes (default: all cores)")
    parser.add_argument("--repeats", type=int, default=3, help="repeats; medians are reported (3)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    result = measure(args.count, args.workers, args.repeats, args.seed)
    print(json.dumps(result, indent=2) if args.json else text(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
