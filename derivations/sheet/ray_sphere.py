"""One ray and one sphere in exact numbers: exercise 2's results evaluated, its case decided, its points checked."""

from dataclasses import dataclass
from functools import cached_property

import sympy as sp

from ..proof.deciders import decide_equal, decide_positive
from ..proof.notation import latex, text
from ..proof.steps import MARK
from . import exercise2

CASES = ("secant", "tangent", "miss")


def _exact(value, argument):
    """An exact SymPy number (integers, fractions, square roots); floats are refused, they would make '= 0' a guess."""
    number = sp.sympify(value)
    if number.atoms(sp.Float) or not number.is_number or number.is_real is False:
        raise ValueError(
            f"{argument}: expected exact real numbers such as 3, Rational(4, 5) or sqrt(21)/5, got {value!r}"
        )
    return number


def _vector(values, argument):
    entries = list(values) if not isinstance(values, (str, bytes)) and hasattr(values, "__len__") else None
    if entries is None or len(entries) != 3:
        raise ValueError(f"{argument}: expected 3 exact numbers, got {values!r}")
    return sp.ImmutableMatrix([_exact(e, argument) for e in entries])


@dataclass(frozen=True)
class RaySphere:
    """The ray o + t d (‖d‖ = 1) against the sphere ‖p − c‖ = r, in exact arithmetic, through exercise 2's results."""

    direction: tuple
    center: tuple
    radius: object
    origin: tuple = (0, 0, 0)

    def __post_init__(self):
        object.__setattr__(self, "direction", _vector(self.direction, "direction"))
        object.__setattr__(self, "center", _vector(self.center, "center"))
        object.__setattr__(self, "origin", _vector(self.origin, "origin"))
        object.__setattr__(self, "radius", _exact(self.radius, "radius"))
        if not decide_positive(self.radius).verified:
            raise ValueError(f"radius: expected a positive number, got {self.radius}")
        norm_squared = sum(e**2 for e in self.direction)
        if not decide_equal(norm_squared, 1).verified:
            raise ValueError(
                f"direction: expected a unit vector (‖d‖ = 1, as the sheet assumes), "
                f"got {text(self.direction)} with ‖d‖² = {text(sp.nsimplify(norm_squared))}"
            )

    @cached_property
    def _values(self):
        symbols = {exercise2.r: self.radius}
        for names, vector in (
            (exercise2.d_components, self.direction),
            (exercise2.c_components, self.center),
            (exercise2.o_components, self.origin),
        ):
            symbols.update(zip(names, vector))
        return symbols

    def result(self, name):
        """Exercise 2's named result at these numbers, simplified, e.g. ``result("D_squared")``."""
        return sp.radsimp(sp.simplify(exercise2.derivation().result(name).subs(self._values)))

    @cached_property
    def case(self):
        """'secant' (D < r), 'tangent' (D = r) or 'miss' (D > r), decided exactly on D² − r²."""
        gap = self.result("D_squared") - self.radius**2
        if decide_equal(gap, 0).verified:
            return "tangent"
        if decide_positive(gap).verified:
            return "miss"
        if decide_positive(-gap).verified:
            return "secant"
        raise ValueError(f"could not decide the sign of D² − r² = {text(gap)}")

    @cached_property
    def roots(self):
        """The real roots t of the quadratic: two for a secant, the double root once for a tangent, none for a miss."""
        if self.case == "miss":
            return ()
        near, far = self.result("t_near"), self.result("t_far")
        return (near,) if self.case == "tangent" else (near, far)

    @cached_property
    def points(self):
        """The intersection points p = o + t d, one per root."""
        return tuple(
            sp.ImmutableMatrix([sp.radsimp(sp.simplify(e)) for e in self.origin + t * self.direction])
            for t in self.roots
        )

    @cached_property
    def on_sphere(self):
        """For each point, the exact decision that ‖p − c‖² − r² = 0 (exercise 2's sphere in vector form)."""
        form = exercise2.derivation().result("sphere_vector_form")
        return tuple(
            decide_equal(form.subs(self._values).subs(dict(zip((exercise2.x, exercise2.y, exercise2.z), p))), 0)
            for p in self.points
        )

    @property
    def relation(self):
        """How D compares with r: "<" (secant), "=" (tangent) or ">" (miss)."""
        return {"secant": "<", "tangent": "=", "miss": ">"}[self.case]

    def _repr_markdown_(self):
        relation = self.relation
        D_squared, r_squared = latex(self.result("D_squared")), latex(self.radius**2)
        lines = [f"**{self.case}**: $D^2 = {D_squared}$, $r^2 = {r_squared}$, so $D {relation} r$"]
        for n, (t, p, decision) in enumerate(zip(self.roots, self.points, self.on_sphere), 1):
            lines.append(
                f"- $t_{n} = {latex(t)}$, $\\mathbf{{p}}_{n} = \\mathbf{{o}} + t_{n} \\mathbf{{d}} = {latex(p)}$: "
                f"on the sphere {MARK[decision.verified]} *({decision.method})*"
            )
        if not self.roots:
            lines.append("- no real root: the line passes the sphere by")
        return "\n".join(lines)

    def __repr__(self):
        relation = self.relation
        lines = [f"{self.case}: D² = {text(self.result('D_squared'))}, r² = {text(self.radius**2)}, so D {relation} r"]
        for n, (t, p, decision) in enumerate(zip(self.roots, self.points, self.on_sphere), 1):
            lines.append(f"  t{n} = {text(t)}, p{n} = {text(p)}, on the sphere {MARK[decision.verified]}")
        if not self.roots:
            lines.append("  no real root: the line passes the sphere by")
        return "\n".join(lines)
