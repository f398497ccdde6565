"""Exact equality of two answers: the package's deciders first, then sound rewrites for what they leave open.

Each decider either proves a = b or says it could not; none of them samples. The rewrites used
(trigonometric expansion, rewriting to exp, the tangent half-angle substitution, equal arguments of the
same function, SymPy's simplify) are identities, so a zero they reach is a proof. Two constant angles a, b
less than 2π apart are equal when cos a = cos b exactly and sin a, sin b are clearly of one sign.
"""

from math import lcm

import sympy as sp
from sympy.polys.polyerrors import BasePolynomialError

from ..proof.deciders import Decision
from ..proof.deciders import decide_equal as _decide_equal


def decide_equal(a, b, assumptions=()):
    """The package's decider, with the polynomial errors it does not expect (e.g. I among coefficients) as undecided."""
    try:
        return _decide_equal(a, b, assumptions)
    except (BasePolynomialError, NotImplementedError) as error:
        return Decision(False, f"undecided: {type(error).__name__}")


def prove_equal(a, b, assumptions=(), *, rewrite=True):
    """Decide a = b exactly (matrices entry by entry, stopping at the first entry refuted or left open).

    ``rewrite=False`` skips the slower rewrites, for when numbers already show that a ≠ b somewhere.
    """
    if isinstance(a, sp.MatrixBase) or isinstance(b, sp.MatrixBase):
        return _entrywise(a, b, assumptions, rewrite)
    decision = decide_equal(a, b, assumptions)
    if decision.verified or refuted(decision) or not rewrite:
        return decision
    for decider in (_equal_arguments, _half_angle, _rewritten, _angles, _simplified):
        found = decider(a, b, assumptions)
        if found is not None:
            return found
    return decision


def _entrywise(a, b, assumptions, rewrite):
    if not (isinstance(a, sp.MatrixBase) and isinstance(b, sp.MatrixBase)):
        return Decision(False, "refuted: a matrix is compared with a scalar")
    if a.shape != b.shape:
        return Decision(False, f"refuted: shapes {a.shape} and {b.shape} differ")
    methods = set()
    for x, y in zip(a, b):
        decision = prove_equal(x, y, assumptions, rewrite=rewrite)
        if not decision.verified:
            return Decision(False, "entrywise: " + decision.method)
        methods.add(decision.method)
    return Decision(True, "entrywise: " + ", ".join(sorted(methods)))


def refuted(decision):
    """A decision that proves the two sides differ (not merely that it could not prove them equal)."""
    return not decision.verified and "refuted" in decision.method


def _equal_arguments(a, b, assumptions):
    """f(u) = f(v) whenever u = v: e.g. acos(1/(3(√2−1))) and acos((1+√2)/3)."""
    if isinstance(a, sp.Function) and a.func == b.func and len(a.args) == len(b.args):
        decisions = [prove_equal(x, y, assumptions) for x, y in zip(a.args, b.args)]
        if all(d.verified for d in decisions):
            return Decision(True, f"equal arguments of {a.func.__name__}")
    return None


def _rewritten(a, b, assumptions):
    """Trigonometric identities: expand sums of angles, rewrite in exp, and let the terms cancel."""
    difference = a - b
    if not difference.atoms(sp.Function):
        return None
    for form in (sp.expand_trig(difference), difference.rewrite(sp.asin)):
        candidate = sp.expand(form.rewrite(sp.exp))
        if candidate == 0 or decide_equal(candidate, 0, assumptions).verified:
            return Decision(True, "trigonometric expansion and exponential rewriting")
    return None


def _simplified(a, b, assumptions):
    """SymPy's simplify reaching 0 (under the wall-clock guard, as it can be slow)."""
    difference = a - b
    if not difference.atoms(sp.Function):
        return None
    if sp.simplify(difference) == 0:
        return Decision(True, "simplification")
    return None


TRIGONOMETRIC = (sp.sin, sp.cos, sp.tan, sp.sec, sp.csc, sp.cot)
INVERSE = (sp.asin, sp.acos, sp.atan)


def _half_angle(a, b, assumptions):
    """A rational trigonometric identity: each x = L·θ (arguments become whole multiples of θ), multiple angles
    expanded, then sin θ = 2t/(1+t²) and cos θ = (1−t²)/(1+t²) turn both sides into rational functions of t."""
    difference = (a - b).rewrite(sp.cos, sp.sin).replace(sp.tan, lambda u: sp.sin(u) / sp.cos(u))
    difference = difference.replace(sp.sec, lambda u: 1 / sp.cos(u)).replace(sp.csc, lambda u: 1 / sp.sin(u))
    difference = difference.replace(sp.cot, lambda u: sp.cos(u) / sp.sin(u))
    calls = difference.atoms(sp.sin, sp.cos)
    if not calls or difference.atoms(sp.Function) - calls:
        return None
    variables = set().union(*(c.free_symbols for c in calls))
    outside = difference.xreplace({c: sp.Dummy() for c in calls}).free_symbols
    if not variables or variables & outside:  # x both inside and outside sin, cos: not rational in t
        return None
    scale = {}
    for call in calls:
        argument = sp.expand(call.args[0])
        for x in variables:
            q = argument.coeff(x)
            if not q.is_Rational:
                return None
            scale[x] = lcm(scale.get(x, 1), int(q.q))
    angles = {x: sp.Dummy("theta") for x in variables}
    expanded = sp.expand_trig(difference.xreplace({x: scale[x] * angles[x] for x in variables}))
    halves = {}
    for theta in angles.values():
        t = sp.Dummy("t")
        halves[sp.sin(theta)], halves[sp.cos(theta)] = 2 * t / (1 + t**2), (1 - t**2) / (1 + t**2)
    if expanded.atoms(sp.Function) - set(halves):
        return None
    numerator = sp.numer(sp.together(expanded.xreplace(halves)))
    if sp.expand(numerator) == 0 or decide_equal(numerator, 0, assumptions).verified:
        return Decision(True, "tangent half-angle substitution: a rational identity")
    return None


def _angles(a, b, assumptions):
    """Constant angles such as atan(√(9−(1+√2)²)/(1+√2)) and acos((1+√2)/3): real, less than 2π apart
    (30-digit evaluation, with a wide margin), cos a = cos b exactly, so a = ±b + 2πk; sin a and sin b of one
    sign, far from 0, rule out −b; |a − b| < 2π leaves k = 0."""
    difference = a - b
    if difference.free_symbols or not difference.atoms(*INVERSE):
        return None
    for call in difference.atoms(sp.Function):
        if not isinstance(call, INVERSE):
            return None
        value = sp.N(call.args[0], 30)
        if not value.is_real or (not isinstance(call, sp.atan) and abs(value) > 1):
            return None
    gap = sp.N(difference, 30)
    if not gap.is_real or abs(gap) > 6:
        return None
    sines = sp.N(sp.sin(a), 30), sp.N(sp.sin(b), 30)
    if not all(s.is_real and abs(s) > 1e-10 for s in sines) or (sines[0] > 0) != (sines[1] > 0):
        return None
    cosines = sp.expand_trig(sp.cos(a)), sp.expand_trig(sp.cos(b))
    if any(c.atoms(sp.Function) for c in cosines):
        return None
    if decide_equal(*cosines, assumptions).verified:
        return Decision(True, "angles less than 2π apart with equal cosines (minimal polynomial) and sines of one sign")
    return None
