"""Judge one parsed answer against a question: exact deciders first, then a diagnosis of the common mistakes.

``judge`` is a generator of ever better results (plain dicts, so they cross the guard's pipe): the first
is yielded as soon as equality is settled, diagnoses refine it. Whatever the wall clock allows is kept.
"""

import sympy as sp

from ..proof.notation import latex, text
from . import sample
from .build import BuildError, Equation, build, is_matrix
from .prove import prove_equal, refuted

CLOSE = 1e-2          # relative distance under which a decimal answer is "approximate"
SAME = 1e-20          # relative distance under which a 30-digit evaluation cannot tell two values apart


def result(code, detail="", *, exact=True, method="", shown=""):
    """A result as a plain dict (code, detail, exactness, decider, the answer as LaTeX)."""
    return {"code": code, "detail": detail, "exact": exact, "method": method, "latex": shown}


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
    plausible = _plausible(value, expected, context)
    if not plausible:  # numbers show a difference: an exact counterexample is cheaper than the deciders
        yield result("incorrect", exact=False, method="differs numerically at a sample point", shown=shown)
        refutation = _counterexample(value, expected, context)
        if refutation is not None:
            yield {**refutation, "latex": shown}
            diagnosis = _diagnose(value, expected, context)
            if diagnosis is not None:
                yield {**diagnosis, "latex": shown}
            entries = _by_entry(value, expected, context, diagnosis)
            if entries is not None:
                yield {**entries, "latex": shown}
            return
    decision = prove_equal(value, expected, context.assumptions, rewrite=plausible)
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
    diagnosis = _diagnose(value, expected, context)
    if diagnosis is not None:
        yield {**diagnosis, "latex": shown}
    elif not refuted(decision):
        yield {**_at_points(value, expected, context, decision.method), "latex": shown}
    entries = _by_entry(value, expected, context, diagnosis)
    if entries is not None:
        yield {**entries, "latex": shown}


def _by_entry(value, expected, context, diagnosis):
    """For a vector or matrix with some entry wrong: which entries are right, which are not, each decided on its own.

    A conjugate surd keeps its code, with the entries added; a whole-vector diagnosis (the sign, the length)
    already says what is wrong with every entry.
    """
    whole = (diagnosis or {}).get("code") in ("wrong_sign", "not_normalized")
    if whole or not is_matrix(expected) or len(expected) < 2:
        return None
    right, wrong, unsettled = [], [], []
    columns = expected.shape[1]
    for index, (v, e) in enumerate(zip(value, expected)):
        label = str(index + 1) if columns == 1 else f"({index // columns + 1}, {index % columns + 1})"
        plausible = _plausible(v, e, context)
        decision = prove_equal(v, e, context.assumptions, rewrite=plausible)
        if decision.verified:
            right.append(label)
        elif refuted(decision) or not plausible:
            wrong.append((label, refuted(decision)))
        else:
            unsettled.append(label)
    if not wrong or (diagnosis is not None and not right):
        return None
    parts = [f"{_entries(right)} {'is' if len(right) == 1 else 'are'} right"] if right else ["no entry is right"]
    if right:
        parts.append(f"{_entries([label for label, _ in wrong])} {'is' if len(wrong) == 1 else 'are'} not")
    if unsettled:
        parts.append(f"{_entries(unsettled)} could not be decided")
    detail = "; ".join(parts)
    exact = all(proved for _, proved in wrong) and not unsettled
    method = "entry by entry" + ("" if exact else ", by numbers where no proof settles an entry")
    if diagnosis is None or diagnosis["code"] == "incorrect":
        return result("incorrect", f": {detail}", exact=exact, method=method)
    return {**diagnosis, "detail": f"{diagnosis['detail']} ({detail})"}


def _entries(labels):
    """'entry 2', 'entries 1 and 3', 'entries 1, 2 and 3'."""
    if len(labels) == 1:
        return f"entry {labels[0]}"
    return f"entries {', '.join(labels[:-1])} and {labels[-1]}"


def _diagnose(value, expected, context):
    """The common mistakes, each proved exactly: negated, a conjugate surd, parallel with the wrong length, scaled.

    A candidate is only tried when it agrees with the answer numerically: sampling chooses what to prove.
    """
    assumptions = context.assumptions
    if is_matrix(expected) and expected.shape[1] == 1 and expected.shape[0] > 1:
        found = _parallel(value, expected, context)
        if found is not None:
            return found
    elif _plausible(value, -expected, context) and prove_equal(value, -expected, assumptions).verified:
        return result("wrong_sign", method="proved equal to −expected")
    for conjugate in _conjugates(expected):
        if _plausible(value, conjugate, context) and prove_equal(value, conjugate, assumptions).verified:
            return result("conjugate", method="proved equal to a conjugate")
    if not is_matrix(expected) and expected.free_symbols:
        return _scaled(value, expected, context)
    return None


def _plausible(value, candidate, context):
    """False when a 15-digit evaluation at one sample point shows the two differ (so no proof is attempted)."""
    point = {}
    if context.samplable:
        point = sample.points(value.free_symbols | candidate.free_symbols, context.unit, count=1)[0]
    for v, c in zip(sample.entries(sample.at(value, point)), sample.entries(sample.at(candidate, point))):
        a, b = sample.numeric(v, 15), sample.numeric(c, 15)
        if a is not None and b is not None and abs(a - b) > 1e-9 * (1 + abs(b)):
            return False
    return True


def _conjugates(expected, most=4):
    """The expected value with the sign of one square root flipped (each in turn), then of all of them."""
    bases = sorted({p.base for p in expected.atoms(sp.Pow) if _half_odd(p.exp)}, key=sp.default_sort_key)
    flips = [[b] for b in bases[:most]] + ([bases] if len(bases) > 1 else [])
    for flipped in flips:
        yield expected.xreplace({p: -p for p in expected.atoms(sp.Pow) if _half_odd(p.exp) and p.base in flipped})


def _half_odd(exponent):
    return exponent.is_Rational and exponent.q == 2


def _parallel(value, expected, context):
    """value = k·expected for a constant k: −1 is a wrong sign, any other k ≠ 1 the wrong length.

    Numbers pick the entry to divide by and the k to try; the conclusion is proved exactly.
    """
    sizes = [abs(sample.numeric(e, 15) or 0) if not e.free_symbols else 0 for e in expected]
    index = max(range(len(sizes)), key=sizes.__getitem__)
    if sizes[index] < 1e-9:
        return None
    k = value[index] / expected[index]
    estimate = sample.numeric(k, 15)
    if estimate is None or abs(estimate) < 1e-9 or k.free_symbols:
        return None
    if abs(estimate + 1) < 1e-9:
        if prove_equal(value, -expected, context.assumptions).verified:
            return result("wrong_sign", " (did you swap the factors, y × x instead of x × y?)",
                          method="proved equal to −expected")
        return None
    if not _plausible(value, k * expected, context):
        return None
    if not prove_equal(value, k * expected, context.assumptions).verified:
        return None
    length = sample.numeric(sum(e**2 for e in expected), 15)
    unit = length is not None and abs(length - 1) < 1e-9 and prove_equal(sum(e**2 for e in expected), 1).verified
    detail = ": divide it by its norm" if unit else ""
    return result("not_normalized", detail, method=f"proved equal to k·expected with k = {sp.sstr(k)}")


def _scaled(value, expected, context):
    """value = k·expected for a rational k ≠ ±1, found at sample points and then proved."""
    if not context.samplable:
        return None
    ratios = set()
    for point in sample.points(context.symbols.values(), context.unit, count=2):
        e = sample.at(expected, point)
        if not e.is_Rational or e == 0:
            return None
        ratios.add(sample.at(value, point) / e)
    if len(ratios) != 1:
        return None
    k = ratios.pop()
    if k.is_Rational and k not in (0, 1, -1) and prove_equal(value, k * expected, context.assumptions).verified:
        return result("incorrect", f": your answer is {sp.sstr(k)} times the expected one",
                      method="proved equal to a multiple of expected")
    return None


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
    return f"refuted: the difference is nonzero{where}: answer − expected = {shown if len(shown) <= 60 else '…'}"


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

