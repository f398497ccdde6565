"""Questions of one student's variant: the expected value at the variant's numbers, and the case as a word."""

from functools import lru_cache

from ..sheet import exercise2
from ..sheet.variants import CASES, variant
from .context import EQUATIONS, Context
from .interpret import Interpreted
from .tokens import ParseError
from .verdict import Verdict

CASE = "exercise2.case"
SHEET_CASE = "exercise2.case depends on the numbers: check it against a variant (--variant ID)"


@lru_cache(maxsize=1 << 14)
def question(quantity, identifier):
    """The Context of ``quantity`` in variant ``identifier``; ValueError names an unknown variant or quantity."""
    found = variant(identifier)
    expected = found.expected(quantity)
    symbols = {}
    if str(quantity).startswith("exercise2."):
        symbols = {str(s): s for s in (exercise2.t, exercise2.x, exercise2.y, exercise2.z)}
    return Context(str(quantity), expected, symbols, equation=quantity in EQUATIONS)


def case_verdict(answer, identifier):
    """The case answer ('secant', 'tangent' or 'miss') against the variant's, which D² − r² decides exactly."""
    if not isinstance(answer, str):
        return Verdict.of("invalid", f"the answer must be text, got {type(answer).__name__}", method="type")
    try:
        expected = variant(identifier).case
    except ValueError as error:
        return Verdict.of("invalid", str(error), method="variant")
    word = answer.strip().lower()
    shown = answer[:40]
    if word not in CASES:
        return Verdict.of("invalid", f"expected one of {', '.join(CASES)}, got {shown!r}", method="case", answer=shown)
    if word == expected:
        return Verdict.of("correct", method="the case decided exactly from D² − r²", answer=shown)
    return Verdict.of("incorrect", ": compare D² with r² again", method=f"the case is not {word}", answer=shown)


def case_read(answer, identifier):
    """The case word as read, for a preview; ValueError without a variant or with an unknown one, ParseError
    for a word that is not a case."""
    if identifier is None:
        raise ValueError(SHEET_CASE)
    variant(identifier)
    word = answer.strip().lower()
    if word not in CASES:
        raise ParseError(f"expected one of {', '.join(CASES)}, got {answer[:40]!r}")
    return Interpreted(word, rf"\text{{{word}}}",
                       f'<math xmlns="http://www.w3.org/1998/Math/MathML" display="block"><mtext>{word}</mtext></math>')


def sheet_case_verdict():
    """exercise2.case without a variant: the sheet's ray has no numbers, so there is no case to check."""
    return Verdict.of("invalid", SHEET_CASE, method="case")

