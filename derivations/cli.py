"""The command line: ``derivations [verify|render|check|equiv|stress|bench|serve|variants|grade|warm] …``.

No command means verify.
"""

import argparse
import json
import os
import sys

from .sheet import catalog


def _verify(args):
    from .present.report import as_json, report

    derivations = list(catalog.exercises(args.exercise).values())
    if args.json:
        data = as_json(derivations)
        print(json.dumps(data, indent=2, ensure_ascii=False))
        return 0 if data["all_verified"] else 1
    print(report(derivations))
    return 0 if all(d.all_verified for d in derivations) else 1


def _render(args):
    from .present import handout

    if args.variant is not None:
        return _render_variant(args)
    derivations = list(catalog.exercises(args.exercise).values())
    render = handout.latex_document if args.format == "latex" else handout.markdown
    print(render(derivations, proofs=args.proofs), end="")
    return 0


def _render_variant(args):
    from .present import variant_files
    from .sheet.variants import variant

    if args.exercise != tuple(catalog.NAMES):
        print("derivations render: --exercise: a variant's sheet is printed whole; leave out --exercise",
              file=sys.stderr)
        return 2
    try:
        found = variant(args.variant)
    except ValueError as error:
        print(f"derivations render: --{error}", file=sys.stderr)
        return 2
    render = variant_files.handout_latex if args.format == "latex" else variant_files.handout
    print(render(found, proofs=args.proofs), end="")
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
    render.add_argument("--proofs", action="store_true",
                        help="say under each step how it was decided (default: in an appendix)")
    render.add_argument("--variant", metavar="ID", help="print this student's sheet (an id from derivations variants)")
    _exercise_option(render)
    render.set_defaults(run=_render)


def _stress(args):
    from .measure import contenders
    from .measure.metrics import ROBUST_BOUND_ULPS
    from .measure.regimes import STRESS_REGIMES
    from .measure.stress_table import failures, format_matrix, format_table, measure, measure_closest

    regimes = tuple(STRESS_REGIMES)  # human scales, then the ends of the float range
    rows = measure(contenders.ours(), regimes=regimes, rays=args.rays, seed=args.seed)
    closest = measure_closest(regimes=regimes, rays=args.closest_rays, seed=args.seed) if args.closest_rays else []
    broken = failures(rows + closest)
    if args.json:
        print(json.dumps({"bound_ulps": ROBUST_BOUND_ULPS, "robust_within_bound": not broken, "rays": args.rays,
                          "closest_rays": args.closest_rays, "seed": args.seed, "rows": rows + closest}, indent=2))
        return 1 if broken else 0
    print(format_table(rows + closest), end="\n\n")
    print("max ULP over both roots (h: hit/miss disagreements, s: sign errors, n: NaN/inf where a root exists, "
          "o: roots past the normal range not ±inf or not within one subnormal spacing)")
    print(format_matrix(rows + closest), end="\n\n")
    if broken:
        where = ", ".join(f"{row['method']} {row['regime']} {row['dtype']}" for row in broken)
        print(f"robust breaks its bound (≤ {ROBUST_BOUND_ULPS:g} ULP, no hit/miss, sign, NaN/inf or range errors) "
              f"in: {where}")
        return 1
    print(f"robust is within its bound (≤ {ROBUST_BOUND_ULPS:g} ULP, no hit/miss, sign, NaN/inf or range errors) "
          "in every regime and dtype")
    return 0


def _count(least):
    """An argparse type: an integer ≥ least."""
    def parse(text):
        value = int(text)
        if value < least:
            raise argparse.ArgumentTypeError(f"expected an integer ≥ {least}, got {text}")
        return value
    return parse


def _add_stress(commands):
    stress = commands.add_parser("stress", help="error of every method in every stress regime, against exact roots")
    stress.add_argument("--json", action="store_true", help="machine-readable rows")
    stress.add_argument("--rays", type=_count(1), default=10_000, help="rays per regime and dtype (10000)")
    stress.add_argument("--closest-rays", type=_count(0), default=1_000, metavar="N",
                        help="rays per regime and dtype for robust's Scene.intersect closest hit (1000; 0: skip)")
    stress.add_argument("--seed", type=int, default=0, help="seed of the regimes (0)")
    stress.set_defaults(run=_stress)


def _bench(args):
    from .measure.bench import FULL, QUICK, measure_all
    from .present import bench_report

    result = measure_all(QUICK if args.quick else FULL)
    if args.plot:
        bench_report.plot(result, args.plot)
    if args.markdown:
        with open(args.markdown, "w", encoding="utf-8") as out:
            out.write(bench_report.markdown(result, args.plot))
    print(json.dumps(result, indent=2) if args.json else bench_report.text(result))
    return 0


def _add_bench(commands):
    bench = commands.add_parser("bench", help="run time against error for every method, backend and dtype")
    bench.add_argument("--quick", action="store_true", help="fewer rays and repeats: under a minute")
    bench.add_argument("--json", action="store_true", help="machine-readable results")
    bench.add_argument("--plot", metavar="FILE", help="write the time-against-error plot (PNG) to FILE")
    bench.add_argument("--markdown", metavar="FILE", help="write the published report (docs/benchmarks.md) to FILE")
    bench.set_defaults(run=_bench)


def _warm(args):
    import time

    os.environ.setdefault("DERIVATIONS_COMPILE_NOTICE", "off")  # the bar says what is compiled
    from .kernels.generate import CACHE
    from .present.progress import bar
    from .scene import warm

    started, dtypes = time.perf_counter(), tuple(dict.fromkeys(args.dtype or warm.DTYPES))
    with bar(len(warm.plan(dtypes)), "compiling kernels") as tick:
        done = warm.warm(dtypes, progress=lambda label: tick(1))
    print(f"{len(done)} kernels ready in {time.perf_counter() - started:.0f} s, kept in {CACHE}")
    return 0


def _add_warm(commands):
    warm = commands.add_parser("warm", help="compile every kernel a course uses, once per machine (kept in the "
                                            "kernel cache: DERIVATIONS_CACHE, default ~/.cache/derivations)")
    warm.add_argument("--dtype", action="append", choices=("float32", "float64"),
                      help="only this dtype (repeatable; default both)")
    warm.set_defaults(run=_warm)


def _print_verdict(verdict, as_json):
    """One verdict, as the JSON contract or a line of text; exit status 0 exactly when it is correct."""
    if as_json:
        print(json.dumps(verdict.to_json(), ensure_ascii=False))
    else:
        print(verdict)
    return 0 if verdict.correct else 1


def _check(args):
    from .answers import check, names
    from .answers.context import context

    if args.list:
        for name in names():
            print(context(name).describe())
        return 0
    if args.quantity is None or args.answer is None:
        print("derivations check: expected QUANTITY ANSWER (or --list)", file=sys.stderr)
        return 2
    try:
        verdict = check(args.quantity, args.answer, variant=args.variant)
    except ValueError as error:
        print(f"derivations check: {error}", file=sys.stderr)
        return 2
    return _print_verdict(verdict, args.json)


def _equiv(args):
    from .answers import equivalent

    try:
        verdict = equivalent(args.student, args.teacher, assumptions=args.assume)
    except ValueError as error:
        print(f"derivations equiv: {error}", file=sys.stderr)
        return 2
    return _print_verdict(verdict, args.json)


def _add_check(commands):
    check = commands.add_parser(
        "check", help="check an answer to a named result exactly",
        description="Check ANSWER (plain text or LaTeX) against QUANTITY, e.g. exercise1.cos_angle '(1+sqrt(2))/3'. "
                    "Exit status 0 when correct, 1 when not. Put -- before an answer that starts with '-'.")
    check.add_argument("quantity", nargs="?", help="a result such as exercise1.cos_angle (see --list)")
    check.add_argument("answer", nargs="?", help="the answer, e.g. '(1+sqrt(2))/3' or '\\frac{1+\\sqrt{2}}{3}'")
    check.add_argument("--list", action="store_true", help="list the quantities that can be checked")
    check.add_argument("--json", action="store_true", help='{"verdict", "code", "feedback", "exact"}')
    check.add_argument("--variant", metavar="ID", help="check against this variant's numbers (derivations variants)")
    check.set_defaults(run=_check)


def _add_equiv(commands):
    equiv = commands.add_parser(
        "equiv", help="decide whether a student's answer equals a teacher's",
        description="Exit status 0 when STUDENT is proved equal to TEACHER, 1 when not.")
    equiv.add_argument("student", help="the student's answer (plain text or LaTeX)")
    equiv.add_argument("teacher", help="the expected answer; its names are the question's symbols")
    equiv.add_argument("--assume", action="append", metavar="EQUATION",
                       help="an assumption such as 'd1^2+d2^2+d3^2 = 1' (repeatable)")
    equiv.add_argument("--json", action="store_true", help='{"verdict", "code", "feedback", "exact"}')
    equiv.set_defaults(run=_equiv)


def _working(args):
    from .answers.working import check_working

    try:
        with open(args.file, encoding="utf-8") as stream:
            text = stream.read()
        working = check_working(text, exercise=args.name, variant=args.variant, assumptions=args.assume,
                                quantity=args.quantity)
    except (OSError, UnicodeDecodeError) as error:
        print(f"derivations working: cannot read {args.file}: {error}", file=sys.stderr)
        return 2
    except ValueError as error:
        print(f"derivations working: {error}", file=sys.stderr)
        return 2
    print(json.dumps(working.to_json(), ensure_ascii=False) if args.json else working)
    return 0 if working.all_correct else 1


def _add_working(commands):
    working = commands.add_parser(
        "working", help="check a student's working line by line",
        description="FILE holds one step a line (plain text or LaTeX): the first an expression or an equation, then "
                    "'= …' (equal to the line before), '⇔ …' or '<=> …' (the same real solutions), '⇒ …' or '=> …' "
                    "(none gained), 'assume ‖d‖ = 1'. Exit status 0 when every line is correct, 1 when not.")
    working.add_argument("file", metavar="FILE", help="the working, UTF-8 text")
    working.add_argument("--exercise", dest="name", required=True, choices=("exercise1", "exercise2"),
                         help="whose names the working uses (exercise1: x, y, A, z; exercise2: d, c, o, t, r, a, D)")
    working.add_argument("--variant", metavar="ID", help="a variant's numbers (derivations variants)")
    working.add_argument("--assume", action="append", metavar="EQ", help="an assumption, e.g. '‖d‖ = 1' (repeatable)")
    working.add_argument("--quantity", metavar="Q", help="the last line must be this result, e.g. exercise2.t_far")
    working.add_argument("--json", action="store_true",
                         help='{"lines": [{"line", "text", "verdict", "code", "feedback", "method"}], "first_wrong", '
                              '"all_correct", "reaches"}')
    working.set_defaults(run=_working)


def _serve(args):
    try:
        from .serve.launch import serve
    except ImportError as error:
        print(f"derivations serve: needs the serve extra (pip install -e \".[serve]\"): {error}", file=sys.stderr)
        return 2
    return serve(args.host, args.port, args.db, args.teacher_token, args.workers, args.roster)


def _add_serve(commands):
    serve = commands.add_parser(
        "serve", help="the practice page: live preview, exact checks, stored attempts, a teacher's view",
        description="Serve the practice page on HOST:PORT (loopback unless told otherwise). Attempts are stored in "
                    "the SQLite file DB; the teacher's endpoints need 'Authorization: Bearer TOKEN'.")
    serve.add_argument("--host", default="127.0.0.1", help="address to bind (127.0.0.1; 0.0.0.0 opens it to the LAN)")
    serve.add_argument("--port", type=_count(1), default=8000, help="port (8000)")
    serve.add_argument("--db", default="attempts.sqlite3", help="SQLite file of the attempts (attempts.sqlite3)")
    serve.add_argument("--teacher-token", metavar="T",
                       help="the teacher's token, at least 8 characters; prefer $DERIVATIONS_TEACHER_TOKEN, which "
                            "stays out of the process list (default: that variable, else a random one, printed)")
    serve.add_argument("--workers", type=_count(1), metavar="N",
                       help="checks run at once, each in a guarded worker process (default: twice the cores)")
    serve.add_argument("--roster", metavar="ROSTER.csv",
                       help="columns student, code[, variant] (as 'derivations variants --roster' writes): checks "
                            "then need a student's code and are stored under the roster's name and variant")
    serve.set_defaults(run=_serve)


def _variants(args):
    from .answers.grade import MalformedFile
    from .present.roster import assign, read_names
    from .present.variant_files import write_variants
    from .sheet.variants import variants

    if args.roster and not args.out:
        print("derivations variants: --roster needs --out DIR (where roster.csv and the sheets go)", file=sys.stderr)
        return 2
    try:
        names = read_names(args.roster) if args.roster else None
        found = variants(args.count, args.seed, cases=args.cases)
    except (MalformedFile, ValueError) as error:
        print(f"derivations variants: {error}", file=sys.stderr)
        return 2
    roster = assign(names, found) if names else None
    if args.out:
        write_variants(found, args.seed, args.out, roster)
    if args.json:
        print(json.dumps({"seed": args.seed, "variants": [v.to_json() for v in found]}, indent=2, ensure_ascii=False))
    else:
        for v in found:
            print(f"{'✓' if v.all_verified else '✗'} {v.id}: {v.note}")
        if args.out:
            sheets = f"{len(roster)} students' question sheets and roster.csv" if roster else "question sheets"
            print(f"wrote {len(found)} handouts (markdown, LaTeX), {sheets}, questions.tex (every sheet, one a page) "
                  f"and the answer key to {args.out}")
    return 0


def _cases(text):
    """An argparse type: a comma-separated list of exercise 2's cases."""
    from .sheet.variants import CASES

    chosen = tuple(dict.fromkeys(c.strip() for c in text.split(",") if c.strip()))
    unknown = [c for c in chosen if c not in CASES]
    if unknown or not chosen:
        raise argparse.ArgumentTypeError(f"expected some of {','.join(CASES)}, got {text!r}")
    return chosen


def _add_variants(commands):
    variants = commands.add_parser(
        "variants", help="seeded variants of the sheet, each with every step decided, and their answer keys",
        description="Deterministic for a seed: the same seed gives the same variants.")
    variants.add_argument("--count", type=_count(1), required=True, help="how many variants")
    variants.add_argument("--seed", type=_count(0), required=True, help="the seed (an integer ≥ 0)")
    variants.add_argument("--cases", type=_cases, default=None, metavar="CASES",
                          help="exercise 2's cases that may occur, e.g. secant,tangent (default: all three)")
    variants.add_argument("--out", metavar="DIR",
                          help="write per variant a question sheet and a handout (Markdown, LaTeX), questions.tex "
                               "(every sheet, one a page) and the answer key to DIR")
    variants.add_argument("--roster", metavar="NAMES.csv",
                          help="a CSV with a student column: each student gets a variant in order and a fresh code, "
                               "written to DIR/roster.csv (student, code, variant) and on their question sheet")
    variants.add_argument("--json", action="store_true", help='{"seed", "variants": [{"id", "note", …}]}')
    variants.set_defaults(run=_variants)


def _grade(args):
    from .answers.grade import MalformedFile, check_scores, grade, gradebook, read_submissions, results_csv, summary
    from .present.progress import bar

    try:
        header, rows = read_submissions(args.submissions)
        scores = check_scores(_read_json(args.scores)) if args.scores else None
    except (MalformedFile, ValueError) as error:
        print(f"derivations grade: {error}", file=sys.stderr)
        return 2
    with bar(len(rows), "grading") as tick:
        verdicts = grade(header, rows, workers=args.workers, scores=scores, progress=tick)
    table = results_csv(header, rows, verdicts)
    book = gradebook(header, rows, verdicts)
    if args.gradebook:
        with open(args.gradebook, "w", encoding="utf-8", newline="") as out:
            out.write(book.csv())
    if args.out:
        with open(args.out, "w", encoding="utf-8", newline="") as out:
            out.write(table)
        print(summary(header, rows, verdicts, book))
    else:
        sys.stdout.write(table)
        print(summary(header, rows, verdicts, book), file=sys.stderr)
    return 0


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as stream:
            return json.load(stream)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"scores: cannot read {path} as JSON ({error})") from None


def _add_grade(commands):
    grade = commands.add_parser(
        "grade", help="grade a class's answers from one CSV (student, variant, quantity, answer)",
        description="Every row is kept, in order, with verdict, code, score and feedback added; a later answer "
                    "that follows from the student's own wrong earlier one is carried_forward (partial credit).")
    grade.add_argument("submissions", metavar="SUBMISSIONS.csv",
                       help="columns student, variant, quantity, answer; comma, semicolon or tab separated")
    grade.add_argument("--out", metavar="RESULTS.csv", help="write the results here (default: standard output)")
    grade.add_argument("--gradebook", metavar="BOOK.csv",
                       help="write one row per student: a column per quantity graded, total, out_of")
    grade.add_argument("--workers", type=_count(1), default=None, help="processes judging answers (default: all cores)")
    grade.add_argument("--scores", metavar="FILE.json",
                       help='scores per quantity and code, e.g. {"*": {"carried_forward": 0.4}}')
    grade.set_defaults(run=_grade)


COMMANDS = (_add_verify, _add_render, _add_stress, _add_bench, _add_check, _add_equiv, _add_working, _add_serve,
            _add_variants, _add_grade, _add_warm)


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
    try:
        return args.run(args)
    except BrokenPipeError:  # the reader stopped early (``| head``): no traceback, and none at exit either
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
