"""The names a student's working may use: the exercise's vectors, matrix and scalars, each bound to a SymPy value.

Exercise 1: ``x``, ``y``, ``A`` and ``z = x × y`` are the sheet's (or a variant's) numbers. Exercise 2: ``d``, ``c``,
``o`` are vectors in components (``d1 d2 d3`` …; a variant's numbers), ``t`` and ``r`` real scalars, ``a`` and
``D`` the sheet's a = ⟨d, c⟩ and D = √(‖c‖² − a²) (with a variant's origin o, c − o for c). The unknown of an
equation is ``t``.
"""

from dataclasses import dataclass, field, replace

import sympy as sp

from .parse import Vocabulary

EXERCISES = ("exercise1", "exercise2")
SIGNS = {">": "positive", "≥": "nonnegative", ">=": "nonnegative"}


@dataclass(frozen=True)
class Lexicon:
    """An exercise's names for a working: their values, the unknown of its equations, and the assumptions the sheet
    makes that a student must state (``implicit``: text and equation, e.g. ‖d‖ = 1), unit triples for sampling."""

    exercise: str
    names: dict
    unknown: object = None
    implicit: tuple = ()
    unit: tuple = ()
    scalars: tuple = ()
    signs: dict = field(default_factory=dict)

    @property
    def vocabulary(self):
        """The parser's vocabulary: these names, tuples as vectors, vector algebra."""
        return Vocabulary(frozenset(self.names), vectors=True, algebra=True)

    def signed(self, name, relation):
        """The lexicon with ``name > 0`` (or ``≥ 0``) assumed; ValueError unless the name is a scalar symbol."""
        if name not in self.scalars or not isinstance(self.names[name], sp.Symbol):
            allowed = ", ".join(n for n in self.scalars if isinstance(self.names[n], sp.Symbol)) or "none here"
            raise ValueError(f"a sign can be assumed of a scalar symbol ({allowed}), not of {name!r}")
        old = self.names[name]
        new = sp.Symbol(str(old), **{SIGNS[relation]: True})
        names = {k: (v.xreplace({old: new}) if isinstance(v, sp.Basic) else v) for k, v in self.names.items()}
        unknown = new if self.unknown == old else self.unknown
        return replace(self, names=names, unknown=unknown, signs={**self.signs, name: SIGNS[relation]})


def lexicon(exercise, variant=None):
    """The Lexicon of ``exercise`` (``exercise1`` or ``exercise2``), at a variant's numbers when its id is given;
    ValueError names an unknown exercise or variant."""
    if exercise not in EXERCISES:
        raise ValueError(f"exercise: expected one of {', '.join(EXERCISES)}, got {exercise!r}")
    found = None
    if variant is not None:
        from ..sheet.variants import variant as find

        found = find(variant)
    return _exercise1(found) if exercise == "exercise1" else _exercise2(found)


def _exercise1(found):
    from ..sheet import exercise1 as ex

    x, y, A = (ex.x_value, ex.y_value, ex.A_value) if found is None else (found.x, found.y, found.A)
    names = {"x": x, "y": y, "A": A, "z": sp.ImmutableMatrix(x.cross(y))}
    return Lexicon("exercise1", names)


def _exercise2(found):
    from ..sheet import exercise2 as ex

    t = ex.t
    if found is None:
        d, c, o = (sp.ImmutableMatrix(v) for v in (ex.d_components, ex.c_components, ex.o_components))
        r = ex.r
        implicit = (("‖d‖ = 1", sp.Eq(sum(s**2 for s in ex.d_components), 1)),)
        unit, seen = (tuple(ex.d_components),), c
    else:
        d, c, o, r = found.d, found.c, found.o, found.r
        implicit, unit, seen = (), (), c - o
    a = sum((di * ci for di, ci in zip(d, seen)), sp.S.Zero)
    D = sp.sqrt(sum((ci**2 for ci in seen), sp.S.Zero) - a**2)
    names = {"d": d, "c": c, "o": o, "t": t, "r": r, "a": a, "D": D}
    return Lexicon("exercise2", names, t, implicit, unit, scalars=("t", "r"))
