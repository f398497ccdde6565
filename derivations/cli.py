"""The command line: ``derivations [verify|render] …``; no command means verify."""

import argparse
import json
import sys

from . import catalog


def _verify(args):
    from .render import as_json, report

    derivations = list(catalog.exercises(args.exercise).values())
    if args.json:
        data = as_json(derivations)
        print(json.dumps(data, indent=2, ensure_ascii=False))
        return 0 if data["all_verified"] else 1
    print(report(derivations))
    return 0 if all(d.all_verified for d in derivations) else 1


def _render(args):
    from .render import latex_document, markdown

    derivations = list(catalog.exercises(args.exercise).values())
    if args.format == "latex":
        print(latex_document(derivations), end="")
    else:
        print("\n".join(markdown(d) for d in derivations), end="")
    return 0


def _exercise_option(parser):
    parser.add_argument("--exercise", choices=catalog.NAMES, action="append",
                        help="only this exercise (repeatable); default: all")


def _add_verify(commands):
    verify = commands.add_parser("verify", help="decide every step and print the verdicts (default)")
    verify.add_argument("--json", action="store_true", help="machine-readable report")
    _exercise_option(verify)
    verify.set_defaults(run=_verify)


def _add_render(commands):
    render = commands.add_parser("render", help="print the derivation as a handout")
    render.add_argument("--format", choices=("markdown", "latex"), default="markdown")
    _exercise_option(render)
    render.set_defaults(run=_render)


def _stress(args):
    from . import contenders
    from .accuracy import failures, format_matrix, format_table, measure, measure_closest
    from .metrics import ROBUST_BOUND_ULPS

    rows = measure(contenders.ours(), rays=args.rays, seed=args.seed)
    closest = measure_closest(rays=args.closest_rays, seed=args.seed) if args.closest_rays else []
    broken = failures(rows + closest)
    if args.json:
        print(json.dumps({"bound_ulps": ROBUST_BOUND_ULPS, "robust_within_bound": not broken, "rays": args.rays,
                          "closest_rays": args.closest_rays, "seed": args.seed, "rows": rows + closest}, indent=2))
        return 1 if broken else 0
    print(format_table(rows + closest), end="\n\n")
    print("max ULP over both roots (h: hit/miss disagreements, s: sign errors, n: NaN/inf where a root exists)")
    print(format_matrix(rows + closest), end="\n\n")
    if broken:
        where = ", ".join(f"{row['method']} {row['regime']} {row['dtype']}" for row in broken)
        print(f"robust breaks its bound (≤ {ROBUST_BOUND_ULPS:g} ULP, no hit/miss, sign or NaN/inf errors) in: {where}")
        return 1
    print(f"robust is within its bound (≤ {ROBUST_BOUND_ULPS:g} ULP, no hit/miss, sign or NaN/inf errors) "
          "in every regime and dtype")
    return 0


def _positive_int(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text}")
    return value


def _add_stress(commands):
    stress = commands.add_parser("stress", help="error of every method in every stress regime, against exact roots")
    stress.add_argument("--json", action="store_true", help="machine-readable rows")
    stress.add_argument("--rays", type=_positive_int, default=10_000, help="rays per regime and dtype (10000)")
    stress.add_argument("--closest-rays", type=int, default=1_000, metavar="N",
                        help="rays per regime and dtype for robust's Scene.intersect closest hit (1000; 0: skip)")
    stress.add_argument("--seed", type=int, default=0, help="seed of the regimes (0)")
    stress.set_defaults(run=_stress)


def _bench(args):
    from .bench import run

    return run(quick=args.quick, as_json=args.json, plot=args.plot, markdown=args.markdown)


def _add_bench(commands):
    bench = commands.add_parser("bench", help="run time against error for every method, backend and dtype")
    bench.add_argument("--quick", action="store_true", help="fewer rays and repeats: under a minute")
    bench.add_argument("--json", action="store_true", help="machine-readable results")
    bench.add_argument("--plot", metavar="FILE", help="write the time-against-error plot (PNG) to FILE")
    bench.add_argument("--markdown", metavar="FILE", help="write the published report (docs/benchmarks.md) to FILE")
    bench.set_defaults(run=_bench)


COMMANDS = (_add_verify, _add_render, _add_stress, _add_bench)


def parser():
    """The argument parser, one sub-command per job."""
    top = argparse.ArgumentParser(prog="derivations", description="Exact, decided derivations of the worked sheet.")
    commands = top.add_subparsers(dest="command")
    for add in COMMANDS:
        add(commands)
    return top


def main(argv=None):
    """Run one command; the exit status is the command's."""
    argv = sys.argv[1:] if argv is None else list(argv)
    top = parser()
    commands = top._subparsers._group_actions[0].choices
    if not argv or (argv[0] not in commands and argv[0] not in ("-h", "--help")):
        argv = ["verify", *argv]
    args = top.parse_args(argv)
    args.exercise = tuple(args.exercise or catalog.NAMES) if hasattr(args, "exercise") else None
    return args.run(args)
