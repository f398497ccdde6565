"""Equations in one unknown with real parameters, compared by their real solutions, exactly.

A line of a working is an equation P = 0, or an ``or`` of them (its solutions are the union). ⇔ claims the same
real solutions as the line before; ⇒ claims that none is gained (every solution of this line solves the line
before). Each inclusion is proved by polynomial division in the unknown, with the remainder decided zero by the
package's deciders (radicals such as √(r² − D²) are eliminated, both signs at once) and the divisor's leading
coefficient proved nonzero; or refuted by an exact counterexample: at a sample point satisfying the assumptions,
a real root of one line that does not solve the other. Neither found: open, never a guess.
"""

import sympy as sp

from ..proof.deciders import decide_positive
from ..proof.notation import text
from . import sample
from .prove import prove_equal

POINTS = 8
UNITS = ((1, 0, 0), (0, 1, 0), (sp.Rational(3, 5), sp.Rational(4, 5), 0), (0, 0, 1))
VALUES = tuple(map(sp.Rational, (1, 2, 3, -1, 5, -2))) + (sp.Rational(1, 2), sp.Rational(4))


def compare(before, after, relation, unknown, assumptions=(), unit=()):
    """A result dict for ``after`` (a list of expressions, each = 0) against ``before`` under ``relation`` (⇔, ⇒)."""
    if len(before) == 1 and len(after) == 1:
        found = _multiple(before[0], after[0], unknown, assumptions)
        if found is not None:
            return _result("correct", method=found)
    if unknown is None:
        return _result("undecided", exact=False, method="undecided: no unknown to solve for, and the two sides "
                                                        "are not one equation times a nonzero number")
    gained = _included(after, before, unknown, assumptions, unit)
    if gained[0] == "refuted":
        return _result("gained_root", f": t = {text(gained[1])} solves this line, not the line before"
                                      f"{at(gained[2])}", method="an exact counterexample")
    lost = _included(before, after, unknown, assumptions, unit) if relation == "⇔" else ("proved", "")
    if lost[0] == "refuted":
        return _lost(before, after, unknown, lost)
    if gained[0] == "proved" and lost[0] == "proved":
        kept = ("the same real solutions: each solution of one line solves the other" if relation == "⇔"
                else "no solution gained: each solution of this line solves the line before")
        method = ", ".join(dict.fromkeys(m for m in (gained[1], lost[1]) if m))
        return _result("correct", method=f"{kept} (polynomial division in t, the remainder 0 by {method})")
    reason = next(part[1] for part in (gained, lost) if part[0] == "open")
    return _result("undecided", exact=False, method=f"undecided: {reason}")


def polynomial(expr, unknown):
    """The coefficients of expr as a polynomial in the unknown (highest first), or None when it is not one."""
    numerator, denominator = sp.fraction(sp.together(expr))
    if denominator.has(unknown):
        return None
    try:
        return sp.Poly(sp.expand(numerator), unknown).all_coeffs()
    except (sp.PolynomialError, sp.GeneratorsNeeded, ValueError, TypeError):
        return None


def _result(code, detail="", *, exact=True, method=""):
    return {"code": code, "detail": detail, "exact": exact, "method": method}


def _multiple(p, q, unknown, assumptions):
    """The method when q = k·p for a constant k ≠ 0 (the same equation rewritten or scaled), else None."""
    candidates = [sp.S.One, sp.S.NegativeOne]
    if unknown is not None:
        cp, cq = polynomial(p, unknown), polynomial(q, unknown)
        if cp and cq and len(cp) == len(cq) and cp[0] != 0:
            k = sp.cancel(cq[0] / cp[0])
            if not k.has(unknown) and k not in candidates:
                candidates.append(k)
    for k in candidates:
        decision = prove_equal(q, k * p, assumptions)
        if decision.verified and _nonzero(k, assumptions):
            scaled = "rewritten" if k == 1 else f"times {text(k)}"
            return f"the same equation {scaled} ({decision.method})"
    return None


def _nonzero(value, assumptions):
    """value ≠ 0 for every admissible value of the parameters, proved."""
    if value.is_number:
        return sample.exactly_nonzero(value)
    return (decide_positive(value, assumptions).verified or decide_positive(-value, assumptions).verified
            or prove_equal(value, 1, assumptions).verified)


def _included(first, second, unknown, assumptions, unit):
    """Every real solution of ``first`` solves ``second``: ("proved", method), ("refuted", root, point), or
    ("open", why)."""
    product = sp.Mul(*second)
    methods, why = [], ""
    for p in first:
        coefficients = polynomial(p, unknown)
        if coefficients is None:
            why = "an equation is not polynomial in t"
            break
        coefficients = _square_free(coefficients, unknown)
        if len(coefficients) == 1:
            if coefficients[0].is_number and coefficients[0] != 0:
                continue  # c = 0 with c ≠ 0: no solutions to keep
            why = "an equation does not involve t"
            break
        if not _nonzero(coefficients[0], assumptions):
            why = f"its leading coefficient {text(coefficients[0])} could be 0"
            break
        target = polynomial(product, unknown)
        if target is None:
            why = "an equation is not polynomial in t"
            break
        decisions = [prove_equal(r, 0, assumptions) for r in _remainder(target, coefficients)]
        if not all(d.verified for d in decisions):
            why = "no proof that each solution of one line solves the other"
            break
        methods.append(", ".join(sorted({d.method for d in decisions})))
    else:
        return ("proved", ", ".join(sorted(set(methods))) or "exact evaluation")
    found = _counterexample(first, product, unknown, assumptions, unit)
    return found if found is not None else ("open", why)


def _square_free(coefficients, unknown):
    """The square-free part's coefficients ((t − a)² = 0 has the one solution t = a), or the same when it fails."""
    try:
        part = sp.Poly(coefficients, unknown).sqf_part()
    except (sp.PolynomialError, sp.DomainError, NotImplementedError, ValueError):
        return coefficients
    return part.all_coeffs()


def _remainder(dividend, divisor):
    """The remainder's coefficients of the dividend divided by the divisor (coefficient lists, highest first)."""
    remainder = list(dividend)
    while len(remainder) >= len(divisor):
        factor = sp.cancel(remainder[0] / divisor[0])
        remainder = [sp.expand(r - factor * d) for r, d in zip(remainder[1:], list(divisor[1:]) + [0] * len(remainder))]
    return remainder or [sp.S.Zero]


def _counterexample(first, product, unknown, assumptions, unit):
    """("refuted", root, point): at an exact sample point that satisfies the assumptions, a real root of ``first``
    where ``product`` is exactly nonzero; None when the points show none."""
    symbols = set().union(*(p.free_symbols for p in first), product.free_symbols) - {unknown}
    for point in points(symbols, unit):
        if not all(sp.expand((a.lhs - a.rhs).xreplace(point)) == 0 for a in assumptions):
            continue
        for p in first:
            for root in _real_roots(p.xreplace(point), unknown):
                value = product.xreplace(point).xreplace({unknown: root})
                if sample.exactly_nonzero(sp.expand(value)):
                    return ("refuted", root, point)
    return None


def points(symbols, unit=()):
    """Exact points, simple ones first (unit vectors such as (1, 0, 0), small integers) so that a counterexample
    reads easily, then the seeded sample points; unit triples lie on the unit sphere, positive symbols are > 0."""
    in_unit = [s for triple in unit for s in triple]
    others = sorted(set(symbols) - set(in_unit), key=str)
    simple = []
    for k in range(POINTS):
        point = {s: v for triple in unit for s, v in zip(triple, UNITS[k % len(UNITS)])}
        for j, symbol in enumerate(others):
            v = VALUES[(k + 3 * j) % len(VALUES)]
            point[symbol] = abs(v) if symbol.is_positive or symbol.is_nonnegative else v
        simple.append(point)
    return simple + sample.points(symbols, unit, count=POINTS)


def _real_roots(expr, unknown):
    """The real roots of a polynomial with exact constant coefficients, each exactly (none if not all are found)."""
    try:
        poly = sp.Poly(sp.expand(expr), unknown)
        if poly.degree() < 1 or poly.degree() > 4:
            return []
        found = sp.roots(poly)
    except (sp.PolynomialError, sp.DomainError, NotImplementedError, ValueError):
        return []
    if sum(found.values()) != poly.degree():
        return []
    return [root for root in found if root.is_real is True]


def _lost(before, after, unknown, lost):
    """A lost solution; a factor divided out when the line before, as written, is a product with that factor."""
    _, root, point = lost
    quotient = sp.cancel(sp.Mul(*before) / sp.Mul(*after))
    factors = [f for p in before for f in sp.Mul.make_args(p) if f.has(unknown)]
    if quotient.has(unknown) and any(not sp.cancel(f / quotient).has(unknown) for f in factors):
        return _result("dropped_factor", f": dividing by {text(sp.factor(quotient))} loses t = {text(root)}"
                                         f"{at(point)}", method="an exact counterexample")
    return _result("lost_root", f": t = {text(root)} solves the line before, not this one{at(point)}",
                   method="an exact counterexample")


def at(point):
    """' (at d = (3/5, 4/5, 0), c = (1, 2, 0), r = 2)': component symbols d1 d2 d3 shown as one vector."""
    if not point:
        return ""
    vectors, scalars = {}, []
    for symbol, value in sorted(point.items(), key=lambda item: str(item[0])):
        name = str(symbol)
        if name[-1:] in "123" and len(name) == 2:
            vectors.setdefault(name[0], []).append(text(value))
        else:
            scalars.append(f"{name} = {text(value)}")
    shown = [f"{name} = ({', '.join(values)})" for name, values in vectors.items()] + scalars
    return " (at " + ", ".join(shown) + ")"
