r"""LaTeX answers through the same safe path: a whitelist of commands rewritten to plain text, then ``parse``.

Accepted: ``\frac``, ``\dfrac``, ``\tfrac``, ``\sqrt``, ``\sqrt[n]``, ``\cdot``, ``\times``, ``\left``/``\right``,
``\left|…\right|`` (abs), ``\langle``/``\rangle`` (a vector), ``^{…}``, ``_{…}`` on names (``d_1`` is ``d1``),
``\pi``, ``\mathrm{e}``, the trigonometric functions, ``\exp``, ``\ln``, ``\log`` and the matrix environments
``bmatrix``, ``pmatrix``, ``matrix``. Any other command (``\input``, ``\def``, …) is an error naming it.
"""

import re
from dataclasses import replace

from .limits import DEFAULT, LimitError
from .parse import parse
from .tokens import ParseError, check_nesting

TOKEN = re.compile(r"\\[A-Za-z]+|\\.|[{}]|[^\\{}]", re.DOTALL)
REPLACE = {r"\cdot": "*", r"\times": "*", r"\ast": "*", r"\div": "/", r"\pi": " pi ", r"\left": "", r"\right": "",
           r"\,": " ", r"\;": " ", r"\:": " ", r"\!": "", r"\ ": " ", r"\quad": " ", r"\qquad": " ",
           r"\bigl": "", r"\bigr": "", r"\Bigl": "", r"\Bigr": "", r"\top": "T", r"\langle": "⟨", r"\rangle": "⟩"}
FUNCTIONS = {r"\sin": "sin", r"\cos": "cos", r"\tan": "tan", r"\sec": "sec", r"\csc": "csc", r"\cot": "cot",
             r"\arcsin": "asin", r"\arccos": "acos", r"\arctan": "atan", r"\exp": "exp", r"\ln": "ln",
             r"\log": "log"}
FRACTIONS = (r"\frac", r"\dfrac", r"\tfrac")
ENVIRONMENTS = ("bmatrix", "pmatrix", "matrix")
JUXTAPOSED = re.compile(r"'(\S+) (\S+)' read as '\1\*\2'")  # 2\sqrt{2} is how LaTeX writes a product
GROWTH = 8  # the plain text of a LaTeX answer is at most this many times longer than the LaTeX


def looks_like_latex(text):
    return "\\" in text or text.strip().startswith("$")


def parse_latex(text, vocabulary, limits=DEFAULT):
    """Parse a LaTeX answer: check its length and nesting, rewrite it to plain text, parse that; a product written
    by juxtaposition (``2\\sqrt{2}``, ``2 x``) is LaTeX's own way of writing one, so it earns no note."""
    if len(text) > limits.length:
        raise LimitError("length", f"the answer has {len(text)} characters, beyond the limit {limits.length}")
    check_nesting(text, limits)
    parsed = parse(to_plain(text, limits), vocabulary, limits, length=GROWTH * limits.length)
    return replace(parsed, notes=tuple(note for note in parsed.notes if not JUXTAPOSED.fullmatch(note)))


def to_plain(text, limits=DEFAULT):
    """The plain-text reading of a LaTeX answer; groups and environments nest at most ``limits.depth`` deep."""
    text = text.strip()
    for opening, closing in (("$$", "$$"), ("$", "$"), (r"\(", r"\)"), (r"\[", r"\]")):
        if text.startswith(opening) and text.endswith(closing) and len(text) >= len(opening) + len(closing):
            text = text[len(opening):len(text) - len(closing)]
            break
    reader = _Reader(TOKEN.findall(text), limits)
    plain = reader.until(())
    if reader.index < len(reader.tokens):
        raise ParseError(f"unexpected {reader.tokens[reader.index]!r} in the LaTeX")
    return plain


class _Reader:
    """Token by token; ``one`` reads one unit (a token, a group, a command with its arguments)."""

    def __init__(self, tokens, limits):
        self.tokens, self.index = tokens, 0
        self.limits, self.depth = limits, 0

    def peek(self):
        return self.tokens[self.index] if self.index < len(self.tokens) else None

    def take(self):
        token = self.peek()
        if token is None:
            raise ParseError("the LaTeX ends too early")
        self.index += 1
        return token

    def until(self, stops):
        """Plain text up to (not including) a token in ``stops`` or the end."""
        out = []
        while self.peek() is not None and self.peek() not in stops:
            out.append(self.one())
        return "".join(out)

    def group(self):
        """A ``{…}`` group or a single token, as plain text."""
        while self.peek() is not None and self.peek().isspace():
            self.take()
        if self.peek() == "{":
            self.take()
            inner = self.until(("}",))
            self.take()
            return inner
        return self.one()

    def one(self):
        self.depth += 1
        if self.depth > 2 * self.limits.depth:
            raise LimitError("depth", f"the LaTeX nests deeper than the limit {self.limits.depth}")
        try:
            return self.unit(self.take())
        finally:
            self.depth -= 1

    def unit(self, token):
        if token == "^":
            exponent = self.group().strip()
            return "^T" if exponent == "T" else f"^({exponent})"
        if token == "_":
            subscript = self.group().strip()
            if not subscript.isalnum():
                raise ParseError(f"a subscript must be letters or digits, as in d_1, got {subscript!r}")
            return subscript
        if token == "{":
            inner = self.until(("}",))
            self.take()
            return f"({inner})"
        if token == "}":
            raise ParseError("unbalanced '}' in the LaTeX")
        if token in ("&", r"\\"):
            raise ParseError(f"{token!r} outside a matrix environment")
        if not token.startswith("\\"):
            return token
        if token in (r"\left", r"\right") and self.peek() == "|":
            self.take()
            return " abs(" if token == r"\left" else ")"
        if token in REPLACE:
            return REPLACE[token]
        if token in FRACTIONS:
            numerator, denominator = self.group(), self.group()
            return f"(({numerator})/({denominator}))"
        if token == r"\sqrt":
            return self.sqrt()
        if token in FUNCTIONS:
            return self.function(FUNCTIONS[token])
        if token in (r"\mathrm", r"\mathsf", r"\operatorname", r"\text"):
            name = self.group().strip()
            if not name.isalpha():
                raise ParseError(f"{token}{{…}} must hold a name, got {name!r}")
            return f" {name} "
        if token == r"\begin":
            return self.environment()
        raise ParseError(f"unsupported LaTeX command {token}")

    def sqrt(self):
        if self.peek() == "[":
            self.take()
            order = self.until(("]",))
            self.take()
            return f" root({self.group()}, {order})"
        return f" sqrt({self.group()})"

    def function(self, name):
        while self.peek() is not None and self.peek().isspace():
            self.take()
        if self.peek() in ("(", r"\left"):
            return f" {name}"
        return f" {name}({self.group()})"

    def environment(self):
        name = self.group().strip()
        if name not in ENVIRONMENTS:
            raise ParseError(f"unsupported LaTeX environment {name!r}; use one of {', '.join(ENVIRONMENTS)}")
        rows, cells = [], []
        while True:
            cells.append(self.until(("&", r"\\", r"\end")).strip())
            token = self.take()
            if token == "&":
                continue
            rows.append(cells)
            cells = []
            if token == r"\end":
                if self.group().strip() != name:
                    raise ParseError(f"\\begin{{{name}}} is closed by a different \\end")
                break
        if rows and rows[-1] == [""] and len(rows) > 1:
            rows.pop()  # a trailing \\ before \end
        if len({len(r) for r in rows}) != 1:
            raise ParseError(f"the rows of the {name} have different lengths")
        if len(rows[0]) == 1:
            return "[" + ", ".join(r[0] for r in rows) + "]"
        return "[" + ", ".join("[" + ", ".join(r) + "]" for r in rows) + "]"
