"""The common mistakes, each proved exactly: a wrong sign, a conjugate surd, the wrong length, a multiple, entries.

A candidate is tried only when it agrees with the answer numerically at a sample point (``plausible``):
sampling chooses what to prove, the deciders prove it.
"""

import sympy as sp

from . import sample
from .build import is_matrix
from .prove import prove_equal, refuted
from .verdict import result


def by_entry(value, expected, context, diagnosis):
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
        close = plausible(v, e, context)
        decision = prove_equal(v, e, context.assumptions, rewrite=close)
        if decision.verified:
            right.append(label)
        elif refuted(decision) or not close:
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


def diagnose(value, expected, context):
    """The common mistakes, each proved exactly: negated, a conjugate surd, parallel with the wrong length, scaled.

    A candidate is only tried when it agrees with the answer numerically: sampling chooses what to prove.
    """
    assumptions = context.assumptions
    if is_matrix(expected) and expected.shape[1] == 1 and expected.shape[0] > 1:
        found = _parallel(value, expected, context)
        if found is not None:
            return found
    elif plausible(value, -expected, context) and prove_equal(value, -expected, assumptions).verified:
        return result("wrong_sign", method="proved equal to −expected")
    for conjugate in _conjugates(expected):
        if plausible(value, conjugate, context) and prove_equal(value, conjugate, assumptions).verified:
            return result("conjugate", method="proved equal to a conjugate")
    if not is_matrix(expected) and expected.free_symbols:
        return _scaled(value, expected, context)
    return None


def plausible(value, candidate, context):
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
    if not plausible(value, k * expected, context):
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

