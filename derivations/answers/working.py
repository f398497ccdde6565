"""A student's working, checked line by line: ``check_working(text, exercise="exercise2")``.

Each line is read by the package's own parser (``reading``) and judged against the line before it (``step``) in
a guarded worker killed at the per-line deadline, so one slip does not make every later line wrong; the first
line not proved is ``first_wrong``. With a quantity, the last line must reach its value (``reaches``).
"""

from dataclasses import dataclass, replace

import sympy as sp

from . import guard
from .build import BuildError, Equation, build
from .card import working_card
from .context import context
from .errors import ParseError
from .lexicon import lexicon as lexicon_of
from .limits import DEFAULT, LimitError
from .prove import prove_equal
from .reading import read
from .step import assumption, judge_step, value
from .verdict import Verdict

LINES = 40            # non-blank lines judged
SIZE = 100_000        # characters of the whole text, blank lines included
LIMITS = replace(DEFAULT, seconds=2.0)  # per line: the length of one line, the wall clock for judging it
SENTENCES = {  # the feedback of a line where it differs from an answer's
    "correct": "Correct.",
    "undecided": "This step could not be proved or refuted, so it is not accepted; ask your teacher to look at it.",
    "wrong_sign": "A sign is wrong{detail}.",
    "incorrect": "Not correct{detail}.",
    "invalid": "This line could not be read: {detail}.",
}


@dataclass(frozen=True)
class Line:
    """One non-blank line: its number (from 1), its text, its relation to the line before and its Verdict."""

    line: int
    text: str
    relation: str
    verdict: Verdict

    @property
    def status(self):
        """correct, incorrect, invalid or undecided (a step neither proved nor refuted)."""
        return "undecided" if self.verdict.code == "undecided" else self.verdict.verdict

    def to_json(self):
        v = self.verdict
        return {"line": self.line, "text": self.text, "verdict": self.status, "code": v.code, "feedback": v.feedback,
                "method": v.method}


@dataclass(frozen=True)
class Working:
    """The lines with their verdicts; ``reaches``: None without a quantity, else whether the last line is its value."""

    lines: tuple
    reaches: object = None
    quantity: str = None

    @property
    def first_wrong(self):
        """The number of the first line that is not correct, or None."""
        return next((line.line for line in self.lines if line.status != "correct"), None)

    @property
    def all_correct(self):
        """Every line correct and, with a quantity, the last line its value."""
        return bool(self.lines) and self.first_wrong is None and self.reaches is not False

    def __bool__(self):
        return self.all_correct

    def assert_correct(self):
        """Raise AssertionError naming the first wrong line (otter-grader and nbgrader tests); else return self."""
        if self.first_wrong is not None:
            line = self.lines[self.first_wrong - 1]
            raise AssertionError(f"line {line.line} ({line.text.strip()[:60]}): {line.verdict.feedback}")
        if self.reaches is False:
            raise AssertionError(f"the last line is not the value of {self.quantity}")
        return self

    def to_json(self):
        """The contract of ``derivations working --json``."""
        return {"lines": [line.to_json() for line in self.lines], "first_wrong": self.first_wrong,
                "all_correct": self.all_correct, "reaches": self.reaches}

    def summary(self):
        """One line for a gradebook: the lines' verdicts by number, then the first wrong line's feedback."""
        runs, start = [], None
        for line in self.lines:
            if line.status == "correct":
                start = line.line if start is None else start
                continue
            if start is not None:
                runs.append(_span(start, line.line - 1) + " correct")
                start = None
            runs.append(f"{line.line} {line.verdict.code}")
        if start is not None:
            runs.append(_span(start, self.lines[-1].line) + " correct")
        text = f"working: {'; '.join(runs)}"
        if self.first_wrong is not None:
            text += f". Line {self.first_wrong}: {self.lines[self.first_wrong - 1].verdict.feedback}"
        elif self.reaches is False:
            text += f". The last line is not the value of {self.quantity}."
        return text

    def __str__(self):
        marks = {"correct": "✓", "incorrect": "✗", "invalid": "?", "undecided": "~"}
        rows = [f"{line.line:>3} {marks[line.status]} {line.text.strip()[:70]}\n      "
                f"{line.status} ({line.verdict.code}): {line.verdict.feedback}"
                + (f" [{line.verdict.method}]" if line.verdict.method else "") for line in self.lines]
        if self.reaches is not None:
            rows.append(f"reaches {self.quantity}: {'yes' if self.reaches else 'no'}")
        rows.append("all correct" if self.all_correct else f"first wrong line: {self.first_wrong or '—'}")
        return "\n".join(rows)

    def _repr_html_(self):
        return working_card(self)


def check_working(text, *, exercise, variant=None, assumptions=None, quantity=None, limits=LIMITS):
    """Check a working (plain text or LaTeX, one step a line) in ``exercise``'s names; never raises on the text.

    ``variant`` is a variant's id; ``assumptions`` the teacher's (``["‖d‖ = 1", "r > 0"]``); ``quantity`` (such as
    ``exercise2.t_far``) the value the last line must reach. ValueError names a bad exercise, variant, assumption
    or quantity.

    >>> check_working("⟨z, z⟩\\n= 1 + 2 + (√2 − 1)²\\n= 6 − 2√2", exercise="exercise1").all_correct
    True
    """
    lexicon = lexicon_of(exercise, variant)
    lexicon, given = _given(assumptions, lexicon, limits)
    question = _question(quantity, exercise, variant)
    if not isinstance(text, str):
        return Working((_invalid(1, "", f"the working must be text, got {type(text).__name__}", "type"),))
    if len(text) > SIZE:
        return Working((_invalid(1, text[:200], f"the working has {len(text)} characters, beyond the limit {SIZE}",
                                 "limit: size"),))
    rows = [row for row in text.splitlines() if row.strip()]
    if not rows:
        return Working((_invalid(1, "", "the working is empty", "syntax"),))
    lines, before, stated = [], None, list(given)
    for number, row in enumerate(rows[:LINES], 1):
        try:
            reading = read(row, lexicon.vocabulary, limits, first=before is None)
        except ParseError as error:
            detail = str(error)
            if lines and detail.startswith("the first line"):  # the lines before were unreadable or assumptions
                detail = "no line before it could be read, so there is nothing to compare it with"
            lines.append(_invalid(number, row, detail, "syntax"))
            continue
        except LimitError as error:
            lines.append(_invalid(number, row, f"{error} (limit: {error.limit})", f"limit: {error.limit}"))
            continue
        if reading.kind == "sign":
            try:
                lexicon = lexicon.signed(*reading.sign)
            except ValueError as error:
                lines.append(_invalid(number, row, str(error), "meaning", reading))
                continue
            lines.append(_line(number, row, reading, {"code": "correct", "detail": "", "exact": True,
                                                      "method": "a stated assumption"}))
            continue
        outcome = _bounded(lambda b=before, r=reading, x=lexicon: _judged(b, r, x, stated), limits)
        lines.append(_line(number, row, reading, outcome))
        if outcome["code"] == "invalid":
            continue
        if reading.relation == "assume":
            stated.append(reading)
        else:
            before = reading
    if len(rows) > LINES:
        lines.append(_invalid(LINES + 1, rows[LINES], f"the working has {len(rows)} lines, beyond the limit {LINES}",
                              "limit: lines"))
    reaches = None
    if question is not None:
        reaches = before is not None and _bounded(lambda: _reached(before, question, lexicon, stated), limits).get(
            "code") == "correct"
    return Working(tuple(lines), reaches, quantity)


def working_for(quantity, text, *, variant=None, assumptions=None, limits=LIMITS):
    """The working of an answer to ``quantity`` (``exercise2.t_far``): checked in its exercise's names, its last
    line to reach the quantity's value; what a gradebook's ``working`` column and the practice page call."""
    return check_working(text, exercise=str(quantity).partition(".")[0], variant=variant, assumptions=assumptions,
                         quantity=quantity, limits=limits)


def preview(text, *, exercise, variant=None, limits=LIMITS):
    """Each non-blank line as read (``{"line", "text", "interpreted": {text, latex, mathml} | None, "error"}``), by
    parsing alone: fast enough for a live preview at each keystroke. ValueError names a bad exercise or variant."""
    lexicon = lexicon_of(exercise, variant)
    if not isinstance(text, str):
        raise ParseError(f"working: expected text, got {type(text).__name__}")
    if len(text) > SIZE:
        raise LimitError("size", f"the working has {len(text)} characters, beyond the limit {SIZE}")
    shown, first = [], True
    for number, row in enumerate([row for row in text.splitlines() if row.strip()][:LINES], 1):
        entry = {"line": number, "text": row, "interpreted": None, "error": None}
        try:
            reading = read(row, lexicon.vocabulary, limits, first=first)
            entry["interpreted"] = reading.interpreted.to_json()
            first = first and reading.relation == "assume"
        except (ParseError, LimitError) as error:
            entry["error"] = str(error)
        shown.append(entry)
    return shown


def _span(first, last):
    return f"{first}" if first == last else f"{first}–{last}"


def _given(assumptions, lexicon, limits):
    """The teacher's assumptions as readings (signs applied to the lexicon); ValueError names one it cannot read."""
    if assumptions is None:
        return lexicon, []
    if isinstance(assumptions, str) or not all(isinstance(a, str) for a in assumptions):
        raise ValueError(f"assumptions: expected a list of texts such as ['‖d‖ = 1'], got {assumptions!r}")
    readings = []
    for text in assumptions:
        try:
            reading = read("assume " + text, lexicon.vocabulary, limits, first=False)
            if reading.kind == "sign":
                lexicon = lexicon.signed(*reading.sign)
                continue
            outcome = _bounded(lambda r=reading, x=lexicon, e=tuple(readings): _assumed(r, x, e), limits)
        except (ParseError, LimitError, ValueError) as error:
            raise ValueError(f"assumptions: could not read {text[:60]!r}: {error}") from None
        if outcome["code"] != "correct":
            raise ValueError(f"assumptions: could not read {text[:60]!r}: {outcome['detail']}")
        readings.append(reading)
    return lexicon, readings


def _question(quantity, exercise, variant):
    if quantity is None:
        return None
    if not str(quantity).startswith(exercise + "."):
        raise ValueError(f"quantity: expected a result of {exercise} such as {exercise}.…, got {quantity!r}")
    if variant is None:
        return context(quantity)
    from .variant import question

    return question(quantity, variant)


def _bounded(results, limits):
    """The last result within the per-line wall clock; a step cut short keeps what was settled, else is undecided."""
    outcome, finished = guard.bounded(results, limits.seconds)
    if outcome is None or (isinstance(outcome, tuple) and outcome[0] == "error"):
        why = "the time limit" if outcome is None else f"an internal error ({outcome[1][:120]})"
        return {"code": "undecided", "detail": "", "exact": False, "method": f"undecided: {why} stopped the check "
                                                                               f"({limits.seconds:g} s a line)"}
    if not finished and outcome["code"] == "undecided":
        outcome = {**outcome, "method": outcome["method"] + "; the time limit stopped further checks"}
    return outcome


def _judged(before, reading, lexicon, stated):
    """The results for one line (run in the guarded worker)."""
    try:
        names = lexicon.names
        if reading.relation == "assume":
            yield from _assumed(reading, lexicon, stated)
            return
        after = value(reading, names)
        if before is None:
            yield {"code": "correct", "detail": "", "exact": True, "method": "the first line"}
            return
        assumptions = tuple(assumption(r, names) for r in stated)
        written = before.trees[0] if len(before.trees) == 1 else None
        yield from judge_step(reading.relation, value(before, names), after, lexicon, assumptions, written)
    except BuildError as error:
        yield {"code": "invalid", "detail": str(error), "exact": True, "method": "meaning"}
    except (OverflowError, MemoryError, RecursionError) as error:
        yield {"code": "invalid", "detail": "its numbers are too large to evaluate", "exact": False,
               "method": f"limit: size ({type(error).__name__})"}


def _assumed(reading, lexicon, earlier=()):
    """An assumption is about the exercise's symbols and does not contradict those before it (else every step would
    follow from it)."""
    try:
        equation = assumption(reading, lexicon.names)
        before = [assumption(r, lexicon.names) for r in earlier]
    except BuildError as error:
        yield {"code": "invalid", "detail": str(error), "exact": True, "method": "meaning"}
        return
    if not (equation.lhs - equation.rhs).free_symbols:
        yield {"code": "invalid", "detail": "an assumption is about the exercise's symbols, such as ‖d‖ = 1",
               "exact": True, "method": "meaning"}
        return
    if _contradictory(before + [equation]):
        yield {"code": "invalid", "detail": "it contradicts the assumptions before it (together no values satisfy "
                                            "them)", "exact": True, "method": "Gröbner basis [1]"}
        return
    yield {"code": "correct", "detail": "", "exact": True, "method": "a stated assumption"}


def _contradictory(equations):
    """The equations have no common complex solution: their Gröbner basis is [1]."""
    relations = [sp.expand(e.lhs - e.rhs) for e in equations]
    symbols = sorted(set().union(*(r.free_symbols for r in relations)), key=str)
    try:
        return list(sp.groebner(relations, *symbols).exprs) == [1]
    except (sp.PolynomialError, sp.DomainError, ValueError):
        return False


def _reached(before, question, lexicon, stated):
    """correct when the last line is the quantity's value: the expression, an equation's right-hand side, a root in
    t of an equation (one of an 'or' is enough), or the question's equation times a constant."""
    names = lexicon.names
    assumptions = tuple(question.assumptions) + tuple(assumption(r, names) for r in stated)
    candidates = []
    if before.kind == "expr":
        candidates.append(value(before, names)[1])
    else:
        for tree in before.trees:
            equation = build(tree, names).value
            if question.equation:
                difference = equation.lhs - equation.rhs
                expected = question.expected_for(Equation(difference, 0))
                for k in (1, -1):
                    if prove_equal(difference, k * expected, assumptions).verified:
                        yield {"code": "correct"}
                        return
                continue
            candidates.append(equation.rhs)
            root = _root(equation.lhs - equation.rhs, lexicon.unknown)
            if root is not None:
                candidates.append(root)
    for candidate in candidates:
        if prove_equal(candidate, question.expected_for(candidate), assumptions).verified:
            yield {"code": "correct"}
            return
    yield {"code": "incorrect"}


def _root(difference, unknown):
    """The root of an equation linear in the unknown, or None."""
    from .equations import polynomial

    coefficients = polynomial(difference, unknown) if unknown is not None else None
    if coefficients is None or len(coefficients) != 2 or coefficients[0] == 0:
        return None
    return -coefficients[1] / coefficients[0]


def _line(number, row, reading, outcome):
    code, detail = outcome["code"], outcome.get("detail", "")
    sentence = SENTENCES.get(code)
    shown = row if len(row) <= 200 else row[:200] + "…"
    verdict = Verdict.of(code, detail, exact=outcome.get("exact", True), method=outcome.get("method", ""),
                         answer=shown, notes=reading.notes, interpreted=reading.interpreted)
    if sentence is not None or code == "correct":  # a correct line's feedback leaves out how it was read
        noted = reading.notes and code != "correct"
        feedback = (sentence or "").format(detail=detail) + (" Note: " + "; ".join(reading.notes) + "." if noted
                                                             else "")
        verdict = replace(verdict, feedback=feedback)
    return Line(number, row, reading.relation, verdict)


def _invalid(number, row, detail, method, reading=None):
    shown = row if len(row) <= 200 else row[:200] + "…"
    verdict = Verdict.of("invalid", detail, method=method, answer=shown,
                         interpreted=reading.interpreted if reading is not None else None)
    verdict = replace(verdict, feedback=SENTENCES["invalid"].format(detail=detail))
    return Line(number, row, reading.relation if reading is not None else "", verdict)
