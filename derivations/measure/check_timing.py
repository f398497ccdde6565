"""Measure the wall time of checks on adversarial and random answers: ``python -m derivations.measure.check_timing``.

The bound is enforced by the limits and the guard, not by this script; it shows what the bound costs.
Times are medians and maxima over repeats, next to a baseline (a trivial correct answer) from the same run.
"""

import argparse
import random
import statistics
import time

from ..answers import check

BASELINE = ("exercise1.norm_x", "sqrt(3)")
ADVERSARIAL = [
    ("exercise1.cos_angle", "9^9^9^9"),
    ("exercise1.cos_angle", "1" * 10**6),
    ("exercise1.cos_angle", "(" * 10**4 + "1" + ")" * 10**4),
    ("exercise2.quadratic", "(t-1)^100000"),
    ("exercise2.quadratic", "(t-1)^100"),
    ("exercise2.quadratic", "(t+r+d1+d2+d3+c1+c2)^12"),
    ("exercise2.quadratic", "(t+r+d1+d2+d3+c1+c2)^4"),
    ("exercise1.norm_z", "sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13)"),
    ("exercise1.angle", "acos(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))"),
    ("exercise2.t_near", "sin(cos(tan(t*r*d1*c1)))^99"),
    ("exercise1.u", "[sqrt(sqrt(sqrt(2)+1)+1), root(3, 12), cbrt(5)^11]"),
]
ATOMS = ["t", "r", "d1", "c2", "o3", "2", "3", "1/3", "sqrt(2)", "pi", "1.5"]
UNARY = ["sqrt", "cos", "sin", "exp", "log", "acos", "abs", "cbrt"]
BINARY = ["+", "-", "*", "/", "^"]


def random_answer(generator, depth=4):
    """A seeded random answer from the grammar (symbols of exercise 2)."""
    roll = generator.random()
    if depth == 0 or roll < 0.25:
        return generator.choice(ATOMS)
    if roll < 0.45:
        return f"{generator.choice(UNARY)}({random_answer(generator, depth - 1)})"
    left, right = random_answer(generator, depth - 1), random_answer(generator, depth - 1)
    return f"({left}){generator.choice(BINARY)}({right})"


def timed(quantity, answer, repeats):
    """Wall times of ``repeats`` checks of one answer."""
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        check(quantity, answer)
        times.append(time.perf_counter() - started)
    return times


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--random", type=int, default=200, help="number of random answers (seeded)")
    parser.add_argument("--repeats", type=int, default=3, help="repeats of each adversarial answer")
    args = parser.parse_args(argv)
    check(*BASELINE)  # warm: each exercise is built once per process
    check("exercise2.t_near", "t")
    baseline = statistics.median(timed(*BASELINE, repeats=9))
    print(f"baseline {BASELINE[1]!r}: median {baseline * 1e3:.1f} ms")
    worst = 0.0
    for quantity, answer in ADVERSARIAL:
        times = timed(quantity, answer, args.repeats)
        worst = max(worst, max(times))
        label = answer if len(answer) <= 40 else answer[:30] + f"… ({len(answer)} chars)"
        verdict = check(quantity, answer)
        print(f"{max(times) * 1e3:7.1f} ms max ({statistics.median(times) / baseline:5.1f}× baseline)  "
              f"{quantity} {label!r}: {verdict.code} [{verdict.method[:60]}]")
    generator = random.Random(5)
    quantities = ["exercise1.cos_angle", "exercise2.t_near", "exercise2.quadratic", "exercise1.u"]
    times = [timed(generator.choice(quantities), random_answer(generator), 1)[0] for _ in range(args.random)]
    times.sort()
    print(f"random answers ({len(times)}): median {statistics.median(times) * 1e3:.1f} ms, "
          f"95th percentile {times[int(0.95 * (len(times) - 1))] * 1e3:.1f} ms, max {times[-1] * 1e3:.1f} ms")
    worst = max(worst, times[-1])
    print(f"worst wall time of any check: {worst * 1e3:.1f} ms (target: under 1000 ms)")


if __name__ == "__main__":
    main()
