"""Exact deciders for a claimed equality or inequality: each either proves it or says it could not."""

import itertools
from dataclasses import dataclass

import sympy as sp

X = sp.Symbol("X")


@dataclass(frozen=True)
class Decision:
    """The outcome of deciding one claim: proved or not, and which decider said so (or why not)."""

    verified: bool
    method: str

    def __bool__(self):
        return self.verified


def explicit(expr, bindings=None):
    """The claim in components: names bound to their definitions, ⟨·,·⟩ and ‖·‖ expanded."""
    expr = sp.sympify(expr)
    for _ in range(len(bindings or ())):
        bound = expr.xreplace(bindings)
        if bound == expr:
            break
        expr = bound
    expr = expr.doit()
    if isinstance(expr, sp.MatrixExpr) and not expr.atoms(sp.MatrixSymbol):
        expr = expr.as_explicit()
    return expr


def decide_equal(lhs, rhs, assumptions=(), bindings=None):
    """Decide lhs = rhs exactly: entrywise for matrices, else by evaluation, minimal polynomial or ideal membership."""
    lhs, rhs = explicit(lhs, bindings), explicit(rhs, bindings)
    lhs, rhs, relations = _apply_assumptions((lhs, rhs), assumptions, bindings)
    if lhs.atoms(sp.Float) or rhs.atoms(sp.Float):
        return Decision(False, "undecided: decimals are not exact")
    if isinstance(lhs, sp.MatrixBase) or isinstance(rhs, sp.MatrixBase):
        return _decide_entrywise(lhs, rhs, relations)
    return _decide_scalar(lhs - rhs, relations)


def decide_positive(expr, assumptions=(), bindings=None):
    """Decide expr > 0 from SymPy's assumptions on the symbols, after substituting assumed values."""
    expr, _ = _apply_assumptions((explicit(expr, bindings),), assumptions, bindings)
    if isinstance(expr, sp.MatrixBase):
        return Decision(False, "refuted: a vector has no sign")
    for form in (expr, sp.expand(expr), sp.factor(expr)):
        if form.is_positive:
            return Decision(True, "sign analysis")
    if _squares_plus_positive(expr):
        return Decision(True, "sign analysis: squares plus a positive rest")
    return Decision(False, "undecided: sign not determined by the assumptions")


def _squares_plus_positive(expr):
    """expr is (real)² + … + rest with rest > 0 for some choice of the squares kept whole."""
    terms = sp.Add.make_args(expr)
    squares = [a for a in terms if a.is_Pow and a.exp.is_even and a.base.is_real]
    for count in range(len(squares), 0, -1):
        for kept in itertools.combinations(squares, count):
            rest = sp.expand(sp.Add(*(a for a in terms if a not in kept)))
            if rest.is_positive:
                return True
    return False


def _apply_assumptions(exprs, assumptions, bindings):
    """Substitute each assumption v = e or v^k = e (in order); keep the others as relations for the ideal."""
    exprs, relations = list(exprs), []
    rules = [(eq.lhs, explicit(eq.rhs, bindings)) for eq in assumptions]
    for index, (lhs, rhs) in enumerate(rules):
        if lhs.is_Symbol or (lhs.is_Pow and lhs.base.is_Symbol and lhs.exp.is_Integer):
            def replace(e, lhs=lhs, rhs=rhs):
                return e.xreplace({lhs: rhs}) if lhs.is_Symbol else e.subs(lhs, rhs)

            exprs = [replace(e) for e in exprs]
            rules[index + 1:] = [(replace(left), replace(right)) for left, right in rules[index + 1:]]
        else:
            relations.append(explicit(lhs, bindings) - rhs)
    return (*exprs, relations)


def _decide_entrywise(lhs, rhs, relations):
    """Matrices are equal when their shapes agree and every entry is proved equal."""
    if not (isinstance(lhs, sp.MatrixBase) and isinstance(rhs, sp.MatrixBase)):
        return Decision(False, "refuted: a matrix is compared with a scalar")
    if lhs.shape != rhs.shape:
        return Decision(False, f"refuted: shapes {lhs.shape} and {rhs.shape} differ")
    decisions = [_decide_scalar(a - b, relations) for a, b in zip(lhs, rhs)]
    failed = [d for d in decisions if not d.verified]
    if failed:
        return Decision(False, "entrywise: " + failed[0].method)
    methods = sorted({d.method for d in decisions})
    return Decision(True, "entrywise: " + ", ".join(methods))


def _decide_scalar(difference, relations):
    """Prove difference = 0, trying the cheapest exact decider that applies."""
    if difference == 0:
        return Decision(True, "exact evaluation")
    if difference.atoms(sp.MatrixSymbol):
        return Decision(False, "undecided: a vector is not bound to components")
    if not difference.free_symbols:
        return _decide_constant(difference)
    return _decide_ideal(difference, relations)


def _decide_constant(difference):
    """An algebraic number is zero exactly when its minimal polynomial is X."""
    try:
        polynomial = sp.minimal_polynomial(difference, X)
    except (sp.polys.polyerrors.NotAlgebraic, NotImplementedError):
        return Decision(False, "undecided: not an algebraic number")
    if polynomial == X:
        return Decision(True, "minimal polynomial")
    return Decision(False, f"refuted: minimal polynomial {polynomial}")


def _decide_ideal(difference, relations):
    """Radicals become fresh symbols s with s^q = radicand; then the numerator must lie in the ideal."""
    relations = [sp.expand(r) for r in relations]
    expr, radical_relations, radicals = _eliminate_radicals(difference, _normal_form(relations))
    expr, frozen = _freeze_atoms(expr)
    relations = relations + radical_relations
    symbols = set().union(expr.free_symbols, *(r.free_symbols for r in relations)) - set(radicals)
    generators = radicals + sorted(symbols, key=str)  # lex, radicals first: s² leads each s² − radicand
    try:
        field = sp.polys.fields.FracField(generators, sp.QQ, sp.polys.orderings.lex)
        numerator = field.from_expr(expr).numer
        ideal = [field.ring.from_expr(r) for r in relations]
    except (ValueError, sp.polys.polyerrors.PolynomialError, sp.polys.polyerrors.CoercionFailed):
        return Decision(False, "undecided: not a rational function with rational coefficients")
    if not numerator:
        return Decision(True, "radical elimination" if radical_relations else "polynomial expansion")
    if not ideal:
        if frozen:
            return Decision(False, "undecided: the difference involves functions the deciders do not expand")
        return Decision(False, "refuted: the expanded difference is a nonzero polynomial")
    if not numerator.rem(sp.polys.groebnertools.groebner(ideal, field.ring)):
        return Decision(True, "Gröbner basis reduction")
    return Decision(False, "undecided: not in the ideal generated by the assumptions")


def _normal_form(relations):
    """A map from a polynomial to its normal form modulo the assumptions, so radicands equal under them are one."""
    if not relations:
        return sp.expand
    symbols = sorted(set().union(*(r.free_symbols for r in relations)), key=str)
    try:
        basis = sp.groebner(relations, *symbols, order="lex").exprs
    except sp.polys.polyerrors.PolynomialError:
        return sp.expand

    def reduce(polynomial):
        polynomial = sp.expand(polynomial)
        others = sorted(polynomial.free_symbols - set(symbols), key=str)
        try:  # lex, the assumptions' symbols first: the basis stays a Gröbner basis with the others appended
            return sp.expand(sp.reduced(polynomial, basis, *symbols, *others, order="lex")[1])
        except sp.polys.polyerrors.PolynomialError:
            return polynomial

    return reduce


def _eliminate_radicals(expr, normal_form=sp.expand):
    """Replace each (N/D)**(p/q) by s**p, s fresh, innermost first; return the expression, the s**q·D − N, the s.

    N and D are taken modulo the assumptions (``normal_form``), so √(d·d·x) and √x are one radical when d·d = 1.
    """
    fresh, relations = {}, []
    while True:
        radicals = sorted((p for p in expr.atoms(sp.Pow) if _is_radical(p)), key=sp.default_sort_key)
        if not radicals:
            return expr, relations, list(fresh.values())
        power = next(p for p in radicals if not any(_is_radical(q) for q in p.base.atoms(sp.Pow)))
        numerator, denominator = (normal_form(part) for part in _fraction(power.base))
        if denominator.is_Number:
            numerator, denominator = sp.expand(numerator / denominator), sp.S.One
        if numerator.is_Number and denominator == 1 and numerator != power.base:
            # e.g. √(d·d) with d·d = 1: the radical's value is fixed, not just its square
            expr = expr.xreplace({power: numerator**power.exp})
            continue
        content, base = numerator.as_content_primitive()
        if content.is_positive and content != 1 and base != 1:
            expr = expr.xreplace({power: content**power.exp * (base / denominator) ** power.exp})
            continue
        key = (base, denominator, power.exp.q)
        if key not in fresh:
            fresh[key] = sp.Dummy("s")
            relations.append(fresh[key] ** power.exp.q * denominator - base)
        expr = expr.xreplace({power: fresh[key] ** power.exp.p})


def _fraction(expr):
    """Numerator and denominator of a rational function, cancelled (fast, in SymPy's sparse polynomials)."""
    symbols = sorted(expr.free_symbols, key=str)
    try:
        value = sp.polys.fields.FracField(symbols, sp.QQ).from_expr(expr) if symbols else None
    except (ValueError, sp.polys.polyerrors.PolynomialError, sp.polys.polyerrors.CoercionFailed):
        value = None
    if value is None:
        return sp.fraction(sp.cancel(sp.together(expr)))
    return value.numer.as_expr(), value.denom.as_expr()


def _is_radical(power):
    """A power with a non-integer rational exponent, such as √v or v^(-1/2)."""
    return power.exp.is_Rational and not power.exp.is_Integer


def _freeze_atoms(expr):
    """Treat every non-polynomial piece (cos(v), 2**v, π) as an independent symbol: sound, if incomplete."""
    pieces = expr.atoms(sp.Function, sp.NumberSymbol)
    pieces |= {p for p in expr.atoms(sp.Pow) if not p.exp.is_Integer}
    return expr.xreplace({f: sp.Dummy("f") for f in sorted(pieces, key=sp.default_sort_key)}), bool(pieces)
