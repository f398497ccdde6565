"""Exact equality of two answers: the package's deciders first, then sound rewrites for what they leave open.

Each decider either proves a = b or says it could not; none of them samples. The rewrites used
(trigonometric expansion, rewriting to exp, equal arguments of the same function, SymPy's simplify)
are identities, so a zero they reach is a proof.
"""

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
    for decider in (_equal_arguments, _rewritten, _simplified):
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
