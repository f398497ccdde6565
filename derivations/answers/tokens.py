"""The answer language's tokens, each with where it stands in the student's text; brackets checked in one pass."""

import re

from .errors import ParseError
from .limits import DEFAULT, LimitError

TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<number>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z]+\d*)
  | (?P<op>\*\*|[-+*/^()\[\],;=√∛⟨⟩‖⨯])
""", re.VERBOSE)
OPENING, CLOSING = "([{⟨", ")]}⟩"


def check_nesting(text, limits=DEFAULT, origin=None):
    """Brackets must balance and nest at most ``limits.depth`` deep; one pass, no recursion. Positions in a
    message are ``origin[i]`` when given (where the character was in the student's text)."""
    stack = []
    for index, char in enumerate(text):
        position = origin[index] if origin is not None else index
        if char in OPENING:
            stack.append(char)
            if len(stack) > limits.depth:
                raise LimitError("depth", f"brackets nest deeper than the limit {limits.depth}")
        elif char in CLOSING:
            if not stack or OPENING.index(stack.pop()) != CLOSING.index(char):
                raise ParseError(f"unbalanced {char!r} at position {position}")
    if stack:
        raise ParseError(f"unclosed {stack[-1]!r}")


def tokens(text, limits, origin):
    """(kind, value, start, end) for each token, start and end in the student's text (``origin``); anything
    outside the language is an error at its position."""
    position = 0
    while position < len(text):
        match = TOKEN.match(text, position)
        if match is None:
            raise ParseError(f"unexpected character {text[position]!r} at position {origin[position]}")
        kind, value = match.lastgroup, match.group()
        if kind == "number":
            _check_number(value, limits)
        if kind != "space":
            yield kind, value, origin[position], origin[match.end() - 1] + 1
        position = match.end()


def _check_number(value, limits):
    """A literal has at most ``limits.digits`` digits and a decimal exponent within ``limits.exponent``."""
    mantissa, _, exponent = value.lower().partition("e")
    if sum(ch.isdigit() for ch in mantissa) > limits.digits:
        raise LimitError("digits", f"the number {value[:12]}… has more than {limits.digits} digits")
    if exponent and abs(int(exponent)) > limits.exponent:
        raise LimitError("exponent", f"the exponent of {value} is beyond the limit ±{limits.exponent}")
