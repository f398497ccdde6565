"""Rigorous enclosures of real constants in interval arithmetic (mpmath's ``iv``, outward rounding).

An enclosure that excludes 0 proves a constant nonzero in microseconds, where its minimal polynomial can
take seconds (√2 + √3 + √5 + √7 − √(6 − 2√2) has one of degree 32). Only rationals, π, sums, products,
integer powers and real roots of positive numbers are enclosed; anything else has no enclosure here.
"""

from fractions import Fraction

from mpmath import iv

PRECISION = 128  # bits of each endpoint
ZERO = (0, 0, 0, 0)  # mpmath's raw zero; other raw values with a zero mantissa are ±inf or nan


def enclosure(constant):
    """``(low, high)``, exact Fractions with low ≤ constant ≤ high, or None when the constant is not made of the
    parts above (or its enclosure is unbounded)."""
    before, iv.prec = iv.prec, PRECISION
    try:
        found = _enclose(constant)
    finally:
        iv.prec = before
    if found is None:
        return None
    ends = [_exact(end) for end in found._mpi_]
    return None if None in ends else tuple(ends)


def excludes_zero(constant):
    """True when an enclosure of the constant lies strictly on one side of 0 (so the constant is nonzero)."""
    found = enclosure(constant)
    return found is not None and (found[0] > 0 or found[1] < 0)


def _exact(raw):
    """The exact value of a raw mpmath float (sign, mantissa, exponent, bits), or None for ±inf and nan."""
    sign, mantissa, exponent, _ = raw
    if mantissa == 0:
        return Fraction(0) if tuple(raw) == ZERO else None
    value = Fraction(mantissa) * (Fraction(2) ** exponent)
    return -value if sign else value


def _enclose(expr):
    if expr.is_Rational:
        return iv.mpf(int(expr.p)) / iv.mpf(int(expr.q))
    if expr.is_NumberSymbol and str(expr) == "pi":
        return iv.pi
    if expr.is_Add or expr.is_Mul:
        parts = [_enclose(arg) for arg in expr.args]
        if any(part is None for part in parts):
            return None
        total = parts[0]
        for part in parts[1:]:
            total = total + part if expr.is_Add else total * part
        return total
    if expr.is_Pow and expr.exp.is_Rational:
        base = _enclose(expr.base)
        if base is None:
            return None
        p, q = int(expr.exp.p), int(expr.exp.q)
        if q != 1:
            if not base.a > 0:  # a root of a number that may be ≤ 0: not a real root here
                return None
            base = iv.sqrt(base) if q == 2 else iv.exp(iv.log(base) / q)
        if p < 0 and not (base.a > 0 or base.b < 0):
            return None  # 1/x with 0 possibly in x
        return base ** p if p > 0 else 1 / base ** (-p)
    return None
