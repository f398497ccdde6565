r"""Exact checks of untrusted answers: ``check("exercise1.cos_angle", "(1+sqrt(2))/3")``, ``equivalent(s, t)``.

The answer is read by the package's own parser (plain text or LaTeX), bounded by Limits before any SymPy
object exists, then built and judged in a forked worker that is killed at the wall-clock limit.

The language: integers, decimals (never exact), ``+ - * /``, ``^`` or ``**``, parentheses, ``sqrt cbrt
root(x, n) abs exp log ln``, trigonometric and inverse functions (``acos``/``arccos``), ``pi``, ``e``, the
question's symbols (``derivations check --list``), vectors ``[a, b, c]`` or ``[a; b; c]`` (``^T`` allowed),
matrices ``[[a, b], [c, d]]`` or ``[a, b; c, d]``, ``lhs = rhs`` where the question is an equation. As students
type: ``2sqrt(2)`` and ``2 x`` are products, ``sqrt 2`` and ``√ 3`` roots of the next atom, ``(a, b, c)`` and
``⟨a, b, c⟩`` vectors where a vector is expected, ``− × · ÷ π ² ³ ⁻¹ ᵀ cos⁻¹`` Unicode (each reading named in
the feedback); ``1/2x``, ``√x²`` and ``cos^-1(x)`` have two readings and are invalid, with both spellings.
LaTeX: ``\frac``, ``\sqrt``, ``\cdot``, ``\left( \right)``, ``bmatrix`` …. ``read`` gives what an answer
is read as (``Verdict.interpreted``: text, LaTeX, MathML) without checking it.

Feedback codes: correct, correct_unsimplified, approximate, not_normalized, wrong_sign, conjugate,
wrong_dimension, incorrect, undecided (equal at sample points but not proved: not accepted), invalid.
"""

import re
from dataclasses import replace

import sympy as sp

from . import guard
from .build import BuildError, Equation, build, is_matrix
from .context import Context, context, names
from .interpret import Interpreted, interpret
from .judge import judge, result
from .latex import looks_like_latex, parse_latex
from .limits import DEFAULT, LimitError, Limits
from .parse import ParseError, Vocabulary, parse
from .verdict import CODES, Verdict

__all__ = ["check", "equivalent", "names", "Verdict", "Limits", "LimitError", "ParseError", "Context", "CODES",
           "Interpreted", "read"]


def check(quantity, answer, *, limits=DEFAULT):
    """Check an answer (text or LaTeX) to a named result such as ``exercise1.cos_angle``; never raises on the answer.

    >>> check("exercise1.cos_angle", "(1+sqrt(2))/3").correct
    True
    """
    question = context(quantity)
    return _run(answer, question, _vocabulary(question), limits)


def read(quantity, answer, *, limits=DEFAULT):
    """What an answer to ``quantity`` is read as (text, LaTeX, MathML) and the notes on how; raises ParseError or
    LimitError with the parser's message. Pure parsing, no SymPy work: fast enough for a preview at each keystroke."""
    if not isinstance(answer, str):
        raise ParseError(f"answer: expected text, got {type(answer).__name__}")
    question = context(quantity)
    text, named = _unnamed(answer, question)
    parsed = _parse(text, _vocabulary(question), limits)
    return interpret(parsed.tree), named + parsed.notes


def _vocabulary(question):
    """The names of a catalog question; tuples are vectors where the expected value is one."""
    return Vocabulary(frozenset(question.names), vectors=is_matrix(question.expected))


def equivalent(student, teacher, *, assumptions=None, limits=DEFAULT):
    """Check a student's answer against a teacher's (text, LaTeX or SymPy), modulo assumptions (``"d1^2 = 1"``).

    >>> equivalent("(x-1)*(x^2+x+1)", "x^3-1").correct
    True
    """
    question = _teacher_context(teacher, assumptions or (), limits)
    vocabulary = Vocabulary(frozenset(question.symbols), letters=True, vectors=is_matrix(question.expected))
    return _run(student, question, vocabulary, limits)


def _run(answer, question, vocabulary, limits):
    """Parse within the limits, then judge in the guarded worker; every outcome is a Verdict."""
    if not isinstance(answer, str):
        return Verdict.of("invalid", f"the answer must be text, got {type(answer).__name__}", method="type")
    shown = answer if len(answer) <= 200 else answer[:200] + "…"
    text, named = _unnamed(answer, question)
    try:
        parsed = _parse(text, vocabulary, limits)
    except LimitError as error:
        return Verdict.of("invalid", f"{error} (limit: {error.limit})", method=f"limit: {error.limit}", answer=shown)
    except ParseError as error:
        return Verdict.of("invalid", str(error), method="syntax", answer=shown)
    parsed, interpreted = replace(parsed, notes=named + parsed.notes), interpret(parsed.tree)
    extra = {name: sp.Symbol(name, real=True) for name in parsed.names - set(question.names)}
    if extra:  # a teacher's question admits single-letter names the teacher's answer does not use
        question = replace(question, symbols={**question.symbols, **extra})
    outcome, finished = guard.bounded(lambda: _judged(parsed, question), limits.seconds)
    if outcome is None:
        return Verdict.of("invalid", f"checking took longer than the time limit of {limits.seconds:g} s; "
                                     "write the answer in a simpler form", exact=False,
                          method="limit: seconds", answer=shown, notes=parsed.notes, interpreted=interpreted)
    method = outcome["method"] + ("" if finished else "; the time limit stopped further checks")
    return Verdict.of(outcome["code"], outcome["detail"], exact=outcome["exact"], method=method, answer=shown,
                      latex=outcome["latex"], notes=parsed.notes, interpreted=interpreted)


def _unnamed(text, question):
    """``z = (1, …)`` answering z: the value after '=', noted; the name is blanked, so positions stay the same."""
    name = question.name.partition(".")[2]
    found = re.match(rf"\s*{re.escape(name)}\s*=(?!=)", text) if name and not question.equation else None
    if found is None:
        return text, ()
    return " " * found.end() + text[found.end():], (f"read '{name} = …' as the value of {name}",)


def _parse(text, vocabulary, limits):
    if looks_like_latex(text):
        return parse_latex(text, vocabulary, limits)
    return parse(text, vocabulary, limits)


def _judged(parsed, question):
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


def _teacher_context(teacher, assumptions, limits):
    """A Context for a teacher's own question; errors here are the teacher's and raise ValueError."""
    texts = [a for a in assumptions if isinstance(a, str)] + ([teacher] if isinstance(teacher, str) else [])
    names_used = set()
    parsed = {}
    for text in texts:
        try:
            parsed[text] = _parse(text, Vocabulary(open=True, vectors=True), limits)
        except (ParseError, LimitError) as error:
            raise ValueError(f"teacher: could not read {text[:60]!r}: {error}") from None
        names_used |= parsed[text].names
    symbols = {name: sp.Symbol(name, real=True) for name in names_used}
    expected = _teacher_value(teacher, parsed, symbols)
    equations = [_teacher_equation(a, parsed, symbols) for a in assumptions]
    symbols.update({str(s): s for e in (expected, *equations) for s in _symbols_of(e)})
    equation = isinstance(expected, Equation)
    if equation:
        expected = expected.lhs - expected.rhs
    unit = tuple(filter(None, (_unit_triple(e) for e in equations)))
    return Context("teacher", expected, symbols, tuple(equations), equation, unit=unit,
                   samplable=len(unit) == len(equations))


def _teacher_value(teacher, parsed, symbols):
    if isinstance(teacher, str):
        try:
            return build(parsed[teacher].tree, symbols).value
        except BuildError as error:
            raise ValueError(f"teacher: {error}") from None
    if isinstance(teacher, bool) or not isinstance(teacher, (int, sp.Basic, sp.MatrixBase)):
        raise ValueError(f"teacher: expected text or a SymPy expression, got {type(teacher).__name__}")
    if isinstance(teacher, sp.Equality):
        return Equation(teacher.lhs, teacher.rhs)
    if isinstance(teacher, sp.MatrixBase):
        return sp.ImmutableMatrix(teacher)
    return sp.Integer(teacher) if isinstance(teacher, int) else teacher


def _teacher_equation(assumption, parsed, symbols):
    if isinstance(assumption, sp.Equality):
        return assumption
    if isinstance(assumption, str):
        value = build(parsed[assumption].tree, symbols).value
        if isinstance(value, Equation):
            return sp.Eq(value.lhs, value.rhs, evaluate=False)
    raise ValueError(f"assumptions: expected equations such as 'd1^2+d2^2+d3^2 = 1', got {assumption!r}")


def _symbols_of(value):
    if isinstance(value, Equation):
        return value.lhs.free_symbols | value.rhs.free_symbols
    return value.free_symbols


def _unit_triple(equation):
    """(a, b, c) when the assumption says a² + b² + c² = 1 (points can then satisfy it exactly)."""
    difference = sp.expand(equation.lhs - equation.rhs)
    squares = [term.base for term in sp.Add.make_args(difference + 1)
               if term.is_Pow and term.exp == 2 and term.base.is_Symbol]
    if len(squares) == 3 and sp.expand(sum(s**2 for s in squares) - 1 - difference) == 0:
        return tuple(sorted(squares, key=str))
    return None

