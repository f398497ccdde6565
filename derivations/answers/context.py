"""What a question expects: the value, the symbols an answer may use, the assumptions, whether it is an equation."""

from dataclasses import dataclass, field
from functools import cache

import sympy as sp

from ..sheet import catalog

EXERCISES = ("exercise1", "exercise2")  # the sheet's questions; formulations are for kernels, not for students
EQUATIONS = frozenset({"exercise2.sphere_vector_form", "exercise2.ray_substituted", "exercise2.quadratic"})


@dataclass(frozen=True)
class Context:
    """One question: the expected value (in components), its symbols by name, assumptions, kind.

    ``sheet`` is the expected value at the sheet's origin o = 0, used when an answer does not mention o;
    ``unit`` lists component triples assumed to be unit vectors; ``samplable`` says whether sample points
    can satisfy every assumption (they can when each assumption is such a unit vector). ``definitions``
    are the sheet's abbreviations an answer may use (name: (value, what it means)).
    """

    name: str
    expected: object
    symbols: dict = field(default_factory=dict)
    assumptions: tuple = ()
    equation: bool = False
    sheet: object = None
    origin: frozenset = frozenset()
    unit: tuple = ()
    samplable: bool = True
    definitions: dict = field(default_factory=dict)

    @property
    def names(self):
        """What each name in an answer stands for: the symbols, and the sheet's abbreviations by their values."""
        return {**self.symbols, **{name: value for name, (value, _) in self.definitions.items()}}

    def expected_for(self, value):
        """The expected value to compare with: the sheet's o = 0 form when the answer has no o in it."""
        if self.sheet is not None and not (_free_symbols(value) & self.origin):
            return self.sheet
        return self.expected

    def describe(self):
        """A short description for ``derivations check --list``: kind, shape and symbols, not the value."""
        kind = "equation (… = 0)" if self.equation else "value"
        vector = isinstance(self.expected, sp.MatrixBase)
        shape = "×".join(map(str, self.expected.shape)) + " vector" if vector else "scalar"
        names = ", ".join(sorted(self.symbols, key=_natural)) or "none"
        line = f"{self.name}: {kind}, {shape}; symbols: {names}"
        if self.definitions:
            line += "; abbreviations: " + ", ".join(meaning for _, meaning in self.definitions.values())
        if self.assumptions:
            line += "; assumes " + ", ".join(f"{sp.sstr(a.lhs)} = {sp.sstr(a.rhs)}" for a in self.assumptions)
        if self.sheet is not None:
            line += "; without o1, o2, o3 the sheet's origin o = 0 is meant"
        return line


def _natural(name):
    return (name.rstrip("0123456789"), name)


def _free_symbols(value):
    from .build import Equation

    if isinstance(value, Equation):
        return value.lhs.free_symbols | value.rhs.free_symbols
    return value.free_symbols


@cache
def context(quantity):
    """The Context of a catalog quantity such as ``exercise1.cos_angle``; ValueError names an unknown one."""
    exercise = str(quantity).partition(".")[0]
    if exercise not in EXERCISES and exercise in catalog.NAMES:
        raise ValueError(f"quantity: only the sheet's results can be checked ({', '.join(EXERCISES)}), "
                         f"got {quantity!r}")
    result = catalog.result(quantity)
    if exercise == "exercise2":
        return _exercise2(quantity, result.value)
    return Context(str(quantity), result.value, equation=quantity in EQUATIONS)


def _exercise2(quantity, value):
    """Exercise 2: the ray's symbols, a unit direction, and the sheet's origin o = 0."""
    from ..sheet import exercise2 as ex

    symbols = [ex.t, ex.r, ex.x, ex.y, ex.z, *ex.d_components, *ex.c_components, *ex.o_components]
    unit = tuple(ex.d_components)
    assumptions = (sp.Eq(sum(s**2 for s in unit), 1),)
    sheet = value.xreplace(ex.SHEET_ORIGIN)
    return Context(str(quantity), value, {str(s): s for s in symbols}, assumptions, quantity in EQUATIONS,
                   sheet if sheet != value else None, frozenset(ex.o_components), (unit,),
                   definitions=_abbreviations(quantity))


def _abbreviations(quantity):
    """The sheet's a = ⟨d, c⟩, D = √(‖c‖² − a²), b = √(r² − D²) (at o = 0); never the quantity itself (D²)."""
    from ..sheet import exercise2 as ex

    a = sum(di * ci for di, ci in zip(ex.d_components, ex.c_components))
    D = sp.sqrt(sum(ci**2 for ci in ex.c_components) - a**2)
    b = sp.sqrt(ex.r**2 - D**2)
    definitions = {"a": (a, "a = ⟨d, c⟩"), "b": (b, "b = √(r² − D²)"), "D": (D, "D = √(‖c‖² − a²)")}
    if quantity == "exercise2.D_squared":
        del definitions["D"]
    return definitions


def names():
    """Every quantity that can be checked, in the sheet's order."""
    return [name for name in catalog.quantities() if name.partition(".")[0] in EXERCISES]
