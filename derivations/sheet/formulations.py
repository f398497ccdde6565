"""Algebraically equal formulations of the ray–sphere roots, each an expression set proved equal to exercise 2's.

A formulation is a straight-line program: named assignments (``f``, ``a``, ``half_b``, ``C``, ``discriminant``,
…) over the inputs ``o, d, c, r`` and earlier names, and three outputs: ``discriminant`` (its sign decides
hit or miss), ``t_near`` and ``t_far``. Kernels (kernels/generate.py) are generated from these expressions; the steps
here prove each one equal to ``exercise2.derivation().result("t_near"/"t_far")`` for a unit direction, and
that its roots solve the general quadratic ‖o + t d − c‖² = r² for any d ≠ 0.
"""

from dataclasses import dataclass, field
from functools import cache

import sympy as sp

from ..proof.printer import text
from ..proof.steps import Derivation, Step
from . import exercise2 as e2

o, d, c = (tuple(e2.o_components), tuple(e2.d_components), tuple(e2.c_components))
r = e2.r
INPUTS = (*o, *d, *c, r)
OUTPUTS = ("discriminant", "t_near", "t_far")

f = sp.symbols("f1:4", real=True)
a, half_b, b, C = sp.symbols("a half_b b C", real=True)
ff, rr = sp.symbols("ff rr", real=True)
perp = sp.symbols("l1:4", real=True)
discriminant, root, q, sigma = sp.symbols("discriminant root q sigma", real=True)
t_q, t_c = sp.symbols("t_q t_c", real=True)
D2, a_s = sp.symbols("D2 a_s", real=True)


def dot(u, v):
    """u · v for component tuples."""
    return sp.Add(*(ui * vi for ui, vi in zip(u, v)))


def sign_plus(x):
    """sign(x) with sign(0) = +1, so that q = −(b + sign(b)√Δ) never cancels and is 0 only when b = Δ = 0."""
    return sp.Piecewise((1, x >= 0), (-1, True))


@dataclass(frozen=True)
class Formulation:
    """A named expression set: ordered assignments, then the outputs discriminant, t_near, t_far."""

    name: str
    title: str
    reason: str
    assignments: tuple
    outputs: dict

    def expressions(self, names=OUTPUTS, fixed=None, keep=()):
        """The named outputs in the inputs (assignments substituted, last first, except the names in ``keep``);
        ``fixed`` overrides assignments, e.g. {sigma: 1} for one case of the root choice."""
        fixed = fixed or {}
        exprs = [self.outputs[n] for n in names]
        for symbol, value in reversed(self.assignments):
            if symbol not in keep:
                exprs = [e.xreplace({symbol: fixed.get(symbol, value)}) for e in exprs]
        return dict(zip(names, exprs))

    def definition(self, name):
        """One assigned name in the inputs only."""
        index = [s for s, _ in self.assignments].index(name)
        value = self.assignments[index][1]
        for symbol, earlier in reversed(self.assignments[:index]):
            value = value.xreplace({symbol: earlier})
        return value

    def program(self):
        """The assignments then the outputs, as (name, expression) pairs: the straight-line form of the formulation."""
        return list(self.assignments) + [(sp.Symbol(n), e) for n, e in self.outputs.items()]


_COMMON = (*zip(f, (oi - ci for oi, ci in zip(o, c))), (a, dot(d, d)))


def _press(disc):
    """Press et al.: q = −(b' + sign(b')√Δ), t_q = q/a and t_c = C/q, near and far chosen by the sign of b'."""
    return (
        (root, sp.sqrt(disc)),
        (sigma, sign_plus(half_b)),
        (q, -(half_b + sigma * root)),
        (t_q, q / a),
        (t_c, sp.Piecewise((C / q, sp.Ne(q, 0)), (t_q, True))),
    ), {"t_near": sp.Piecewise((t_q, sigma > 0), (t_c, True)), "t_far": sp.Piecewise((t_c, sigma > 0), (t_q, True))}


def _textbook():
    assignments = _COMMON + ((b, 2 * dot(d, f)), (C, dot(f, f) - r**2), (discriminant, b**2 - 4 * a * C))
    outputs = {"discriminant": discriminant,
               "t_near": (-b - sp.sqrt(discriminant)) / (2 * a), "t_far": (-b + sp.sqrt(discriminant)) / (2 * a)}
    return Formulation("textbook", "textbook: A = d·d, B = 2 d·(o − c), C = ‖o − c‖² − r², (−B ± √(B² − 4AC)) / 2A",
                       "the quadratic formula for A t² + B t + C = 0", assignments, outputs)


def _half_b():
    assignments = _COMMON + ((half_b, dot(d, f)), (C, dot(f, f) - r**2), (discriminant, half_b**2 - a * C))
    outputs = {"discriminant": discriminant,
               "t_near": (-half_b - sp.sqrt(discriminant)) / a, "t_far": (-half_b + sp.sqrt(discriminant)) / a}
    return Formulation("half_b", "half_b: B = 2B′, so (−B′ ± √(B′² − AC)) / A",
                       "the quadratic formula with B = 2B′: the 2s and 4s cancel", assignments, outputs)


def _seed():
    cf = tuple(ci - oi for oi, ci in zip(o, c))
    assignments = ((a, dot(d, d)), (a_s, dot(d, cf) / a), (D2, dot(cf, cf) - a_s**2 * a),
                   (discriminant, a * (r**2 - D2)))
    outputs = {"discriminant": discriminant,
               "t_near": a_s - sp.sqrt(discriminant) / a, "t_far": a_s + sp.sqrt(discriminant) / a}
    return Formulation("seed", "seed: the sheet's a ± √(r² − D²), D² = ‖c‖² − a², from origin o and for any d",
                       "the sheet's roots with c − o for c; for d ≠ 0, a_s = ⟨d, c − o⟩/‖d‖² and √((r² − D²)/‖d‖²)",
                       assignments, outputs)


def _stable():
    perpendicular = tuple(fi - (half_b / a) * di for fi, di in zip(f, d))
    assignments = _COMMON + ((half_b, dot(d, f)), (C, dot(f, f) - r**2), *zip(perp, perpendicular),
                             (discriminant, a * (r**2 - dot(perp, perp))))
    press, outputs = _press(discriminant)
    return Formulation("stable", "stable: Δ = A (r² − ‖f − (f·d / d·d) d‖²), q = −(B′ + sign(B′)√Δ), t = C/q, q/A",
                       "Ray Tracing Gems ch. 7: the perpendicular distance, then Press et al.'s root choice",
                       assignments + press, {"discriminant": discriminant, **outputs})


def _robust():
    assignments = _COMMON + ((half_b, dot(d, f)), (ff, dot(f, f)), (rr, r**2), (C, ff - rr),
                             (discriminant, half_b**2 - a * C))
    press, outputs = _press(discriminant)
    return Formulation("robust", "robust: B′² − AC and Press et al.'s choice, f, C and Δ evaluated precisely "
                       "when a bound says so",
                       "half_b's discriminant with stable's root choice; kernels evaluate it with an error bound "
                       "per lane and redo the flagged lanes exactly enough (exact f, one exact sum for C)",
                       assignments + press, {"discriminant": discriminant, **outputs})


@cache
def formulations():
    """Every formulation by name, in the order textbook, half_b, seed, stable, robust."""
    return {form.name: form for form in (_textbook(), _half_b(), _seed(), _stable(), _robust())}


METHODS = ("textbook", "half_b", "seed", "stable", "robust")


def formulation(name):
    """One formulation by name; a clear error for an unknown method."""
    if name not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {name!r}")
    return formulations()[name]


# Press et al.'s choice: case h ≥ 0 (σ = 1, including h = 0) and case h < 0 (σ = −1); q ≠ 0 in each
# (q = 0 needs h = 0 and Δ = 0, where both roots are 0 and t_c falls back to t_q).
CASES = {"sign_b_nonnegative": {sigma: 1}, "sign_b_negative": {sigma: -1}}


def case(expr):
    """expr in one case of the root choice (σ already fixed to ±1), with the q ≠ 0 branch of t_c taken."""
    return expr.replace(lambda e: isinstance(e, sp.Piecewise), _first_branch)


def _first_branch(piecewise):
    """The branch taken: a true condition (after σ is fixed), or the q ≠ 0 branch (the stated condition)."""
    for value, condition in piecewise.args:
        if condition == sp.true or isinstance(condition, sp.Ne):
            return value
    return piecewise


KEEP = (a, b, half_b, C, discriminant, a_s, D2)


def _roots(form, sign=None, keep=()):
    """(t_near, t_far) of a formulation in the case σ = ``sign`` of its root choice, over the inputs and ``keep``."""
    exprs = form.expressions(("t_near", "t_far"), None if sign is None else {sigma: sign}, keep)
    if sign is not None:
        exprs = {n: case(e) for n, e in exprs.items()}
    return sp.ImmutableMatrix([exprs["t_near"], exprs["t_far"]])


def _choices(form):
    """The sign cases a formulation needs: none for the ± formulas, two for Press et al.'s root choice."""
    if not form.outputs["t_near"].has(sp.Piecewise):
        return [(None, None)]
    return [(name, next(iter(value.values()))) for name, value in CASES.items()]


# The proofs' names as printed: capitals for the quadratic's coefficients, so that a and b keep the sheet's meaning
# (a = ⟨d, c⟩, b = √(r² − D²)); the kernels keep the code's names (a, half_b, …).
SHOWN = {"a": "A", "b": "B", "half_b": "B'", "discriminant": "Delta", "D2": "D^2"}
_PLAIN = {s: sp.Symbol(SHOWN.get(s.name, s.name)) for s in (*f, *d, r, *KEEP)}


def in_f(expr):
    """expr in f = o − c, symbols without assumptions: o = c + f is a change of variables, and an identity
    of polynomials and radicals over any field is one over the reals (no sign assumptions are used)."""
    return expr.xreplace({oi: ci + fi for oi, ci, fi in zip(o, c, f)}).xreplace(_PLAIN)


A, H, K, R = (_PLAIN[s] for s in (a, half_b, C, r))
COEFFICIENTS = {A: in_f(dot(d, d)), H: in_f(dot(d, f)), K: in_f(dot(f, f) - r**2)}
UNIT = sp.Eq(in_f(dot(d, d)), 1)

# Each formulation's own names in the coefficients a, b', c (textbook's b is 2b', seed's a is −b'/a).
CANONICAL = {
    "textbook": {b: 2 * H, discriminant: 4 * (H**2 - A * K)},
    "half_b": {discriminant: H**2 - A * K},
    "seed": {a_s: -H / A, D2: K + R**2 - H**2 / A, discriminant: H**2 - A * K},
    "stable": {discriminant: H**2 - A * K},
    "robust": {discriminant: H**2 - A * K},
}


@dataclass(frozen=True)
class BoundStep(Step):
    """A Step whose names (a, b', c, Δ, …) are bound to definitions when it is decided."""

    names: dict = field(default_factory=dict)

    def decide(self, bindings=None):
        return super().decide({**(bindings or {}), **self.names})


def _coefficient_steps(sheet):
    """The ray in the sphere is a t² + 2b' t + c; exercise 2's roots are −b' ∓ √(b'² − c) for unit d."""
    t = e2.t
    ray = sp.Add(*((oi + t * di - ci) ** 2 for oi, di, ci in zip(o, d, c))) - r**2
    return [
        BoundStep("coefficients", "the ray in the sphere is A t² + 2B′ t + C, for any direction d",
                  (in_f(ray), A * t**2 + 2 * H * t + K),
                  "A = d·d, B′ = d·(o − c) (half of B), C = ‖o − c‖² − r², in f = o − c", names=COEFFICIENTS),
        BoundStep("sheet_in_coefficients", "exercise 2's t_near, t_far are −B′ ∓ √(B′² − C)",
                  (sheet, sp.ImmutableMatrix([-H - sp.sqrt(H**2 - K), -H + sp.sqrt(H**2 - K)])),
                  "exercise 2's results with ⟨d, f⟩ = B′ and ‖f‖² − r² = C, unit d", assumptions=(UNIT,),
                  names=COEFFICIENTS),
    ]


def steps():
    """Coefficients, then per formulation: its names in a, b', c; then per sign case: exercise 2's roots for
    unit d (a = 1), and roots of a t² + 2b' t + c = 0 for any d ≠ 0."""
    ex2 = e2.derivation()
    sheet = in_f(sp.ImmutableMatrix([ex2.result("t_near"), ex2.result("t_far")]))
    sheet_roots = sp.ImmutableMatrix([-H - sp.sqrt(H**2 - K), -H + sp.sqrt(H**2 - K)])
    found = _coefficient_steps(sheet)
    for form in formulations().values():
        canonical = {_PLAIN[s]: value for s, value in CANONICAL[form.name].items()}
        names = list(canonical)
        found.append(BoundStep(
            f"{form.name}_coefficients", f"{form.name}'s {', '.join(map(text, names))} in A, B′, C",
            (sp.ImmutableMatrix(names), sp.ImmutableMatrix(list(canonical.values()))),
            f"{form.title}; in f = o − c", names={**COEFFICIENTS, **{n: in_f(form.definition(s)) for s, n in
                                                                  zip(CANONICAL[form.name], names)}}))
        known = tuple(sp.Eq(n, value) for n, value in canonical.items())
        for case_name, sign in _choices(form):
            suffix = f"_{case_name}" if case_name else ""
            where = {"sign_b_nonnegative": " (B′ ≥ 0: σ = +1, q ≠ 0)",
                     "sign_b_negative": " (B′ < 0: σ = −1)"}.get(case_name, "")
            ours = in_f(_roots(form, sign, KEEP))
            found.append(Step(
                f"{form.name}_equals_sheet{suffix}", f"{form.name} gives exercise 2's t_near, t_far{where}",
                (ours, sheet_roots), f"{form.reason}; unit d (A = 1), Δ ≥ 0, denominators nonzero",
                assumptions=known + (sp.Eq(A, 1),)))
            found.append(Step(
                f"{form.name}_solves_quadratic{suffix}",
                f"{form.name}'s roots solve A t² + 2B′ t + C = 0 for any d ≠ 0{where}",
                (sp.ImmutableMatrix([A * t**2 + 2 * H * t + K for t in ours]), sp.ImmutableMatrix([0, 0])),
                "for a direction that is not unit the roots are proved to satisfy the general quadratic "
                "(step coefficients), not rescaled via d = ‖d‖ d̂; A ≠ 0, Δ ≥ 0", assumptions=known))
    return found


NOTES = [
    "Each formulation is proved twice: equal to exercise 2's t_near, t_far when ‖d‖ = 1, and, for any "
    "direction d ≠ 0, its two roots satisfy ‖o + t d − c‖² = r² (the general quadratic). Conditions: A = d·d ≠ 0, "
    "Δ ≥ 0 (the line meets the sphere), q ≠ 0 where Press et al.'s t = c/q is used.",
    "Press et al.'s choice uses sign(B′) with sign(0) = +1: with sign(0) = 0, q = −B′ would be 0 for every ray "
    "whose B′ is 0 and C/q would divide by zero; with +1, q = 0 only when B′ = Δ = 0, and then both roots are 0.",
    "robust has the same real value as half_b with Press et al.'s choice; what makes it robust is how kernels/ "
    "evaluates it (float64 for float32 inputs, compensated sums for float64, and on the lanes an a-priori error "
    "bound flags, f = o − c exact and C = ‖f‖² − r² as one exact sum), not its algebra.",
]


@cache
def derivation():
    """The formulations as a Derivation: one pair of steps per formulation and sign case, decided like the sheet's.

    Its results are the formulations themselves (``formulations()``), which kernels/generate.py turns into code."""
    return Derivation("formulations", "Formulations of the roots, each proved equal to exercise 2's",
                      steps(), {}, {}, NOTES)
