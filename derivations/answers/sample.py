"""Seeded exact sample points that satisfy a question's assumptions: counterexamples and closeness, never proofs.

A point gives every symbol a small rational value; unit vectors get rational points of the unit sphere
(2a, 2b, 1 − a² − b²)/(1 + a² + b²), so ‖d‖ = 1 holds exactly. At such a point the difference of two
answers is a constant: when that constant is exactly nonzero, the answers differ (an exact refutation).
"""

import random

import sympy as sp
from sympy.polys.polyerrors import BasePolynomialError

from ..proof.deciders import X
from .enclose import excludes_zero

SEED = 20260101
POINTS = 4


def points(symbols, unit=(), count=POINTS, seed=SEED):
    """``count`` seeded points, each a dict Symbol -> Rational, with every unit triple on the unit sphere."""
    generator = random.Random(seed)
    in_unit = {s for triple in unit for s in triple}
    chosen = []
    for _ in range(count):
        point = {}
        for triple in unit:
            a, b = (sp.Rational(generator.randint(-9, 9), generator.randint(1, 5)) for _ in range(2))
            scale = 1 + a**2 + b**2
            point.update(zip(triple, (2 * a / scale, 2 * b / scale, (1 - a**2 - b**2) / scale)))
        for symbol in sorted(set(symbols) - in_unit, key=str):
            low = 1 if symbol.is_positive or symbol.is_nonnegative else -9
            point[symbol] = sp.Rational(generator.randint(low, 9) or 1, generator.randint(1, 4))
        chosen.append(point)
    return chosen


def at(value, point):
    """The value at a point, exactly (matrices entry by entry)."""
    return value.xreplace(point)


def exactly_nonzero(constant):
    """True when a constant is provably nonzero: rational and not 0, an interval enclosure that excludes 0, or an
    algebraic number whose minimal polynomial is not X."""
    if constant.is_Rational:
        return constant != 0
    if constant.has(sp.Float) or not constant.is_number:
        return False
    if excludes_zero(constant):
        return True
    try:
        return sp.minimal_polynomial(constant, X) != X
    except (BasePolynomialError, NotImplementedError, ValueError):
        return False


def numeric(constant, digits=30):
    """A complex approximation of a constant, or None when it does not evaluate to a finite number."""
    try:
        value = sp.N(constant, digits)
        if not value.is_number or value.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
            return None
        return complex(value)
    except (TypeError, ValueError, OverflowError, ZeroDivisionError, ArithmeticError):
        return None


def entries(value):
    """The scalar entries of a value (itself for a scalar)."""
    return list(value) if isinstance(value, sp.MatrixBase) else [value]
