"""One answer through the pipeline: parse within the limits, build and judge in the guarded worker, a Verdict."""

import re
from dataclasses import replace

import sympy as sp

from . import guard
from .errors import ParseError
from .interpret import interpret
from .judge import judge, result
from .latex import looks_like_latex, parse_latex
from .limits import LimitError
from .parse import parse
from .verdict import Verdict


def run(answer, question, vocabulary, limits):
    """Parse within the limits, then judge in the guarded worker; every outcome is a Verdict."""
    if not isinstance(answer, str):
        return Verdict.of("invalid", f"the answer must be text, got {type(answer).__name__}", method="type")
    shown = answer if len(answer) <= 200 else answer[:200] + "…"
    text, named = unnamed(answer, question)
    try:
        parsed = parse_answer(text, vocabulary, limits)
    except LimitError as error:
        return Verdict.of("invalid", f"{error} (limit: {error.limit})", method=f"limit: {error.limit}", answer=shown)
    except ParseError as error:
        return Verdict.of("invalid", str(error), method="syntax", answer=shown)
    parsed, interpreted = replace(parsed, notes=named + parsed.notes), interpret(parsed.tree)
    extra = {name: sp.Symbol(name, real=True) for name in parsed.names - set(question.names)}
    if extra:  # a teacher's question admits single-letter names the teacher's answer does not use
        question = replace(question, symbols={**question.symbols, **extra})
    outcome, finished = guard.bounded(lambda: judged(parsed, question), limits.seconds)
    if outcome is None:
        return Verdict.of("invalid", f"checking took longer than the time limit of {limits.seconds:g} s; "
                                     "write the answer in a simpler form", exact=False,
                          method="limit: seconds", answer=shown, notes=parsed.notes, interpreted=interpreted)
    method = outcome["method"] + ("" if finished else "; the time limit stopped further checks")
    return Verdict.of(outcome["code"], outcome["detail"], exact=outcome["exact"], method=method, answer=shown,
                      latex=outcome["latex"], notes=parsed.notes, interpreted=interpreted)


def unnamed(text, question):
    """``z = (1, …)`` answering z: the value after '=', noted; the name is blanked, so positions stay the same."""
    name = question.name.partition(".")[2]
    found = re.match(rf"\s*{re.escape(name)}\s*=(?!=)", text) if name and not question.equation else None
    if found is None:
        return text, ()
    return " " * found.end() + text[found.end():], (f"read '{name} = …' as the value of {name}",)


def parse_answer(text, vocabulary, limits):
    """LaTeX or plain text, by the package's own parsers; raises ParseError or LimitError."""
    if looks_like_latex(text):
        return parse_latex(text, vocabulary, limits)
    return parse(text, vocabulary, limits)


def judged(parsed, question):
    """The judge's results; an error keeps the best result so far, or becomes an invalid one.

    Numbers too large for SymPy to evaluate (OverflowError, MemoryError, RecursionError) are a limit;
    anything else is an internal error, reported as such so that tests can find it.
    """
    best = None
    try:
        for best in judge(parsed, question):
            yield best
    except (OverflowError, MemoryError, RecursionError) as error:
        if best is None:
            yield result("invalid", "its numbers are too large to evaluate", exact=False,
                         method=f"limit: size ({type(error).__name__})")
    except Exception as error:  # noqa: BLE001 - a student's answer must never raise out of check
        if best is None:
            yield result("invalid", f"the answer could not be checked ({type(error).__name__})",
                         exact=False, method=f"internal error: {type(error).__name__}: {str(error)[:200]}")
