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


COMMANDS = (_add_verify, _add_render)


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
