"""Exercise 2: the ray γ(t) = o + t d meets the sphere ‖p − c‖² = r²; the sheet's case is o = 0."""

from functools import cache

import sympy as sp

from ..proof.deciders import explicit
from ..proof.notation import Inner, Norm, components, vector
from ..proof.notation import sheet_quotient as over
from ..proof.notation import sheet_sum as plus
from ..proof.steps import Derivation, Result, Step

t = sp.Symbol("t", real=True)
r = sp.Symbol("r", positive=True)
x, y, z = sp.symbols("x y z", real=True)
d1, d2, d3 = d_components = components("d")
c1, c2, c3 = c_components = components("c")
o1, o2, o3 = o_components = components("o")
p_components = sp.Matrix([x, y, z])

d, c, o, p, v = (vector(name) for name in ("d", "c", "o", "p", "v"))
a, b = sp.symbols("a b", real=True)
D = sp.Symbol("D", nonnegative=True)
delta = sp.Symbol(r"\delta", positive=True)
t1, t2 = sp.symbols("t_1 t_2", real=True)

SHEET_ORIGIN = {o1: 0, o2: 0, o3: 0}
UNIT_D = sp.Eq(Norm(d) ** 2, 1)
D_DEFINED = sp.Eq(D**2, Norm(c) ** 2 - a**2)
AT_SHEET_ORIGIN = tuple(sp.Eq(oi, 0) for oi in o_components)

NOTES = [
    "The sheet's ray is γ(t) = t·d, which starts at 0, yet its intersection points are written o + t·d. "
    "The derivation carries a general origin o (steps general_*) and shows the sheet's formulas as the case o = 0.",
    "Inner products are written v · wᵀ on the sheet (a column times a row is a 3×3 matrix); ⟨v, w⟩ is meant.",
    "‖d‖ = 1 is assumed from 'Since d is unit vector' on; without it the quadratic is "
    "‖d‖²t² − 2⟨d, c⟩t + ‖c‖² − r² and the roots are divided by ‖d‖².",
    "D, the distance from c to the ray's line, is real because D² = ‖c − a d‖² (step D_is_distance). "
    "The cases D < r, D = r, D > r are about the line: a root t < 0 lies behind the origin, so a ray "
    "(t ≥ 0) can miss a sphere that its line cuts.",
    "'1 unique solutions' in the tangent case is a double root t = a.",
    "Task labels repeat: exercise 2's tasks start at 2 (the proof of the vector form is 'Task 2') and "
    "'Task 4' has no check mark; the step ids here do not depend on them.",
]


def _bindings():
    """Vectors to components, and the sheet's 'let' definitions a = ⟨d, c⟩, b = √(r² − D²)."""
    return {
        d: sp.ImmutableMatrix(d_components),
        c: sp.ImmutableMatrix(c_components),
        o: sp.ImmutableMatrix(o_components),
        p: sp.ImmutableMatrix(p_components),
        v: sp.ImmutableMatrix(components("v")),
        a: Inner(d, c),
        b: sp.sqrt(r**2 - D**2),
    }


def implicit_sphere(px, py, pz):
    """F(x, y, z) = (x − c₁)² + (y − c₂)² + (z − c₃)² − r², the sheet's implicit sphere."""
    return plus((px - c1) ** 2, (py - c2) ** 2, (pz - c3) ** 2, -(r**2))


def negated(term):
    """−(term) with its bracket kept, e.g. −(a − b)."""
    return sp.Mul(-1, term, evaluate=False)


def quadratic_in(s):
    """The sheet's quadratic t² − 2at + ‖c‖² − r² at t = s."""
    return plus(s**2, -2 * a * s, Norm(c) ** 2, -(r**2))


def _sheet_steps():
    """The sheet's own steps, o = 0, in its order."""
    F = implicit_sphere(x, y, z)
    p_minus_c = sp.ImmutableMatrix([x - c1, y - c2, z - c3])
    half_root = sp.Pow(sp.Mul(4, plus(a**2, -Norm(c) ** 2, r**2), evaluate=False), sp.S.Half, evaluate=False)
    roots_formula = sp.ImmutableMatrix([
        (2 * a + sp.sqrt(4 * a**2 - 4 * Norm(c) ** 2 + 4 * r**2)) / 2,
        (2 * a - sp.sqrt(4 * a**2 - 4 * Norm(c) ** 2 + 4 * r**2)) / 2,
    ])
    return [
        Step("implicit_as_product", "F as a product of p − c with itself", (F, plus((p_minus_c.T * p_minus_c)[0], -(r**2))),
             "a sum of squares is a row times a column"),
        Step("inner_form", "F as an inner product", (plus((p_minus_c.T * p_minus_c)[0], -(r**2)), plus(Inner(plus(p, -c), plus(p, -c)), -(r**2))),
             "p = [x y z]ᵀ, so p − c = [x − c₁, y − c₂, z − c₃]ᵀ"),
        Step("norm_squared", "‖v‖² = ⟨v, v⟩", (Norm(v) ** 2, sp.Pow(sp.sqrt(Inner(v, v)), 2, evaluate=False), Inner(v, v)),
             "‖v‖ = √⟨v, v⟩ and (√s)² = s for s ≥ 0"),
        Step("vector_form", "the sphere in vector form", (plus(Inner(plus(p, -c), plus(p, -c)), -(r**2)), Norm(plus(p, -c)) ** 2 - r**2),
             "‖p − c‖² = ⟨p − c, p − c⟩ (previous step with v = p − c)"),
        Step("ray_substituted", "the ray γ(t) = t d substituted", (implicit_sphere(t * d1, t * d2, t * d3), Norm(plus(t * d, -c)) ** 2 - r**2),
             "F(γ(t)) with p = γ(t) = t d"),
        Step("expand", "‖t d − c‖² expanded by bilinearity",
             (Norm(plus(t * d, -c)) ** 2 - r**2, Inner(plus(t * d, -c), plus(t * d, -c)) - r**2,
              plus(t**2 * Inner(d, d), -2 * t * Inner(d, c), Inner(c, c), -(r**2)),
              plus(t**2 * Norm(d) ** 2, -2 * t * Inner(d, c), Norm(c) ** 2, -(r**2))),
             "⟨td − c, td − c⟩ = t²⟨d, d⟩ − 2t⟨d, c⟩ + ⟨c, c⟩ (bilinear and symmetric)"),
        Step("unit_direction", "a unit direction drops ‖d‖²",
             (plus(t**2 * Norm(d) ** 2, -2 * t * Inner(d, c), Norm(c) ** 2, -(r**2)),
              plus(t**2, -2 * Inner(d, c) * t, Norm(c) ** 2, -(r**2))),
             "unit direction: ‖d‖² = ⟨d, d⟩ = 1", assumptions=(UNIT_D,)),
        Step("let_a", "let a = ⟨d, c⟩", (plus(t**2, -2 * Inner(d, c) * t, Norm(c) ** 2, -(r**2)), quadratic_in(t)),
             "a = ⟨d, c⟩ = ⟨c, d⟩"),
        Step("roots_solve", "the quadratic formula gives roots", (sp.ImmutableMatrix([quadratic_in(e) for e in roots_formula]), sp.ImmutableMatrix([0, 0])),
             "t₁,₂ = (2a ± √(4a² − 4‖c‖² + 4r²)) / 2 satisfy t² − 2at + ‖c‖² − r² = 0"),
        Step("roots_simplify", "the roots simplified",
             (roots_formula,
              sp.ImmutableMatrix([over(plus(2 * a, half_root), 2), over(plus(2 * a, -half_root), 2)]),
              sp.ImmutableMatrix([a + sp.sqrt(a**2 - Norm(c) ** 2 + r**2), a - sp.sqrt(a**2 - Norm(c) ** 2 + r**2)]),
              sp.ImmutableMatrix([a + sp.sqrt(plus(r**2, a**2, -Norm(c) ** 2)), a - sp.sqrt(plus(r**2, a**2, -Norm(c) ** 2))])),
             "√(4s) = 2√s, then divide by 2"),
        Step("let_b", "let b = √(r² − D²), D² = ‖c‖² − a²",
             (b, sp.sqrt(r**2 - D**2), sp.sqrt(plus(r**2, a**2, -Norm(c) ** 2))),
             "D² = ‖c‖² − a²", assumptions=(D_DEFINED,)),
        Step("roots_a_b", "t₁,₂ = a ± b", (sp.ImmutableMatrix([t1, t2]), sp.ImmutableMatrix([a + b, a - b])),
             "the previous two steps", assumptions=(sp.Eq(t1, a + sp.sqrt(r**2 + a**2 - Norm(c) ** 2)),
                                                   sp.Eq(t2, a - sp.sqrt(r**2 + a**2 - Norm(c) ** 2)), D_DEFINED)),
        Step("discriminant", "the discriminant is 4(r² − D²)", ((2 * a) ** 2 - 4 * (Norm(c) ** 2 - r**2), 4 * (r**2 - D**2)),
             "(2a)² − 4(‖c‖² − r²) with D² = ‖c‖² − a²", assumptions=(D_DEFINED,)),
        Step("D_is_distance", "D is the distance from c to the line", (D**2, Norm(plus(c, -a * d)) ** 2),
             "‖c − a d‖² = ‖c‖² − 2a⟨c, d⟩ + a²‖d‖² = ‖c‖² − a² for unit d; so D is real and D ≥ 0",
             assumptions=(UNIT_D, D_DEFINED)),
        Step("complete_square", "completing the square", (quadratic_in(t), plus((t - a) ** 2, negated(plus(r**2, -D**2)))),
             "t² − 2at + a² = (t − a)²", assumptions=(D_DEFINED,)),
        Step("secant", "D < r: b > 0, two roots a ± b", (b, 0),
             "write r = D + δ with δ > 0: r² − D² = 2Dδ + δ² > 0", assumptions=(sp.Eq(r, D + delta),), relation=">"),
        Step("secant_distinct", "the two roots are 2b apart", (plus(plus(a, b), negated(plus(a, -b))), 2 * b),
             "t₁ − t₂ = 2b ≠ 0 when b > 0"),
        Step("tangent", "D = r: b = 0 and one double root t = a", (sp.ImmutableMatrix([b, quadratic_in(t)]), sp.ImmutableMatrix([0, (t - a) ** 2])),
             "r² − D² = 0, so t² − 2at + ‖c‖² − r² = (t − a)²", assumptions=(sp.Eq(D, r), D_DEFINED)),
        Step("miss", "D > r: (t − a)² + D² − r² > 0 for every t, no roots", (plus((t - a) ** 2, D**2, -r**2), 0),
             "write D = r + δ with δ > 0: D² − r² = 2rδ + δ² > 0", assumptions=(sp.Eq(D, r + delta),), relation=">"),
        Step("points_on_sphere", "the points t₁,₂ d lie on the sphere",
             (sp.ImmutableMatrix([Norm(plus((a + b) * d, -c)) ** 2 - r**2, Norm(plus((a - b) * d, -c)) ** 2 - r**2]), sp.ImmutableMatrix([0, 0])),
             "‖(a ± b)d − c‖² − r² = 0 for unit d", assumptions=(D_DEFINED, UNIT_D)),
    ]


def _general_steps():
    """The same derivation for a ray o + t d from any origin o; o = 0 gives back the sheet."""
    f = plus(o, -c)
    beta = Inner(d, f)
    root = sp.sqrt(beta**2 - Norm(f) ** 2 + r**2)
    near, far = -beta - root, -beta + root
    quadratic = plus(t**2, 2 * beta * t, Norm(f) ** 2, -(r**2))
    return [
        Step("general_ray_substituted", "the ray γ(t) = o + t d substituted",
             (implicit_sphere(o1 + t * d1, o2 + t * d2, o3 + t * d3), Norm(plus(o, t * d, -c)) ** 2 - r**2),
             "F(γ(t)) with p = o + t d"),
        Step("general_expand", "expanded, unit d",
             (Norm(plus(o, t * d, -c)) ** 2 - r**2, plus(t**2 * Norm(d) ** 2, 2 * t * beta, Norm(f) ** 2, -(r**2)), quadratic),
             "⟨td + f, td + f⟩ with f = o − c, and ‖d‖ = 1", assumptions=(UNIT_D,)),
        Step("general_roots", "the roots −⟨d, f⟩ ± √(⟨d, f⟩² − ‖f‖² + r²) solve it",
             (sp.ImmutableMatrix([quadratic.subs(t, near), quadratic.subs(t, far)]), sp.ImmutableMatrix([0, 0])),
             "the quadratic formula with half the linear coefficient"),
        Step("general_points_on_sphere", "the points o + t₁,₂ d lie on the sphere",
             (sp.ImmutableMatrix([Norm(plus(o, near * d, -c)) ** 2 - r**2, Norm(plus(o, far * d, -c)) ** 2 - r**2]), sp.ImmutableMatrix([0, 0])),
             "the sheet's p = o + t d, for unit d", assumptions=(UNIT_D,)),
        Step("general_at_sheet_origin", "o = 0 gives the sheet's quadratic and roots a ∓ b",
             (sp.ImmutableMatrix([quadratic, near, far]), sp.ImmutableMatrix([quadratic_in(t), a - b, a + b])),
             "f = −c, so ⟨d, f⟩ = −a and ‖f‖² = ‖c‖²", assumptions=AT_SHEET_ORIGIN + (D_DEFINED,)),
    ]


def _results():
    """The named results, in components; those that involve the ray keep the general origin o."""
    f = plus(o, -c)
    beta = Inner(d, f)
    discriminant = sp.Mul(4, plus(beta**2, -Norm(f) ** 2, r**2), evaluate=False)
    root = sp.sqrt(plus(beta**2, -Norm(f) ** 2, r**2))
    forms = {
        "sphere_vector_form": Norm(plus(p, -c)) ** 2 - r**2,
        "ray_substituted": Norm(plus(o, t * d, -c)) ** 2 - r**2,
        "quadratic": plus(t**2, 2 * beta * t, Norm(f) ** 2, -(r**2)),
        "discriminant": discriminant,
        "D_squared": plus(Norm(f) ** 2, -beta**2),
        "t_near": plus(-beta, -root),
        "t_far": plus(-beta, root),
    }
    bindings = _bindings()
    polynomial = {"sphere_vector_form", "ray_substituted", "quadratic", "discriminant", "D_squared"}
    values = {name: explicit(form, bindings) for name, form in forms.items()}
    values.update({name: sp.expand(values[name]) for name in polynomial})
    return {name: Result(values[name], forms[name]) for name in forms}


@cache
def derivation():
    """Exercise 2 as a Derivation: the sheet's steps (o = 0), the general origin, results, notes."""
    return Derivation("exercise2", "Exercise 2: the ray and the sphere", _sheet_steps() + _general_steps(),
                      _results(), _bindings(), NOTES)
