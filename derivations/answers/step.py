"""One line of a working judged against the line before: ``=`` (equal values), ``⇔`` and ``⇒`` (equations).

Runs in the guarded worker and yields result dicts, each better than the last. A step not proved with the given
assumptions but proved with one the sheet makes (‖d‖ = 1) used an assumption that was not given; otherwise the
common slips are tried (a sign, a constant factor), each proved exactly, then an exact counterexample.
"""

import sympy as sp

from ..proof.notation import text
from . import equations, sample
from .build import BuildError, Equation, build, is_matrix
from .interpret import interpret
from .prove import prove_equal

TERMS = 12  # terms of the line before tried one by one for a flipped sign


def value(reading, names):
    """A reading's SymPy value: ("expr", value, None) or ("eqs", [lhs − rhs, …], rhs) for an equation (rhs: where
    an '=' chain goes on) or an 'or' of them (rhs None)."""
    built = [build(tree, names).value for tree in reading.trees]
    if reading.kind == "expr":
        return "expr", built[0], None
    if not all(isinstance(e, Equation) for e in built):
        raise BuildError("each side of 'or' must be an equation, such as t = 1 or t = 2")
    return "eqs", [e.lhs - e.rhs for e in built], built[0].rhs if len(built) == 1 else None


def assumption(reading, names):
    """An ``assume`` line's equation as SymPy, a norm squared (‖d‖ = 1 is d1² + d2² + d3² = 1)."""
    equation = build(reading.trees[0], names).value
    lhs, rhs = equation.lhs, equation.rhs
    if isinstance(lhs, sp.Pow) and lhs.exp == sp.S.Half and rhs.is_number and rhs.is_nonnegative:
        lhs, rhs = lhs.base, rhs**2
    return sp.Eq(sp.expand(lhs), rhs, evaluate=False)


def judge_step(relation, before, after, lexicon, assumptions, written=None):
    """Yield results for ``after`` (a built line) following ``before`` by ``relation``; ``written`` is the line
    before's tree, where a slip is looked for in its written form."""
    if relation == "=":
        if before[0] == "eqs":
            if len(before[1]) != 1 or before[2] is None:
                yield _result("invalid", "'=' continues an expression; after an 'or' of equations use ⇔ or ⇒",
                              method="meaning")
                return
            before = ("expr", before[2], None)
            written = written[2] if written is not None and written[0] == "eq" else None
        yield from _chain(before[1], after[1], lexicon, assumptions, written)
        return
    if before[0] != "eqs" or after[0] != "eqs":
        which = "the line before" if before[0] != "eqs" else "this line"
        between = ": use '=' between expressions" if before[0] == after[0] == "expr" else ""
        yield _result("invalid", f"{relation} compares equations, and {which} is an expression{between}",
                      method="meaning")
        return
    if any(is_matrix(p) for p in before[1] + after[1]):
        yield _result("invalid", f"{relation} compares equations between numbers or expressions, not vectors",
                      method="meaning")
        return
    found = equations.compare(before[1], after[1], relation, lexicon.unknown, assumptions, lexicon.unit)
    yield found
    missing = _missing(lexicon, assumptions)
    if found["code"] == "undecided" and missing:
        extra = tuple(assumptions) + tuple(eq for _, eq in missing)
        if equations.compare(before[1], after[1], relation, lexicon.unknown, extra, lexicon.unit)["code"] == "correct":
            yield _unstated(missing)


def _missing(lexicon, assumptions):
    """The sheet's own assumptions (‖d‖ = 1) that are not among the given ones: (text, equation) pairs."""
    stated = {str(a) for a in assumptions}
    return [(shown, eq) for shown, eq in lexicon.implicit if str(eq) not in stated]


def _chain(before, after, lexicon, assumptions, written):
    """``= after``: proved equal to the line before, or the slip named."""
    if isinstance(before, Equation) or isinstance(after, Equation):
        yield _result("invalid", "a line that starts with '=' holds one expression", method="meaning")
        return
    if is_matrix(before) != is_matrix(after) or (is_matrix(before) and before.shape != after.shape):
        yield _result("incorrect", f": {_shape(after)} cannot equal {_shape(before)}", method="shape")
        return
    decision = prove_equal(after, before, assumptions)
    if decision.verified:
        yield _result("correct", method=decision.method)
        return
    yield _result("undecided", exact=False, method=decision.method)
    missing = _missing(lexicon, assumptions)
    if missing and prove_equal(after, before, tuple(assumptions) + tuple(eq for _, eq in missing)).verified:
        yield _unstated(missing)
        return
    points, names = _points(before, after, lexicon, assumptions), lexicon.names
    slip = _slip(before, after, assumptions, points, written, names)
    if slip is not None:
        yield slip
        return
    refutation = _refuted(before, after, points)
    if refutation is not None:
        yield refutation


def _slip(before, after, assumptions, points, written, names):
    """A wrong sign (of the whole line or of one term), a square expanded term by term, or a constant factor lost or
    gained, proved exactly."""
    if is_matrix(before):
        return None
    if _close(after, -before, points) and prove_equal(after, -before, assumptions).verified:
        return _result("wrong_sign", ": this line is the negative of the line before", method="proved equal to −(the "
                                                                                              "line before)")
    terms = dict.fromkeys(sp.Add.make_args(before) + sp.Add.make_args(sp.expand(before)))
    for term in list(terms)[:TERMS]:
        flipped = before - 2 * term
        if len(terms) > 1 and _close(after, flipped, points) and prove_equal(after, flipped, assumptions).verified:
            return _result("wrong_sign", f": the sign of {text(term)} is flipped",
                           method="proved equal to the line before with one term's sign flipped")
    for square, termwise in _termwise(written):
        value = build(termwise, names).value
        if _close(after, value, points) and prove_equal(after, value, assumptions).verified:
            return _result("wrong_square", f": {interpret(square).text} is not {interpret(_squares(square)).text}, "
                                           "the cross terms are missing",
                           method="proved equal to the line before with a square expanded term by term")
    ratios = {r for r in (_ratio(before, after, p) for p in points[:3]) if r is not None}
    if len(ratios) == 1:
        k = ratios.pop()
        if k.is_Rational and k not in (0, 1, -1) and prove_equal(before, k * after, assumptions).verified:
            return _result("dropped_factor", f": the line before is {text(k)} times this one",
                           method="proved equal to a constant multiple of the line before")
    return None


def _termwise(tree, most=TERMS):
    """(square, tree with that square written as the sum of its terms' squares) for each (x ± y …)² in a tree."""
    if tree is None:
        return
    stack, found = [tree], 0
    while stack and found < most:
        node = stack.pop()
        if node[0] == "pow" and node[2] == ("int", 2) and node[1][0] in ("add", "sub"):
            found += 1
            yield node, _replaced(tree, node, _squares(node))
        stack.extend(part for part in node[1:] if isinstance(part, tuple))
        stack.extend(e for part in node[1:] if isinstance(part, list) for item in part
                     for e in (item if isinstance(item, list) else [item]))


def _squares(square):
    """x² + y² + … for (x ± y ± …)²: the terms as written, each squared."""
    terms, stack = [], [square[1]]
    while stack:
        part = stack.pop()
        if part[0] in ("add", "sub"):
            stack.extend((part[2], part[1]))
        else:
            terms.append(part)
    total = ("pow", terms[0], ("int", 2))
    for term in terms[1:]:
        total = ("add", total, ("pow", term, ("int", 2)))
    return total


def _replaced(tree, old, new):
    """The tree with the node ``old`` (by identity) replaced; the parse limits bound its depth."""
    if tree is old:
        return new
    parts = []
    for part in tree:
        if isinstance(part, tuple):
            parts.append(_replaced(part, old, new))
        elif isinstance(part, list):
            parts.append([[_replaced(e, old, new) for e in item] if isinstance(item, list)
                          else _replaced(item, old, new) for item in part])
        else:
            parts.append(part)
    return tuple(parts)


def _points(before, after, lexicon, assumptions):
    """Exact sample points that satisfy the assumptions (unit vectors on the unit sphere)."""
    symbols = before.free_symbols | after.free_symbols
    chosen = []
    for point in equations.points(symbols, lexicon.unit):
        if all(sp.expand((a.lhs - a.rhs).xreplace(point)) == 0 for a in assumptions):
            chosen.append(point)
    return chosen


def _close(a, b, points):
    """True unless 15-digit numbers at the first point show a ≠ b."""
    if not points:
        return True
    x, y = sample.numeric(a.xreplace(points[0]), 15), sample.numeric(b.xreplace(points[0]), 15)
    return x is None or y is None or abs(x - y) <= 1e-9 * (1 + abs(y))


def _ratio(before, after, point):
    """before/after at a point, when both are exact rationals and after is not 0."""
    b, a = sp.radsimp(before.xreplace(point)), sp.radsimp(after.xreplace(point))
    if a.is_number and b.is_number and a != 0:
        ratio = sp.radsimp(b / a)
        return ratio if ratio.is_Rational else None
    return None


def _refuted(before, after, points):
    """An exact refutation: a point where this line minus the line before is exactly nonzero."""
    for point in points or [{}]:
        pairs = list(zip(sample.entries(after.xreplace(point)), sample.entries(before.xreplace(point))))
        for index, (a, b) in enumerate(pairs, 1):
            difference = sp.expand(a - b)
            if sample.exactly_nonzero(difference):
                shown = text(sp.radsimp(difference))
                shown = f" = {shown}" if len(shown) <= 40 else " ≠ 0"
                where = f" in entry {index}" if len(pairs) > 1 else ""
                return _result("incorrect", f": it is not equal to the line before{where} (this line − the line "
                                            f"before{shown}{equations.at(point)})", method="an exact counterexample")
    return None


def _unstated(missing):
    shown = " and ".join(text for text, _ in missing)
    return _result("assumption_not_given", shown, method=f"proved only with {shown}")


def _shape(value):
    if is_matrix(value):
        return f"a {value.shape[0]}-vector" if value.shape[1] == 1 else "a matrix"
    return "a number"


def _result(code, detail="", *, exact=True, method=""):
    return {"code": code, "detail": detail, "exact": exact, "method": method}
