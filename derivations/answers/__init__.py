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

``check_working(text, exercise=...)`` checks a student's working line by line (``working``).

Feedback codes: correct, correct_unsimplified, approximate, not_normalized, wrong_sign, conjugate,
wrong_dimension, incorrect, carried_forward (grading: it follows from the student's own earlier wrong
answer), undecided (equal at sample points but not proved: not accepted), invalid.
"""

from . import variant as variants
from .build import is_matrix
from .context import Context, context, names
from .errors import ParseError
from .interpret import Interpreted, interpret
from .limits import DEFAULT, LimitError, Limits
from .parse import Vocabulary
from .run import parse_answer, run, unnamed
from .teacher import teacher_context
from .verdict import CODES, Verdict
from .working import Working, check_working, working_for

__all__ = ["check", "check_working", "working_for", "equivalent", "names", "Verdict", "Working", "Limits",
           "LimitError", "ParseError", "Context", "CODES", "Interpreted", "read"]


def check(quantity, answer, *, variant=None, limits=DEFAULT):
    """Check an answer (text or LaTeX) to a named result such as ``exercise1.cos_angle``; never raises on the answer.

    ``variant`` is a variant's id (``derivations variants``): the answer is checked against its numbers, and
    an unknown id or a quantity the variant lacks is an ``invalid`` Verdict with the reason.

    >>> check("exercise1.cos_angle", "(1+sqrt(2))/3").correct
    True
    """
    if quantity == variants.CASE:
        return variants.case_verdict(answer, variant) if variant is not None else variants.sheet_case_verdict()
    if variant is None:
        question = context(quantity)
    else:
        try:
            question = variants.question(quantity, variant)
        except ValueError as error:
            return Verdict.of("invalid", str(error), method="variant")
    return run(answer, question, _vocabulary(question), limits)


def read(quantity, answer, *, variant=None, limits=DEFAULT):
    """What an answer to ``quantity`` is read as (text, LaTeX, MathML) and the notes on how; raises ParseError or
    LimitError with the parser's message, ValueError (as check's invalid verdict says) for an unknown variant or a
    quantity it lacks. Pure parsing, no SymPy work: fast enough for a preview at each keystroke."""
    if not isinstance(answer, str):
        raise ParseError(f"answer: expected text, got {type(answer).__name__}")
    if quantity == variants.CASE:
        return variants.case_read(answer, variant), ()
    question = context(quantity) if variant is None else variants.question(quantity, variant)
    text, named = unnamed(answer, question)
    parsed = parse_answer(text, _vocabulary(question), limits)
    return interpret(parsed.tree), named + parsed.notes


def _vocabulary(question):
    """The names of a catalog question; tuples are vectors where the expected value is one."""
    return Vocabulary(frozenset(question.names), vectors=is_matrix(question.expected))


def equivalent(student, teacher, *, assumptions=None, limits=DEFAULT):
    """Check a student's answer against a teacher's (text, LaTeX or SymPy), modulo assumptions (``"d1^2 = 1"``).

    >>> equivalent("(x-1)*(x^2+x+1)", "x^3-1").correct
    True
    """
    question = teacher_context(teacher, assumptions or (), limits)
    vocabulary = Vocabulary(frozenset(question.symbols), letters=True, vectors=is_matrix(question.expected))
    return run(student, question, vocabulary, limits)
