"""Exercise 2 at given numbers o, d, c, r: the steps with those numbers, the named results evaluated, and the case."""

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from ..proof.notation import sheet_product as times
from ..proof.notation import sheet_sum as plus
from ..proof.notation import text
from ..proof.steps import Derivation, Result, Step
from . import exercise2 as ex
from .ray_sphere import RaySphere

POLYNOMIALS = ("sphere_vector_form", "ray_substituted", "quadratic", "discriminant", "D_squared")
ROOTS = ("t_near", "t_far")

RELATION = {"secant": ("r² > D²: two roots", ">"), "tangent": ("r² = D²: one double root", "="),
            "miss": ("D² > r²: no real root", ">")}


@dataclass
class NumericRay(Derivation):
    """Exercise 2 at numbers: a Derivation that also knows its case, 'secant', 'tangent' or 'miss'."""

    case: str = ""


def _bindings(ray):
    """Exercise 2's symbols bound to the ray's and sphere's numbers."""
    values = {ex.r: ray.radius}
    for names, numbers in ((ex.d_components, ray.direction), (ex.c_components, ray.center),
                           (ex.o_components, ray.origin)):
        values.update(zip(names, numbers))
    return values


def descending(polynomial):
    """A polynomial in t or x, y, z written highest degree first, e.g. t² − 92t/7 + 29."""
    variables = [ex.t, ex.x, ex.y, ex.z]
    parts = sp.Add.make_args(polynomial)
    ordered = sorted(parts, key=lambda term: -sp.Poly(term, *variables).total_degree())
    return plus(*ordered) if len(ordered) > 1 else polynomial


def _square_sum(entries):
    return plus(*(times(e, e) for e in entries))


def _steps(ray, values, case):
    """The numeric steps: ‖d‖ = 1, f = o − c, the quadratic, D², the case, the roots and that they solve it."""
    t = ex.t
    d, o, c, r = ray.direction, ray.origin, ray.center, ray.radius
    f_value = o - c
    beta = sp.expand(sum(di * fi for di, fi in zip(d, f_value)))
    f_squared = sp.expand(sum(fi**2 for fi in f_value))
    quadratic = values["quadratic"]
    title, relation = RELATION[case]
    pair = (values["D_squared"], r**2) if case == "miss" else (r**2, values["D_squared"])
    steps = [
        Step("unit_direction", "d is a unit vector", (_square_sum(d), plus(*(e**2 for e in d)), 1),
             "‖d‖² is the sum of the squares of d's entries; the sheet needs it to be 1"),
        Step("f", "f = o − c", (sp.ImmutableMatrix([plus(oi, -ci) for oi, ci in zip(o, c)]), f_value),
             "the origin relative to the centre, entry by entry"),
        Step("quadratic", "‖o + t d − c‖² − r² as a quadratic in t",
             (plus(*((fi + t * di) ** 2 for fi, di in zip(f_value, d)), -(r**2)),
              plus(t**2, times(2 * beta, t), f_squared, -(r**2)), descending(quadratic)),
             "‖t d + f‖² = t²‖d‖² + 2t⟨d, f⟩ + ‖f‖² with ‖d‖ = 1"),
        Step("D_squared", "D² = ‖f‖² − ⟨d, f⟩²", (plus(f_squared, -(beta**2)), values["D_squared"]),
             "the squared distance from c to the ray's line"),
        Step("case", f"the case: {title}", pair, f"{case}: compare D² with r²", relation=relation),
    ]
    if case != "miss":
        root = sp.sqrt(plus(beta**2, -f_squared, r**2))
        steps += [
            Step("roots", "the near and far roots −⟨d, f⟩ ∓ √(⟨d, f⟩² − ‖f‖² + r²)",
                 (sp.ImmutableMatrix([plus(-beta, -root), plus(-beta, root)]),
                  sp.ImmutableMatrix([values["t_near"], values["t_far"]])),
                 "the quadratic formula with half the linear coefficient"),
            Step("roots_solve", "both roots solve the quadratic",
                 (sp.ImmutableMatrix([quadratic.subs(t, values[name]) for name in ROOTS]), sp.ImmutableMatrix([0, 0])),
                 "substitute each root into the quadratic"),
        ]
    return steps


def derivation(origin, direction, center, radius):
    """Exercise 2 at exact numbers (‖direction‖ = 1, radius > 0); ValueError names a bad argument."""
    ray = RaySphere(direction, center, radius, origin)
    return _derivation(ray)


@lru_cache(maxsize=4096)
def _derivation(ray):
    case = ray.case
    bindings = _bindings(ray)
    values = {name: sp.expand(ex.derivation().result(name).xreplace(bindings)) for name in POLYNOMIALS}
    if case != "miss":
        values.update({name: ray.result(name) for name in ROOTS})
    results = {name: Result(value, descending(value)) for name, value in values.items()}
    title = f"Exercise 2 with these numbers: the ray meets the sphere ({case})"
    numbers = ", ".join(f"{name} = {text(value)}" for name, value in
                        (("o", ray.origin), ("d", ray.direction), ("c", ray.center), ("r", ray.radius)))
    notes = [f"{numbers}: the case is {case}" + ("; there is no real root." if case == "miss" else ".")]
    return NumericRay("exercise2_numbers", title, _steps(ray, values, case), results, {}, notes, case)
