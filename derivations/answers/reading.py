r"""One line of a student's working read into trees: its relation to the line before, ``or`` and ``±`` unfolded.

A line starts with ``=`` (an expression equal to the line before), ``⇔``/``<=>`` (an equation, or an ``or`` of
equations, with the same real solutions), ``⇒``/``=>`` (none gained), ``assume`` (an assumption), or nothing (the
first line). ``±`` is the pair of equations with + and with − (every ± of a line takes one sign, ∓ the other);
``+-`` and ``+/-`` are ± too. LaTeX lines may use ``\iff``, ``\Rightarrow``, ``\pm``, ``\|…\|``, ``\lVert``,
``\times``, ``\text{or}`` and ``&=``. The text is read by the package's own parsers only; positions in messages
point into the line as typed (plain text).
"""

import re
from dataclasses import dataclass

from .errors import ParseError
from .interpret import Interpreted, interpret
from .latex import looks_like_latex, parse_latex
from .parse import parse

RELATIONS = (("<=>", "⇔"), ("⇔", "⇔"), ("⟺", "⇔"), (r"\Longleftrightarrow", "⇔"), (r"\Leftrightarrow", "⇔"),
             (r"\iff", "⇔"), ("=>", "⇒"), ("⇒", "⇒"), ("⟹", "⇒"), (r"\Longrightarrow", "⇒"), (r"\Rightarrow", "⇒"),
             (r"\implies", "⇒"), ("=", "="))
ASSUME = re.compile(r"\s*assume\b:?", re.IGNORECASE)
SIGN = re.compile(r"\s*([A-Za-z])\s*(>=|≥|>)\s*0\s*")
LATEX = ((re.compile(r"\\(?:text|mathrm)\s*\{\s*or\s*\}|\\lor\b|\\vee\b"), " or "),
         (re.compile(r"\\[lr]Vert\b|\\Vert\b|\\\|"), "‖"), (re.compile(r"\\pm\b"), "±"), (re.compile(r"\\mp\b"), "∓"),
         (re.compile(r"\\times\b"), "×"))
PLUS_MINUS = (("+/-", "±  "), ("+-", "± "))
OR = re.compile(r"(?<![A-Za-z])or(?![A-Za-z])")


@dataclass(frozen=True)
class Reading:
    """A line as read: ``relation`` ("", "=", "⇔", "⇒", "assume"), ``kind`` ("expr", "eqs", "sign"), the trees (one
    per equation of an ``or``, two per ±), the notes on how it was read, and for a sign assumption (name, relation)."""

    relation: str
    kind: str
    trees: tuple = ()
    notes: tuple = ()
    sign: tuple = ()

    @property
    def interpreted(self):
        """The line as read (text, LaTeX, MathML), its relation first and the equations of an ``or`` joined."""
        if self.kind == "sign":
            shown = f"{self.sign[0]} {'>' if self.sign[1] == '>' else '≥'} 0"
            latex = r"\text{assume } " + shown.replace("≥", r"\geq")
            return Interpreted(f"assume {shown}", latex,
                               f'<math xmlns="http://www.w3.org/1998/Math/MathML"><mtext>assume {shown}</mtext></math>')
        parts = [interpret(tree) for tree in self.trees]
        lead = {"": "", "assume": "assume "}.get(self.relation, self.relation + " ")
        latex_lead = {"=": "= ", "⇔": r"\iff ", "⇒": r"\implies ", "assume": r"\text{assume } "}.get(self.relation, "")
        mathml = "<mtext> or </mtext>".join(p.mathml.split(">", 1)[1].rsplit("</math>", 1)[0] for p in parts)
        if lead:
            mathml = f"<mo>{lead.strip()}</mo>" + mathml
        return Interpreted(lead + " or ".join(p.text for p in parts),
                           latex_lead + r" \text{ or } ".join(p.latex for p in parts),
                           '<math xmlns="http://www.w3.org/1998/Math/MathML" display="block">' + mathml + "</math>")


def read(line, vocabulary, limits, *, first):
    """The Reading of one line; raises ParseError or LimitError with the parser's message."""
    relation, body = _relation(line)
    if relation == "" and not first:
        raise ParseError("start the line with '=' (equal to the line before), '⇔' (the same solutions), '⇒' (none "
                         "gained) or 'assume'")
    if relation in ("=", "⇔", "⇒") and first:
        raise ParseError(f"the first line is an expression or an equation, without {relation!r} before it")
    latex = looks_like_latex(body)
    if latex:
        body = _unwrapped(body)
        for pattern, spelled in LATEX:
            body = pattern.sub(spelled, body)
    if relation == "assume":
        sign = SIGN.fullmatch(body)
        if sign:
            return Reading("assume", "sign", sign=(sign.group(1), sign.group(2)))
    trees, notes = [], []
    for piece in _pieces(body):
        for branch in _branches(piece):
            parsed = parse_latex(branch, vocabulary, limits) if latex else parse(branch, vocabulary, limits)
            trees.append(parsed.tree)
            notes.extend(parsed.notes)
    equations = [tree[0] == "eq" for tree in trees]
    if all(equations):
        kind = "eqs"
    elif len(trees) == 1:
        kind = "expr"
    else:
        which = "± gives two values" if len(_pieces(body)) == 1 else "each side of 'or' must be an equation"
        raise ParseError(f"{which}: write an equation such as t = a ± b")
    if relation == "=" and kind == "eqs":
        raise ParseError("a line that starts with '=' holds one expression, without another '='")
    if relation == "assume" and (kind != "eqs" or len(trees) != 1):
        raise ParseError("an assumption is one equation, such as ‖d‖ = 1, or a sign, such as r > 0")
    return Reading(relation, kind, tuple(trees), tuple(dict.fromkeys(notes)))


def _relation(line):
    """The relation at the start of a line and the rest, the relation blanked so that positions stay the same."""
    found = ASSUME.match(line)
    if found:
        return "assume", " " * found.end() + line[found.end():]
    stripped = line.strip()
    if stripped.startswith("$"):  # LaTeX in dollars: positions are those of the plain text read from it anyway
        line = stripped.strip("$")
    offset = len(line) - len(line.lstrip())
    if line[offset:].startswith("&"):
        offset += 1
    offset += len(line[offset:]) - len(line[offset:].lstrip())
    rest = line[offset:]
    for written, relation in RELATIONS:
        if rest.startswith(written) and not (written[0] == "\\" and rest[len(written):][:1].isalpha()):
            end = offset + len(written)
            return relation, " " * end + line[end:]
    return "", line


def _unwrapped(body):
    r"""A LaTeX line without its trailing ``\\`` and ``&`` alignment marks."""
    body = body.rstrip()
    if body.endswith("\\\\"):
        body = body[:-2]
    return body.replace("&", " ")


def _pieces(body):
    """The equations of an ``or``, split where 'or' stands outside brackets; each piece keeps its positions."""
    cuts, depth = [], 0
    for index, char in enumerate(body):
        depth += char in "([{⟨"
        depth -= char in ")]}⟩"
        if depth == 0 and OR.match(body, index):
            cuts.append(index)
    if not cuts:
        return [body]
    pieces, start = [], 0
    for cut in cuts + [len(body)]:
        pieces.append(" " * start + body[start:cut])
        start = cut + 2
    return pieces


def _branches(piece):
    """One text per sign of ±: all ± of a piece take + (∓ takes −), then all take −."""
    for written, spelled in PLUS_MINUS:
        piece = piece.replace(written, spelled)
    if "±" not in piece and "∓" not in piece:
        return [piece]
    return [piece.replace("±", "+").replace("∓", "-"), piece.replace("±", "-").replace("∓", "+")]
