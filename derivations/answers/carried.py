"""Error carried forward: a later answer that follows correctly from the student's own wrong earlier answers.

ẑ = their z/‖their z‖, ‖z‖ of their z, u = A·their ẑ (or A·their z/‖their z‖), cos from their ⟨x, y⟩ and
norms, the angle from their cosine; in a variant, t_near and t_far from their D². Guarded against the
stock-answer trick: an earlier answer earns nothing forward unless it is a genuine attempt (see ``genuine``).
"""

from dataclasses import dataclass

import sympy as sp

from ..sheet import catalog, exercise1
from . import guard
from .build import BuildError, build, is_matrix
from .context import Context
from .judge import judge
from .latex import looks_like_latex, parse_latex
from .limits import DEFAULT, LimitError
from .parse import ParseError, Vocabulary, parse
from .verdict import Verdict

CORRECT = ("correct", "correct_unsimplified")
NUMBERS = Vocabulary()  # the quantities that carry forward are numbers and vectors: no symbols


@dataclass(frozen=True)
class Rule:
    """A quantity computed from earlier ones: ``follow(values, numbers)`` with values by quantity."""

    needs: tuple
    follow: object
    variant_only: bool = False


def _norm(v):
    return sp.sqrt(sp.expand(v.dot(v)))


RULES = {
    "exercise1.norm_z": (Rule(("exercise1.z",), lambda v, n: _norm(v["exercise1.z"])),),
    "exercise1.z_hat": (Rule(("exercise1.z",), lambda v, n: v["exercise1.z"] / _norm(v["exercise1.z"])),),
    "exercise1.u": (Rule(("exercise1.z_hat",), lambda v, n: n["A"] * v["exercise1.z_hat"]),
                    Rule(("exercise1.z",), lambda v, n: n["A"] * v["exercise1.z"] / _norm(v["exercise1.z"]))),
    "exercise1.cos_angle": (Rule(("exercise1.inner_xy", "exercise1.norm_x", "exercise1.norm_y"),
                                 lambda v, n: v["exercise1.inner_xy"]
                                 / (v["exercise1.norm_x"] * v["exercise1.norm_y"])),),
    "exercise1.angle": (Rule(("exercise1.cos_angle",), lambda v, n: sp.acos(v["exercise1.cos_angle"])),),
    "exercise2.t_near": (Rule(("exercise2.D_squared",),
                              lambda v, n: n["a"] - sp.sqrt(n["r"] ** 2 - v["exercise2.D_squared"]), True),),
    "exercise2.t_far": (Rule(("exercise2.D_squared",),
                             lambda v, n: n["a"] + sp.sqrt(n["r"] ** 2 - v["exercise2.D_squared"]), True),),
}


def depends_on(quantity):
    """The earlier quantities whose wrong answers can carry forward into this one."""
    return tuple(dict.fromkeys(q for rule in RULES.get(quantity, ()) for q in rule.needs))


def genuine(value, truth):
    """An earlier answer worth carrying forward: a real number (or vector) of the truth's shape, not zero (later
    steps divide by it or by its norm), and not 0s and ±1s standing in for something that is not; surds or not."""
    if is_matrix(value) != is_matrix(truth) or (is_matrix(value) and value.shape != truth.shape):
        return False
    entries = list(value) if is_matrix(value) else [value]
    expected = list(truth) if is_matrix(truth) else [truth]
    if any(not e.is_number or e.has(sp.Float, sp.zoo, sp.nan, sp.I) or e.is_real is False for e in entries):
        return False
    if all(sp.expand(e) == 0 for e in entries):
        return False
    trivial = {sp.Integer(-1), sp.S.Zero, sp.S.One}
    return not (all(e in trivial for e in entries) and not all(t in trivial for t in expected))


def _truths(quantities, variant):
    """The expected values of the given quantities, and the numbers the rules use (A; a and r in a variant)."""
    if variant is None:
        return {q: catalog.result(q).value for q in quantities}, {"A": exercise1.A_value}
    from ..sheet.variants import variant as find

    found = find(variant)
    numbers = {"A": found.A, "a": found.d.dot(found.c - found.o), "r": found.r}
    return {q: found.expected(q) for q in quantities}, numbers


def _parsed(text, limits):
    """An answer read by the package's own parser (plain text or LaTeX, numbers only), or None."""
    if not isinstance(text, str):
        return None
    try:
        return parse_latex(text, NUMBERS, limits) if looks_like_latex(text) else parse(text, NUMBERS, limits)
    except (ParseError, LimitError):
        return None


def _value(text, limits):
    """An earlier answer's value (a number or vector, no symbols), or None when it cannot be read."""
    parsed = _parsed(text, limits)
    if parsed is None:
        return None
    try:
        value = build(parsed.tree, {}).value
    except (BuildError, ValueError, TypeError):
        return None
    return value if is_matrix(value) or isinstance(value, sp.Basic) else None


def _follow_ons(quantity, earlier, variant, limits):
    """(follow-on expected value, the quantities it came from) for each rule the earlier answers feed."""
    rules = [r for r in RULES.get(quantity, ()) if any(q in earlier for q in r.needs)
             and not (r.variant_only and variant is None)]
    if not rules:
        return
    needed = {q for r in rules for q in r.needs} | {quantity}
    truths, numbers = _truths(needed, variant)
    for rule in rules:
        values, used = {}, []
        for q in rule.needs:
            if q in earlier:
                value = _value(earlier[q], limits)
                if value is None or not genuine(value, truths[q]):
                    break
                values[q] = value
                used.append(q)
            else:
                values[q] = truths[q]
        else:
            follow = rule.follow(values, numbers)
            if not follow.has(sp.zoo, sp.nan, sp.I):
                yield follow, used


def _judged(quantity, parsed, earlier, variant, limits):
    """Judge the answer against each follow-on value in turn; the first proved equal wins."""
    for follow, used in _follow_ons(quantity, earlier, variant, limits):
        question = Context(quantity, sp.ImmutableMatrix(follow) if is_matrix(follow) else follow)
        last = None
        for last in judge(parsed, question):  # noqa: B007 - the best result is the last
            pass
        if last is not None and last["code"] in CORRECT:
            yield {"code": "carried_forward", "used": used}
            return


def carried_forward(quantity, answer, earlier, *, variant=None, limits=DEFAULT):
    """A ``carried_forward`` Verdict when the answer follows from the student's wrong earlier answers, else None.

    ``earlier`` maps each earlier quantity to the text of the student's latest answer to it, which was not
    correct. The answers are read by the package's parser; the work runs in the guarded worker, within the
    same time limit as any check.
    """
    parsed = _parsed(answer, limits)
    if parsed is None or not any(q in earlier for q in depends_on(quantity)):
        return None
    outcome, _ = guard.bounded(lambda: _judged(quantity, parsed, earlier, variant, limits), limits.seconds)
    if not isinstance(outcome, dict) or outcome.get("code") != "carried_forward":
        return None
    names = ", ".join(q.partition(".")[2] for q in outcome["used"])
    return Verdict.of("carried_forward", f" ({names})", method=f"proved equal to the value from your {names}")
