"""Judge one parsed answer against a question: exact deciders first, then a diagnosis of the common mistakes.

``judge`` is a generator of ever better results (plain dicts, so they cross the guard's pipe): the first
is yielded as soon as equality is settled, diagnoses refine it. Whatever the wall clock allows is kept.
"""

import sympy as sp

from ..proof.notation import latex, text
from . import sample
from .build import BuildError, Equation, build, is_matrix
from .mistakes import by_entry, diagnose, plausible
from .prove import prove_equal, refuted
from .verdict import result

CLOSE = 1e-2          # relative distance under which a decimal answer is "approximate"
SAME = 1e-20          # relative distance under which a 30-digit evaluation cannot tell two values apart


def judge(parsed, context):
    """Yield results for the parsed answer in the question's context, each at least as good as the last."""
    try:
        built = build(parsed.tree, context.names)
    except BuildError as error:
        yield result("invalid", str(error), method="meaning")
        return
    value = built.value
    shown = _latex(value)
    expected = context.expected_for(value)
    if isinstance(value, Equation):
        if not context.equation:
            yield result("invalid", "this question asks for a value, not an equation", method="meaning", shown=shown)
            return
        yield from _equation(value, expected, context, shown)
        return
    if is_matrix(value) != is_matrix(expected) or (is_matrix(value) and value.shape != expected.shape):
        yield result("wrong_dimension", f"{_shape(expected)}, got {_shape(value)}", method="shape", shown=shown)
        return
    if value.has(sp.zoo, sp.nan):
        yield result("incorrect", ": it is undefined (a division by zero)", method="undefined", shown=shown)
        return
    if value.has(sp.Float):
        yield {**_approximate(value, expected, context), "latex": shown}
        return
    close = plausible(value, expected, context)
    if not close:  # numbers show a difference: an exact counterexample is cheaper than the deciders
        yield result("incorrect", exact=False, method="differs numerically at a sample point", shown=shown)
        refutation = _counterexample(value, expected, context)
        if refutation is not None:
            yield {**refutation, "latex": shown}
            diagnosis = diagnose(value, expected, context)
            if diagnosis is not None:
                yield {**diagnosis, "latex": shown}
            entries = by_entry(value, expected, context, diagnosis)
            if entries is not None:
                yield {**entries, "latex": shown}
            return
    decision = prove_equal(value, expected, context.assumptions, rewrite=close)
    if decision.verified:
        hints = list(built.hints)
        if built.radical_denominator and not _radical_denominator(expected):
            hints.insert(0, "rationalise the denominator")
        if hints:
            yield result("correct_unsimplified", "; ".join(hints), method=decision.method, shown=shown)
        else:
            yield result("correct", method=decision.method, shown=shown)
        return
    yield result("incorrect" if refuted(decision) else "undecided", exact=refuted(decision),
                 method=decision.method, shown=shown)
    diagnosis = diagnose(value, expected, context)
    if diagnosis is not None:
        yield {**diagnosis, "latex": shown}
    elif not refuted(decision):
        yield {**_at_points(value, expected, context, decision.method), "latex": shown}
    entries = by_entry(value, expected, context, diagnosis)
    if entries is not None:
        yield {**entries, "latex": shown}


def _counterexample(value, expected, context):
    """An exact refutation: a sample point (satisfying the assumptions) where the difference is exactly nonzero."""
    if not context.samplable:
        return None
    for point in sample.points(value.free_symbols | expected.free_symbols, context.unit):
        pairs = list(zip(sample.entries(sample.at(value, point)), sample.entries(sample.at(expected, point))))
        for n, (v, e) in enumerate(pairs, 1):
            if sample.exactly_nonzero(v - e):
                return result("incorrect", method=_refutation(v - e, point, n if len(pairs) > 1 else None))
    return None


def _refutation(difference, point, entry):
    """Where and by how much an answer differs, e.g. 'refuted: the difference is nonzero in entry 2 at r = 1:
    answer − expected = −2√2/3'."""
    shown = text(sp.expand(difference))
    where = (f" in entry {entry}" if entry else "") + (f" at {_point(point)}" if point else "")
    if len(shown) > 60:  # too long to read: its value to six digits (the point makes it a number)
        shown = "≈ " + text(sp.N(difference, 6)) if difference.is_number else "a nonzero expression"
    else:
        shown = "= " + shown
    return f"refuted: the difference is nonzero{where}: answer − expected {shown}"


def _at_points(value, expected, context, method):
    """When no proof settles it: an exact counterexample refutes; else numbers can only suggest."""
    if not context.samplable:
        return result("undecided", exact=False, method=method)
    refutation = _counterexample(value, expected, context)
    if refutation is not None:
        return refutation
    compared = gaps = 0
    for point in sample.points(value.free_symbols | expected.free_symbols, context.unit):
        for v, e in zip(sample.entries(sample.at(value, point)), sample.entries(sample.at(expected, point))):
            a, b = sample.numeric(v), sample.numeric(e)
            if a is not None and b is not None:
                compared += 1
                gaps += abs(a - b) > SAME * (1 + abs(b))
    if gaps:
        return result("incorrect", exact=False, method="differs numerically at a sample point")
    if not compared:
        return result("undecided", exact=False, method=method + "; it does not evaluate at the sample points")
    return result("undecided", exact=False, method=method + "; equal at every sample point, not proved")


def _approximate(value, expected, context):
    """A decimal answer: never correct; `approximate` when within CLOSE of the expected value at every point."""
    chosen = sample.points(value.free_symbols | expected.free_symbols, context.unit) if context.samplable else [{}]
    for point in chosen:
        v = [sample.numeric(x) for x in sample.entries(sample.at(value, point))]
        e = [sample.numeric(x) for x in sample.entries(sample.at(expected, point))]
        if None in v or None in e:
            return result("incorrect", exact=False, method="a decimal answer that does not evaluate")
        gap = sum(abs(a - b) ** 2 for a, b in zip(v, e)) ** 0.5
        size = sum(abs(b) ** 2 for b in e) ** 0.5
        if gap > CLOSE * max(1.0, size):
            return result("incorrect", exact=False, method="a decimal answer, not close")
    return result("approximate", exact=False, method=f"a decimal answer within {CLOSE:g} (relative)")


def _approximate_equation(equation, expected, context, shown):
    difference = equation.lhs - equation.rhs
    for sign in (1, -1):
        found = _approximate(difference, sign * expected, context)
        if found["code"] == "approximate":
            return {**found, "latex": shown}
    return {**found, "latex": shown}


def _equation(equation, expected, context, shown):
    """lhs = rhs is the expected equation E = 0 when lhs − rhs = k·E for a nonzero constant k."""
    if equation.lhs.has(sp.Float) or equation.rhs.has(sp.Float):
        yield _approximate_equation(equation, expected, context, shown)
        return
    if is_matrix(equation.lhs) or is_matrix(equation.rhs):
        yield result("wrong_dimension", "an equation between numbers or expressions", method="shape", shown=shown)
        return
    difference = equation.lhs - equation.rhs
    for k in (1, -1):
        decision = prove_equal(difference, k * expected, context.assumptions)
        if decision.verified:
            yield result("correct", method=f"lhs − rhs = {k}·expected: {decision.method}", shown=shown)
            return
    yield result("undecided", exact=False, method=decision.method, shown=shown)
    if not context.samplable:
        return
    ratios = set()
    for point in sample.points(context.symbols.values(), context.unit):
        d, e = sample.at(difference, point), sample.at(expected, point)
        if not (d.is_Rational and e.is_Rational):
            return
        if d != 0 or e != 0:
            ratios.add(d / e if e != 0 else "∞")
    k = next(iter(ratios)) if len(ratios) == 1 else None
    if k is not None and k not in ("∞", 0):
        decision = prove_equal(difference, k * expected, context.assumptions)
        if decision.verified:
            yield result("correct", method=f"lhs − rhs = {k}·expected: {decision.method}", shown=shown)
        return
    if ratios:
        yield result("incorrect", method="refuted: lhs − rhs is no constant multiple of E at exact points",
                     shown=shown)


def _radical_denominator(expected):
    """The expected form itself has a root in a denominator (as the sheet's ẑ = z/√(6−2√2) does)."""
    return any(p.exp.is_negative and (not p.exp.is_Integer or any(q.exp.is_Rational and not q.exp.is_Integer
                                                                   for q in p.base.atoms(sp.Pow)))
               for p in expected.atoms(sp.Pow))


def _shape(value):
    if is_matrix(value):
        rows, columns = value.shape
        return f"a {rows}-vector" if columns == 1 else f"a {rows}×{columns} matrix"
    return "a number or expression"


def _latex(value):
    if isinstance(value, Equation):
        return f"{latex(value.lhs)} = {latex(value.rhs)}"
    return latex(value)


def _point(point):
    return ", ".join(f"{text(s)} = {text(v)}" for s, v in sorted(point.items(), key=lambda item: str(item[0])))

