"""A teacher's own question (``equivalent``): the expected value, its symbols and assumptions, as a Context."""

import sympy as sp

from .build import BuildError, Equation, build
from .context import Context
from .errors import ParseError
from .limits import LimitError
from .parse import Vocabulary
from .run import parse_answer


def teacher_context(teacher, assumptions, limits):
    """A Context for a teacher's own question; errors here are the teacher's and raise ValueError."""
    texts = [a for a in assumptions if isinstance(a, str)] + ([teacher] if isinstance(teacher, str) else [])
    names_used = set()
    parsed = {}
    for text in texts:
        try:
            parsed[text] = parse_answer(text, Vocabulary(open=True, vectors=True), limits)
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

