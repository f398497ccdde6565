"""A safe parser of plain-text answers: its own tokenizer and grammar, pure Python, producing a small tuple tree.

Nothing here evaluates text. Names must come from the whitelists below or the question's symbols; every
limit (length, nesting, nodes, literal size) is checked while reading, before any SymPy object exists.

The tree's nodes are tuples: ``("int", n)``, ``("dec", text)``, ``("const", "pi" | "e")``, ``("name", s)``,
``("neg", a)``, ``("add" | "sub" | "mul" | "div" | "pow", a, b)``, ``("call", f, [args])``,
``("vec", [entries])``, ``("mat", [[row], …])``, ``("T", a)`` (transpose) and ``("eq", lhs, rhs)``. With the
vector algebra of a working (``Vocabulary.algebra``): ⟨u, v⟩ and ``dot(u, v)`` are ``("call", "dot", [u, v])``,
‖u‖ and ``norm(u)`` are ``("call", "norm", [u])``, u × v and ``cross(u, v)`` are ``("call", "cross", [u, v])``.

Students' liberties are accepted and each reading is noted: implicit products (``2x``), roots of the next
atom (``sqrt 2``, ``√ 3``), tuples ``(a, b, c)`` and ``⟨a, b, c⟩`` as vectors where a vector is expected,
``cos²(x)``, Unicode maths (see ``unicode``). Forms with two readings (``1/2x``, ``√x²``, ``cos^-1(x)``) are
errors whose message shows both ways to write them.
"""

import re
from dataclasses import dataclass, field

from .errors import ParseError
from .interpret import unparse
from .limits import DEFAULT, LimitError, measure
from .tokens import check_nesting, tokens
from .unicode import spell

FUNCTIONS = {  # name: (fewest, most) arguments
    "sqrt": (1, 1), "cbrt": (1, 1), "root": (2, 2), "abs": (1, 1), "exp": (1, 1), "log": (1, 2), "ln": (1, 1),
    "sin": (1, 1), "cos": (1, 1), "tan": (1, 1), "sec": (1, 1), "csc": (1, 1), "cot": (1, 1),
    "asin": (1, 1), "acos": (1, 1), "atan": (1, 1), "arcsin": (1, 1), "arccos": (1, 1), "arctan": (1, 1),
}
VECTOR_FUNCTIONS = {"dot": (2, 2), "norm": (1, 1), "cross": (2, 2)}  # read only with Vocabulary.algebra
CONSTANTS = ("pi", "e")
ROOTS = {"√": "sqrt", "∛": "cbrt"}
LETTER = re.compile(r"[A-Za-z]\d*")
CROSS, BARS = "⨯", "‖"


@dataclass(frozen=True)
class Parsed:
    """A parsed answer: the tree, the notes on how it was read (implicit products), the names it uses."""

    tree: tuple
    notes: tuple = ()
    names: frozenset = field(default_factory=frozenset)


@dataclass(frozen=True)
class Vocabulary:
    """The names an answer may use: the question's symbols; ``letters`` adds every letter-and-digits name such
    as ``x`` or ``d1`` (for teachers' own questions); ``open`` lets any name but a function be a symbol (teachers);
    ``vectors`` says the answer is a vector, so that ``(a, b, c)`` and ``⟨a, b, c⟩`` are read as one; ``algebra``
    reads vector algebra (a student's working): ⟨u, v⟩, ‖u‖, u × v and dot, norm, cross."""

    symbols: frozenset = frozenset()
    open: bool = False
    letters: bool = False
    vectors: bool = False
    algebra: bool = False

    def known(self, name):
        if name in self.symbols or name in CONSTANTS:
            return True
        if self.letters and LETTER.fullmatch(name):
            return True
        return self.open and name not in FUNCTIONS


def parse(text, vocabulary=Vocabulary(), limits=DEFAULT, *, length=None):
    """Parse plain text into a tree within the limits; raise ParseError or LimitError naming the problem."""
    if not isinstance(text, str):
        raise ParseError(f"answer: expected text, got {type(text).__name__}")
    length = limits.length if length is None else length
    if len(text) > length:
        raise LimitError("length", f"the answer has {len(text)} characters, beyond the limit {length}")
    original = text
    if vocabulary.algebra:  # × is the cross product here, not the product that spell reads it as
        text = text.replace("×", CROSS)
    text, notes, origin = spell(text)
    check_nesting(text, limits, origin)
    found = list(tokens(text, limits, origin))
    if not found:
        raise ParseError("the answer is empty")
    reader = _Reader(found, vocabulary, limits, original)
    tree = reader.equation()
    if reader.peek() is not None:
        kind, value, position, _ = reader.peek()
        if value == ",":
            raise ParseError(f"',' at position {position} outside brackets: write a vector as [a, b, c], "
                             "and decimals with a point, as 0.5")
        raise ParseError(f"unexpected {value!r} at position {position}")
    measure(tree, limits)
    return Parsed(tree, tuple(dict.fromkeys(notes + reader.notes)), frozenset(reader.names))


class _Reader:
    """Recursive descent over the tokens; its depth and node count are bounded by the limits."""

    def __init__(self, tokens, vocabulary, limits, text):
        self.tokens, self.index, self.text = tokens, 0, text
        self.vocabulary, self.limits = vocabulary, limits
        self.depth, self.count = 0, 0
        self.notes, self.names = [], set()
        self.bare_root = None  # the token index just after a root written without parentheses (√2, sqrt 2)
        self.bars = 0  # how many ‖…‖ are open: inside one, ‖ closes it

    # tokens
    def peek(self, offset=0):
        index = self.index + offset
        return self.tokens[index] if index < len(self.tokens) else None

    def at(self, *values):
        token = self.peek()
        return token is not None and token[0] == "op" and token[1] in values

    def take(self):
        token = self.peek()
        if token is None:
            raise ParseError("the answer ends too early")
        self.index += 1
        return token

    def expect(self, value):
        token = self.peek()
        if token is None:
            raise ParseError(f"expected {value!r} at the end")
        if token[1] != value:
            raise ParseError(f"expected {value!r} at position {token[2]}, found {token[1]!r}")
        self.index += 1

    def node(self, *parts):
        self.count += 1
        if self.count > self.limits.nodes:
            raise LimitError("nodes", f"the answer has more than {self.limits.nodes} parts")
        return parts

    def enter(self):
        self.depth += 1
        if self.depth > 6 * self.limits.depth:
            raise LimitError("depth", f"the answer nests deeper than the limit {self.limits.depth}")

    # grammar
    def equation(self):
        left = self.expr()
        if self.at("="):
            self.take()
            right = self.expr()
            if self.at("="):
                raise ParseError(f"only one '=' is allowed (position {self.peek()[2]})")
            return self.node("eq", left, right)
        return left

    def expr(self):
        self.enter()
        node = self.term()
        while self.at("+", "-"):
            op = self.take()[1]
            node = self.node("add" if op == "+" else "sub", node, self.term())
        self.depth -= 1
        return node

    def term(self):
        start = self.index
        node, divided = self.unary(), False
        while True:
            if self.at(CROSS):
                self.take()
                node, divided = self.node("call", "cross", [node, self.unary()]), False
            elif self.at("*", "/"):
                op = self.take()[1]
                node, divided = self.node("mul" if op == "*" else "div", node, self.unary()), op == "/"
            elif self.starts_operand():
                before, after = self.peek(-1), self.peek()
                if divided:
                    operand = self.power()
                    written, (a, b, c) = self.source(start, self.index - 1), map(_group, (*node[1:], operand))
                    raise ParseError(f"'{written}' at position {after[2]} has two readings: write ({a}/{b})*{c} "
                                     f"or {a}/({b}*{c})")
                if self.bare_root == self.index:
                    root = self.source(self.index - 2, self.index)
                    self.notes.append(f"'{root}' read as '{unparse(node)}*{after[1]}'")
                elif not {before[1], after[1]} & {BARS, "⟨", "⟩"}:
                    self.notes.append(f"'{before[1]} {after[1]}' read as '{before[1]}*{after[1]}'")
                node = self.node("mul", node, self.power())
            else:
                return node

    def source(self, first, last):
        """The text of the tokens first..last (clipped), for messages."""
        first, last = max(first, 0), min(last, len(self.tokens) - 1)
        return self.text[self.tokens[first][2]:self.tokens[last][3]].strip()

    def starts_operand(self):
        token = self.peek()
        if token is None:
            return False
        if token[1] == BARS:
            return self.vocabulary.algebra and not self.bars
        return token[0] in ("number", "name") or (token[0] == "op" and token[1] in "([√∛⟨")

    def unary(self):
        self.enter()
        if self.at("-"):
            self.take()
            node = self.node("neg", self.unary())
        elif self.at("+"):
            self.take()
            node = self.unary()
        else:
            node = self.power()
        self.depth -= 1
        return node

    def power(self):
        self.enter()
        node = self.primary()
        if self.bare_root == self.index and self.at("^", "**"):
            root, atom = self.source(self.index - 2, self.index + 1), self.peek(-1)[1]
            raise ParseError(f"'{root}' at position {self.peek()[2]} has two readings: write √({atom}^n) for the "
                             f"root of the power or (√{atom})^n for the power of the root")
        while self.at("^", "**"):
            following = self.peek(1)
            if following is not None and following[:2] == ("name", "T") and not self.vocabulary.known("T"):
                self.index += 2
                node = self.node("T", node)
                continue
            self.take()
            node = self.node("pow", node, self.unary())
            break
        self.depth -= 1
        return node

    def primary(self):
        self.enter()
        kind, value, position, _ = self.take()
        if kind == "number":
            node = self.number(value)
        elif kind == "name":
            node = self.name(value, position)
        elif value == "(":
            node = self.parenthesised(position)
        elif value == "[":
            node = self.bracket(position)
        elif value == "⟨":
            node = self.angled(position)
        elif value in ROOTS:
            node = self.root(ROOTS[value], position)
        elif value == BARS and self.vocabulary.algebra and not self.bars:
            node = self.norm(position)
        else:
            raise ParseError(f"unexpected {value!r} at position {position}")
        self.depth -= 1
        return node

    def name(self, value, position):
        if value in FUNCTIONS or (value in VECTOR_FUNCTIONS and self.vocabulary.algebra):
            return self.call(value, position)
        if self.vocabulary.known(value):
            return self.atom(value)
        parts = _split(value, self.vocabulary)
        if parts is None:
            if self.at("("):
                raise ParseError(f"unknown function {value!r} at position {position}; "
                                 f"allowed: {', '.join(sorted(FUNCTIONS))}")
            allowed = sorted(self.vocabulary.symbols) + list(CONSTANTS)
            raise ParseError(f"unknown name {value!r} at position {position}; allowed names: {', '.join(allowed)}")
        self.notes.append(f"'{value}' read as '{'*'.join(parts)}'")
        node = self.atom(parts[0])
        for part in parts[1:]:
            node = self.node("mul", node, self.atom(part))
        return node

    def atom(self, name):
        if name in CONSTANTS:
            return self.node("const", name)
        self.names.add(name)
        return self.node("name", name)

    def call(self, name, position):
        if self.at("^", "**") and name in FUNCTIONS:
            return self.power_of_call(name, position)
        if not self.at("(") and name in ("sqrt", "cbrt"):
            return self.root(name, position)
        if not self.at("(") and FUNCTIONS.get(name) == (1, 1):
            return self.of_next_atom(name, position)
        if not self.at("("):
            raise ParseError(f"{name} needs parentheses, as in {name}(x), at position {position}")
        self.take()
        args = [self.expr()]
        while self.at(","):
            self.take()
            args.append(self.expr())
        self.expect(")")
        fewest, most = FUNCTIONS.get(name) or VECTOR_FUNCTIONS[name]
        if not fewest <= len(args) <= most:
            expected = str(fewest) if fewest == most else f"{fewest} or {most}"
            raise ParseError(f"{name} takes {expected} argument(s), got {len(args)} at position {position}")
        return self.node("call", name, args)

    def of_next_atom(self, name, position):
        """sin x is sin(x), noted; sin 2x, sin x^2 and sin x/2 have two readings: errors that show both."""
        start, token = self.index - 1, self.peek()
        if token is None or token[0] not in ("number", "name") or not (token[0] == "number"
                                                                         or self.vocabulary.known(token[1])):
            raise ParseError(f"{name} needs parentheses, as in {name}(x), at position {position}")
        self.take()
        argument = self.number(token[1]) if token[0] == "number" else self.atom(token[1])
        if self.starts_operand() or self.at("^", "**", "/"):
            op = "*" if self.starts_operand() else self.take()[1].replace("**", "^")
            rest = _group(self.power() if op == "*" else self.unary())
            raise ParseError(f"'{self.source(start, self.index - 1)}' at position {position} has two readings: "
                             f"write {name}({token[1]}{op}{rest}) or {name}({token[1]}){op}{rest}")
        self.notes.append(f"'{name} {token[1]}' read as '{name}({token[1]})'")
        return self.node("call", name, [argument])

    def bracket(self, position):
        """[a, b, c] and [a; b; c] are column vectors; [[a, b], [c, d]] and [a, b; c, d] are matrices."""
        rows = [[self.expr()]]
        while self.at(",", ";"):
            if self.take()[1] == ";":
                rows.append([])
            rows[-1].append(self.expr())
        self.expect("]")
        if len(rows) > 1:
            if any(e[0] in ("vec", "mat") for row in rows for e in row):
                raise ParseError(f"the list at position {position} mixes ';' and nested brackets: write a matrix "
                                 "as [[a, b], [c, d]] or as [a, b; c, d]")
            if len({len(r) for r in rows}) != 1:
                raise ParseError(f"the rows of the matrix at position {position} have different lengths")
            if all(len(r) == 1 for r in rows):
                return self.node("vec", [r[0] for r in rows])
            return self.node("mat", rows)
        entries = rows[0]
        rows = [e for e in entries if e[0] == "vec"]
        if not rows:
            return self.node("vec", entries)
        if len(rows) != len(entries):
            raise ParseError(f"the list at position {position} mixes rows and entries")
        if len({len(r[1]) for r in rows}) != 1:
            raise ParseError(f"the rows of the matrix at position {position} have different lengths")
        return self.node("mat", [r[1] for r in rows])

    def parenthesised(self, position):
        """(x) is a group; (a, b, c) is a vector where the answer is one. Inside, ‖ opens a norm again."""
        start, bars = self.index - 1, self.bars
        self.bars = 0
        first = self.expr()
        self.bars = bars
        if not self.at(","):
            self.expect(")")
            return first
        entries = [first]
        self.bars = 0
        while self.at(","):
            self.take()
            entries.append(self.expr())
        self.bars = bars
        self.expect(")")
        return self.listed(entries, start, "(a, b, c)")

    def angled(self, position):
        """⟨a, b, c⟩ is a vector where the answer is one (elsewhere it would be an inner product)."""
        start = self.index - 1
        entries = [self.expr()]
        while self.at(","):
            self.take()
            entries.append(self.expr())
        self.expect("⟩")
        if self.vocabulary.algebra and len(entries) == 2:
            return self.node("call", "dot", entries)
        return self.listed(entries, start, "⟨a, b, c⟩")

    def norm(self, position):
        """‖u‖, the norm: inside the bars a ‖ closes them (‖‖u‖v‖ would have two readings)."""
        self.bars += 1
        inner = self.expr()
        self.bars -= 1
        if not self.at(BARS):
            raise ParseError(f"the norm opened at position {position} is not closed by ‖")
        self.take()
        return self.node("call", "norm", [inner])

    def listed(self, entries, start, form):
        """A vector written as a tuple, noted; an error where the answer is not a vector, or rows are nested."""
        written, position = self.source(start, self.index - 1), self.tokens[start][2]
        if not self.vocabulary.vectors:
            raise ParseError(f"{written[:40]} at position {position} lists {len(entries)} values, but the answer is "
                             "a single value; write one expression (a ',' never stands for a decimal point)")
        if any(e[0] in ("vec", "mat") for e in entries):
            raise ParseError(f"a vector of vectors at position {position}: write a matrix as [[a, b], [c, d]]")
        self.notes.append(f"read {written} as a vector (the form {form})")
        return self.node("vec", entries)

    def root(self, name, position):
        """√(x), √x, √ 3, sqrt 2: a root of a parenthesised group, or of the next number or name alone."""
        token, written = self.peek(), self.tokens[self.index - 1][1]
        if token is not None and token[1] in ("(", *ROOTS):
            return self.node("call", name, [self.primary()])
        if token is None or token[0] not in ("number", "name") or token[1] in FUNCTIONS:
            raise ParseError(f"{name} at position {position} needs parentheses, as in {name}(x)")
        if token[0] == "name" and not self.vocabulary.known(token[1]):
            raise ParseError(f"'{self.source(self.index - 1, self.index)}' at position {position} has several "
                             f"readings: put the root's argument in parentheses, as {written}({token[1]})")
        self.take()
        argument = self.number(token[1]) if token[0] == "number" else self.atom(token[1])
        spaced = written not in ROOTS or token[2] > position + 1
        if spaced:
            self.notes.append(f"'{self.source(self.index - 2, self.index - 1)}' read as '{name}({token[1]})'")
        self.bare_root = self.index
        return self.node("call", name, [argument])

    def number(self, value):
        return self.node("int", int(value)) if value.isdigit() else self.node("dec", value)

    def power_of_call(self, name, position):
        """cos^2(x) is cos(x)^2, noted; cos^-1(x) has two readings and is an error that shows both."""
        self.take()
        exponent = self.unary()
        if exponent == ("neg", ("int", 1)):
            inverse = f"a{name}(x) for the inverse or " if f"a{name}" in FUNCTIONS else ""
            raise ParseError(f"'{name}^-1' at position {position} has two readings: write {inverse}"
                             f"1/{name}(x) for the reciprocal")
        if exponent[0] != "int" or not self.at("("):
            raise ParseError(f"write a power of {name} as {name}(x)^n, at position {position}")
        self.notes.append(f"'{name}^{exponent[1]}(…)' read as '{name}(…)^{exponent[1]}'")
        return self.node("pow", self.call(name, position), exponent)


def _group(node):
    """The plain text of a node, in parentheses unless it is a single number, name or call."""
    text = unparse(node, most=30)
    return text if node[0] in ("int", "dec", "const", "name", "call") else f"({text})"


def _split(name, vocabulary):
    """A run of letters such as ``rt`` as known names ``r*t`` (longest first), or None; never into functions."""
    if vocabulary.open:
        return None
    known = sorted(vocabulary.symbols | set(CONSTANTS), key=len, reverse=True)
    parts, rest = [], name
    while rest:
        match = next((k for k in known if rest.startswith(k)), None)
        if match is None:
            return None
        parts.append(match)
        rest = rest[len(match):]
    return parts
