"""The printers of a parse tree: what an answer was read as (text, LaTeX, MathML) and plain text for messages.

The printers walk the parse tree, not a SymPy value, so ``(1+√2)/3`` stays (1 + √2)/3 (SymPy's normal form
would be 1/3 + √2/3); parentheses appear where the tree needs them. Names and numbers come from the
parser's whitelist; they are escaped all the same.
"""

import html
import re
from dataclasses import dataclass

NAME = re.compile(r"([A-Za-z]+?)(\d*)")
GREEK = {"pi": ("π", r"\pi")}
FUNCTION_NAMES = {"asin": "arcsin", "acos": "arccos", "atan": "arctan", "ln": "ln"}
SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")
ATOMIC = 9  # the level of a node that never needs parentheses
PRECEDENCE = {"eq": 0, "add": 1, "sub": 1, "mul": 2, "div": 2, "cross": 2, "neg": 3, "pow": 4}
VECTOR_ALGEBRA = ("dot", "norm", "cross")


@dataclass(frozen=True)
class Interpreted:
    """The parsed answer as plain text, LaTeX and a MathML ``<math>`` element."""

    text: str
    latex: str
    mathml: str

    def to_json(self):
        return {"text": self.text, "latex": self.latex, "mathml": self.mathml}


def interpret(tree):
    """The three renderings of a parse tree."""
    return Interpreted(_Text().show(tree), _Latex().show(tree),
                       '<math xmlns="http://www.w3.org/1998/Math/MathML" display="block">'
                       f"{_MathML().show(tree)}</math>")


def unparse(node, most=60):
    """Plain ASCII text for a tree, with the parentheses it needs (hints and messages quote it); shortened to about
    ``most`` characters."""
    text = _Plain().show(node)
    return text if len(text) <= most else text[:most - 1] + "…"


def _binding(node):
    """The precedence of a node; u × v binds like a product."""
    key = "cross" if node[0] == "call" and node[1] == "cross" else node[0]
    return PRECEDENCE.get(key, ATOMIC)


def _has_norm(node):
    """Whether a tree holds a norm anywhere (iterative: trees can be deep)."""
    stack = [node]
    while stack:
        part = stack.pop()
        if part[0] == "call" and part[1] == "norm":
            return True
        for child in part[1:]:
            if isinstance(child, tuple):
                stack.append(child)
            elif isinstance(child, list):
                stack.extend(c for item in child for c in (item if isinstance(item, list) else [item]))
    return False


def _juxtaposed(left, right):
    """2x, 2√2, 3(x + 1): a number before a name, root or group reads without a sign."""
    root = right[0] == "call" and right[1] in ("sqrt", "cbrt")
    return left[0] == "int" and (right[0] in ("name", "const", "add", "sub") or root)


class _Printer:
    """One method per node kind; ``wrap`` adds parentheses when a child binds more loosely than its place needs."""

    def show(self, node):
        kind = node[0]
        if kind in ("add", "sub", "eq"):
            left, right = node[1], node[2]
            return self.infix(self.wrap(left, PRECEDENCE[kind]), kind, self.wrap(right, PRECEDENCE[kind] + 1))
        if kind == "mul":
            left, right = node[1], node[2]
            return self.product(self.wrap(left, 2), self.wrap(right, 3), _juxtaposed(left, right))
        if kind == "neg":
            return self.negative(self.wrap(node[1], 3))
        if kind == "pow":
            return self.power(self.wrap(node[1], ATOMIC), node[2])
        if kind == "call" and node[1] in VECTOR_ALGEBRA:
            return self.algebra(node)
        return getattr(self, kind)(node)

    def algebra(self, node):
        """u × v, ‖u‖ and ⟨u, v⟩ in the sheet's notation."""
        name, args = node[1], node[2]
        if name == "cross":
            return self.product(self.wrap(args[0], 2), self.wrap(args[1], 3), None)
        if name == "norm":
            inner = self.show(args[0])  # ‖(‖d‖ + 1)‖: bars inside bars would have two readings
            return self.norm(self.parens(inner) if _has_norm(args[0]) else inner)
        return self.dot(*(self.show(a) for a in args))

    def wrap(self, node, level):
        text = self.show(node)
        return self.parens(text) if self.level(node) < level else text

    def level(self, node):
        """How tightly a node binds when printed (a fraction bar, a root or brackets group by themselves)."""
        return ATOMIC - 1 if node[0] == "div" else _binding(node)

    def T(self, node):
        inner = node[1]
        body = self.row(inner[1]) if inner[0] == "vec" else self.wrap(inner, ATOMIC)
        return self.transposed(body)

    def vec(self, node):
        return self.matrix([[e] for e in node[1]])

    def mat(self, node):
        return self.matrix(node[1])

    def row(self, entries):
        return self.matrix([entries])


class _Text(_Printer):
    def level(self, node):
        """a/b is written inline: it binds like a product; √2 without parentheses takes no exponent."""
        if node[0] == "call" and node[1] in ("sqrt", "cbrt") and node[2][0][0] in ("int", "name", "const"):
            return ATOMIC - 1
        return _binding(node)

    def int(self, node):
        return str(node[1])

    dec = int

    def const(self, node):
        return GREEK.get(node[1], (node[1],))[0]

    def name(self, node):
        return node[1]

    def infix(self, a, kind, b):
        return a + {"add": " + ", "sub": " − ", "eq": " = "}[kind] + b

    def product(self, a, b, juxtaposed):
        return a + ("" if juxtaposed else " × " if juxtaposed is None else "·") + b

    def negative(self, a):
        return "−" + a

    def dot(self, u, v):
        return f"⟨{u}, {v}⟩"

    def norm(self, u):
        return f"‖{u}‖"

    def div(self, node):
        """a/b inline; a denominator √3 needs no parentheses (ATOMIC − 1 is a root of an atom's level)."""
        return self.wrap(node[1], 2) + "/" + self.wrap(node[2], ATOMIC - 1)

    def power(self, base, exponent):
        text = self.show(exponent)
        if re.fullmatch(r"−?\d{1,3}", text):
            return base + text.replace("−", "-").translate(SUPERSCRIPTS)
        return base + "^" + self.wrap(exponent, ATOMIC)

    def call(self, node):
        name, args = node[1], node[2]
        if name in ("sqrt", "cbrt"):
            sign, argument = "√" if name == "sqrt" else "∛", self.show(args[0])
            return sign + (argument if args[0][0] in ("int", "name", "const") else self.parens(argument))
        return FUNCTION_NAMES.get(name, name) + self.parens(", ".join(self.show(a) for a in args))

    def parens(self, text):
        return f"({text})"

    def matrix(self, rows):
        if all(len(r) == 1 for r in rows):
            return "[" + ", ".join(self.show(r[0]) for r in rows) + "]"
        if len(rows) == 1:
            return "[[" + ", ".join(self.show(e) for e in rows[0]) + "]]"
        return "[" + "; ".join(", ".join(self.show(e) for e in r) for r in rows) + "]"

    def row(self, entries):
        return "(" + ", ".join(self.show(e) for e in entries) + ")"

    def transposed(self, body):
        return body + "ᵀ"


class _Latex(_Printer):
    FUNCTIONS = {"sin": r"\sin", "cos": r"\cos", "tan": r"\tan", "sec": r"\sec", "csc": r"\csc", "cot": r"\cot",
                 "asin": r"\arcsin", "acos": r"\arccos", "atan": r"\arctan", "arcsin": r"\arcsin",
                 "arccos": r"\arccos", "arctan": r"\arctan", "exp": r"\exp", "log": r"\log", "ln": r"\ln"}

    def int(self, node):
        return str(node[1])

    def dec(self, node):
        return node[1]

    def const(self, node):
        return GREEK.get(node[1], (None, "e"))[1]

    def name(self, node):
        letters, digits = NAME.fullmatch(node[1]).groups()
        letters = letters if len(letters) == 1 else rf"\mathrm{{{letters}}}"
        return f"{letters}_{{{digits}}}" if digits else letters

    def infix(self, a, kind, b):
        return a + {"add": " + ", "sub": " - ", "eq": " = "}[kind] + b

    def product(self, a, b, juxtaposed):
        return a + (" " if juxtaposed else r" \times " if juxtaposed is None else r" \cdot ") + b

    def dot(self, u, v):
        return rf"\langle {u}, {v} \rangle"

    def norm(self, u):
        return rf"\lVert {u} \rVert"

    def negative(self, a):
        return "-" + a

    def div(self, node):
        return rf"\frac{{{self.show(node[1])}}}{{{self.show(node[2])}}}"

    def power(self, base, exponent):
        return f"{base}^{{{self.show(exponent)}}}"

    def call(self, node):
        name, args = node[1], [self.show(a) for a in node[2]]
        if name == "sqrt":
            return rf"\sqrt{{{args[0]}}}"
        if name == "cbrt":
            return rf"\sqrt[3]{{{args[0]}}}"
        if name == "root":
            return rf"\sqrt[{args[1]}]{{{args[0]}}}"
        if name == "abs":
            return rf"\left|{args[0]}\right|"
        command = self.FUNCTIONS.get(name, rf"\operatorname{{{name}}}")
        return command + self.parens(", ".join(args))

    def parens(self, text):
        return rf"\left({text}\right)"

    def matrix(self, rows):
        body = r" \\ ".join(" & ".join(self.show(e) for e in r) for r in rows)
        return rf"\begin{{bmatrix}} {body} \end{{bmatrix}}"

    def transposed(self, body):
        return body + r"^{\mathsf{T}}"


class _MathML(_Printer):
    OPERATORS = {"add": "+", "sub": "−", "eq": "="}

    def int(self, node):
        return f"<mn>{node[1]}</mn>"

    def dec(self, node):
        return f"<mn>{html.escape(node[1])}</mn>"

    def const(self, node):
        return f"<mi>{GREEK.get(node[1], (node[1],))[0]}</mi>"

    def name(self, node):
        letters, digits = NAME.fullmatch(node[1]).groups()
        letters = html.escape(letters)
        return f"<msub><mi>{letters}</mi><mn>{digits}</mn></msub>" if digits else f"<mi>{letters}</mi>"

    def infix(self, a, kind, b):
        return f"<mrow>{a}<mo>{self.OPERATORS[kind]}</mo>{b}</mrow>"

    def product(self, a, b, juxtaposed):
        sign = "×" if juxtaposed is None else "&#x2062;" if juxtaposed else "·"
        return f"<mrow>{a}<mo>{sign}</mo>{b}</mrow>"

    def dot(self, u, v):
        return f"<mrow><mo>⟨</mo>{u}<mo>,</mo>{v}<mo>⟩</mo></mrow>"

    def norm(self, u):
        return f"<mrow><mo>‖</mo>{u}<mo>‖</mo></mrow>"

    def negative(self, a):
        return f"<mrow><mo>−</mo>{a}</mrow>"

    def div(self, node):
        return f"<mfrac><mrow>{self.show(node[1])}</mrow><mrow>{self.show(node[2])}</mrow></mfrac>"

    def power(self, base, exponent):
        return f"<msup><mrow>{base}</mrow><mrow>{self.show(exponent)}</mrow></msup>"

    def call(self, node):
        name, args = node[1], [self.show(a) for a in node[2]]
        if name == "sqrt":
            return f"<msqrt>{args[0]}</msqrt>"
        if name in ("cbrt", "root"):
            order = "<mn>3</mn>" if name == "cbrt" else args[1]
            return f"<mroot><mrow>{args[0]}</mrow><mrow>{order}</mrow></mroot>"
        if name == "abs":
            return f"<mrow><mo>|</mo>{args[0]}<mo>|</mo></mrow>"
        label = html.escape(FUNCTION_NAMES.get(name, name))
        return f"<mrow><mi>{label}</mi><mo>&#x2061;</mo>{self.parens('<mo>,</mo>'.join(args))}</mrow>"

    def parens(self, text):
        return f"<mrow><mo>(</mo>{text}<mo>)</mo></mrow>"

    def matrix(self, rows):
        body = "".join("<mtr>" + "".join(f"<mtd>{self.show(e)}</mtd>" for e in r) + "</mtr>" for r in rows)
        return f"<mrow><mo>[</mo><mtable>{body}</mtable><mo>]</mo></mrow>"

    def transposed(self, body):
        return f"<msup><mrow>{body}</mrow><mi mathvariant=\"sans-serif\">T</mi></msup>"


class _Plain(_Printer):
    """The answer language itself (``sqrt(2)``, ``x^2``, ``a*b``): what a student can type back."""

    SPELLING = {"add": " + ", "sub": " - ", "eq": " = "}

    def level(self, node):
        return ATOMIC if node[0] == "call" else _binding(node)

    def int(self, node):
        return str(node[1])

    dec = const = name = int

    def algebra(self, node):
        """dot(u, v), norm(u), cross(u, v): what a student can type."""
        return self.call(node)

    def infix(self, a, kind, b):
        return a + self.SPELLING[kind] + b

    def product(self, a, b, juxtaposed):
        return a + "*" + b

    def negative(self, a):
        return "-" + a

    def div(self, node):
        return self.wrap(node[1], 2) + "/" + self.wrap(node[2], 3)

    def power(self, base, exponent):
        return base + "^" + self.wrap(exponent, PRECEDENCE["pow"])

    def call(self, node):
        return f"{node[1]}({', '.join(self.show(a) for a in node[2])})"

    def T(self, node):
        return self.wrap(node[1], PRECEDENCE["pow"] + 1) + "^T"

    def vec(self, node):
        return "[" + ", ".join(self.show(e) for e in node[1]) + "]"

    def mat(self, node):
        return "[" + ", ".join("[" + ", ".join(self.show(e) for e in row) + "]" for row in node[1]) + "]"

    def parens(self, text):
        return f"({text})"
