"""Exercise 1 for any x, y and integer A: norms, ⟨x, y⟩, the angle, z = x × y, ẑ and u = Aẑ; the sheet's by default."""

from functools import lru_cache

import sympy as sp

from ..proof.notation import Cross, Inner, Norm, say, text, vector
from ..proof.notation import sheet_product as times
from ..proof.notation import sheet_quotient as over
from ..proof.notation import sheet_sum as plus
from ..proof.steps import Derivation, Result, Step

sqrt2 = sp.sqrt(2)
x_value = sp.ImmutableMatrix([sqrt2, 1, 0])
y_value = sp.ImmutableMatrix([1, 1, 1])
A_value = sp.ImmutableMatrix([[1, 1, 1], [2, 2, 1], [-1, -3, -3]])

x, y, z, z_hat, u = (vector(name) for name in ("x", "y", "z", r"\hat{z}", "u"))
A = sp.MatrixSymbol("A", 3, 3)
x1, x2, x3 = sp.symbols("x_1:4", real=True)
y1, y2, y3 = sp.symbols("y_1:4", real=True)
theta = sp.Symbol("theta", real=True)

NOTES = [
    "The sheet writes the inner product as x · yᵀ (a row times a column is meant); the claims here use ⟨x, y⟩.",
    "The sheet writes 'z = x × y ∧ ‖z‖ = 1 = ẑ': x × y is not a unit vector (‖z‖ = {norm_z}); "
    "ẑ = z/‖z‖ is, and u = Aẑ is built from ẑ, as the sheet's final line does.",
]


def _exact_entry(value, argument):
    """An exact real SymPy number (integers, fractions, surds); floats, strings and symbols are refused."""
    if isinstance(value, (bool, str, bytes, float)) or not isinstance(value, (int, sp.Basic)):
        raise ValueError(f"{argument}: expected exact numbers such as 1, Rational(1, 2) or sqrt(2), got {value!r}")
    number = sp.S(value)
    if number.atoms(sp.Float) or not number.is_number or number.is_real is not True:
        raise ValueError(f"{argument}: expected exact real numbers such as 1 or sp.sqrt(2), got {value!r}")
    return number


def _vector3(values, argument):
    entries = list(values) if isinstance(values, (list, tuple, sp.MatrixBase)) else None
    if entries is None or len(entries) != 3:
        raise ValueError(f"{argument}: expected 3 exact numbers, got {values!r}")
    return sp.ImmutableMatrix([_exact_entry(e, argument) for e in entries])


def _integer_matrix(values, argument):
    rows = [list(row) for row in values.tolist()] if isinstance(values, sp.MatrixBase) else values
    if not isinstance(rows, (list, tuple)) or len(rows) != 3 or any(not isinstance(r, (list, tuple)) or len(r) != 3
                                                                    for r in rows):
        raise ValueError(f"{argument}: expected a 3×3 matrix of integers, got {values!r}")
    entries = [sp.S(e) if isinstance(e, (int, sp.Integer)) and not isinstance(e, bool) else None
               for r in rows for e in r]
    if any(e is None for e in entries):
        raise ValueError(f"{argument}: expected a 3×3 matrix of integers, got {values!r}")
    return sp.ImmutableMatrix(3, 3, entries)


def terms(value):
    """The terms of an exact number as the sheet writes them: positive before negative, rational before surd."""
    parts = sp.Add.make_args(sp.expand(value))
    return sorted(parts, key=lambda t: (t.could_extract_minus_sign(), not t.is_Rational))


def written(value):
    """An exact number as the sheet writes it, e.g. √2 − 1 (an unevaluated sum of its ordered terms)."""
    parts = terms(value)
    return plus(*parts) if len(parts) > 1 else parts[0]


def _distributed(a, b):
    """The terms of a·b, each term of a times each term of b, in the written order."""
    return [sp.expand(s * t) for s in terms(a) for t in terms(b)]


def _squared(value):
    """The terms of value², squares first then the cross terms, as the sheet expands (√2 − 1)² = 2 + 1 − 2√2."""
    parts = terms(value)
    return [sp.expand(t**2) for t in parts] + [sp.expand(2 * s * t) for i, s in enumerate(parts) for t in parts[i + 1:]]


def plain(expr, spaced=True):
    """Prose text of a number: √ and − as in print, no '*', e.g. '√(6−2√2)' (spaced: '√2 − 1')."""
    minus, plus_sign = (" − ", " + ") if spaced else ("−", "+")
    shown = text(expr).replace("*", "").replace(" - ", minus).replace(" − ", minus).replace(" + ", plus_sign)
    return "−" + shown[1:] if shown.startswith("-") else shown


def _det(*rows):
    return sp.Determinant(sp.ImmutableMatrix(rows))


def _deduplicated(chain):
    """A chain without a link that repeats its predecessor."""
    kept = [chain[0]]
    for e in chain[1:]:
        if e != kept[-1]:
            kept.append(e)
    return tuple(kept)


class _Values:
    """Every number exercise 1 computes from x, y and A, computed once."""

    def __init__(self, xv, yv, Av):
        self.x, self.y, self.A = xv, yv, Av
        self.xx = [sp.expand(e**2) for e in xv]
        self.norm_x = sp.sqrt(sp.expand(sum(self.xx)))
        self.norm_y = sp.sqrt(sp.expand(sum(e**2 for e in yv)))
        self.xy = [sp.expand(a * b) for a, b in zip(xv, yv)]
        self.inner_xy = sp.expand(sum(self.xy))
        self.cos = sp.factor_terms(self.inner_xy / (self.norm_x * self.norm_y))  # (1 + √2)/3, not 1/3 + √2/3
        self.z = sp.ImmutableMatrix([sp.expand(e) for e in xv.cross(yv)])
        self.zz = [t for e in self.z for t in _squared(e)]
        self.norm_z = sp.sqrt(sp.expand(sum(self.zz)))
        self.z_hat = self.z / self.norm_z
        self.Az = sp.ImmutableMatrix([sp.expand(e) for e in Av * self.z])
        self.u = self.Az / self.norm_z

    @property
    def cos_form(self):
        return over(written(self.inner_xy), self.norm_x * self.norm_y)


def _bindings(v):
    """The values for every vector and component symbol of exercise 1."""
    values = {x: v.x, y: v.y, A: v.A, z: v.z, z_hat: v.z_hat, u: v.u, theta: sp.acos(v.cos)}
    values.update(zip((x1, x2, x3), v.x))
    values.update(zip((y1, y2, y3), v.y))
    return values


def _norm_reason(v):
    if v.norm_x == v.norm_y:
        return say("cos∠(x, y) = ⟨x, y⟩ / (‖x‖ ‖y‖), with ‖x‖ = ‖y‖ = {}", v.norm_x)
    return say("cos∠(x, y) = ⟨x, y⟩ / (‖x‖ ‖y‖), with ‖x‖ = {}, ‖y‖ = {}", v.norm_x, v.norm_y)


def _squared_entry(value):
    """An entry of z squared as the sheet writes it: (2 − √3)², (2√3)², 2²."""
    return sp.Pow(written(value), 2, evaluate=False)


def _squares_reason(v):
    squares = [_squared_entry(e) for e in v.z]
    sums = [(_squared_entry(e), plus(*_squared(e))) for e in v.z if len(terms(e)) > 1]
    template = "{}" + (", with " + ", ".join("{} = {}" for _ in sums) if sums else "")
    return say(template, plus(*squares), *(f for pair in sums for f in pair))


def _steps(v):
    """Every step of exercise 1 in the order and form of the sheet, its intermediate forms computed from v."""
    z_written = sp.ImmutableMatrix([written(e) for e in v.z])
    z_rows = [plus(*(times(a, e) for a, e in zip(v.A.row(i), v.z))) for i in range(3)]
    z_expanded = [plus(*(t for a, e in zip(v.A.row(i), v.z) for t in _distributed(a, e))) for i in range(3)]
    (p1, p2, p3), (q1, q2, q3) = v.x, v.y
    return [
        Step("inner_xx", "⟨x, x⟩ term by term", (Inner(x, x), plus(*(times(e, e) for e in v.x)), plus(*v.xx)),
             "definition of the inner product: sum of the products of the entries"),
        Step("norm_x", "norm of x", (Norm(x), sp.sqrt(Inner(x, x)), sp.sqrt(plus(*v.xx)), v.norm_x),
             "definition of the norm ‖v‖ = √⟨v, v⟩"),
        Step("norm_y", "norm of y", (Norm(y), sp.sqrt(plus(*(times(e, e) for e in v.y))), v.norm_y),
             "definition of the norm ‖v‖ = √⟨v, v⟩"),
        Step("inner_xy", "inner product of x and y",
             _deduplicated((Inner(x, y), plus(*(times(a, b) for a, b in zip(v.x, v.y))),
                            written_sum(t for t in v.xy if t != 0), written(v.inner_xy))),
             "definition of the inner product; addition commutes"),
        Step("cos_angle", "cosine of the angle",
             (over(Inner(x, y), times(Norm(x), Norm(y))), over(written(v.inner_xy), times(v.norm_x, v.norm_y)),
              v.cos_form),
             _norm_reason(v)),
        Step("angle", "the angle itself",
             (theta, sp.acos(over(Inner(x, y), times(Norm(x), Norm(y)))), sp.acos(v.cos_form)),
             "θ = arccos of the cosine, the principal value in [0, π]"),
        Step("z1", "first entry of z by its 2×2 determinant",
             (_det((x2, y2), (x3, y3)), _det((p2, q2), (p3, q3)), written(v.z[0])),
             "cofactor expansion along the row of unit vectors"),
        Step("z2", "second entry of z", (-_det((x1, y1), (x3, y3)), -_det((p1, q1), (p3, q3)), written(v.z[1])),
             "cofactor expansion: the middle cofactor carries a minus sign"),
        Step("z3", "third entry of z", (_det((x1, y1), (x2, y2)), _det((p1, q1), (p2, q2)), written(v.z[2])),
             "cofactor expansion along the row of unit vectors"),
        Step("cross", "the cross product", (z, Cross(x, y), z_written),
             "z = x × y, entries z1, z2, z3 from the determinants"),
        Step("z_perp_x", "z is orthogonal to x", (Inner(z, x), plus(*(times(a, b) for a, b in zip(v.z, v.x))), 0),
             "x × y is orthogonal to both factors"),
        Step("z_perp_y", "z is orthogonal to y",
             (Inner(z, y), plus(*(t for a, b in zip(v.z, v.y) for t in _distributed(a, b))), 0),
             "x × y is orthogonal to both factors"),
        Step("inner_zz", "⟨z, z⟩ expanded as on the sheet", (Inner(z, z), plus(*v.zz), v.norm_z**2),
             _squares_reason(v)),
        Step("norm_z", "norm of z", (Norm(z), sp.sqrt(Inner(z, z)), sp.sqrt(plus(*v.zz)), v.norm_z),
             "definition of the norm ‖v‖ = √⟨v, v⟩"),
        Step("z_hat", "z normalised", (z_hat, z / Norm(z), sp.MatMul(1 / v.norm_z, v.z, evaluate=False)),
             "ẑ = z / ‖z‖"),
        Step("z_hat_unit", "ẑ has length one", (Norm(z_hat), 1),
             "‖z / ‖z‖‖ = ‖z‖ / ‖z‖ = 1"),
        Step("A_z", "A z row by row", (A * z, sp.ImmutableMatrix(z_rows), sp.ImmutableMatrix(z_expanded), v.Az),
             "matrix–vector product: each row of A with z"),
        Step("u", "u = A ẑ", (u, A * z_hat, sp.MatMul(1 / v.norm_z, v.Az, evaluate=False)),
             "linearity: A (z / ‖z‖) = (A z) / ‖z‖"),
    ]


def written_sum(parts):
    """A sum of the given terms in the given order (one term stands alone)."""
    parts = list(parts) or [sp.S.Zero]
    return plus(*parts) if len(parts) > 1 else parts[0]


def derivation(x=x_value, y=y_value, A=A_value):
    """Exercise 1 as a Derivation for these x, y (exact 3-vectors) and A (integer 3×3): steps, results, notes."""
    return _derivation(_vector3(x, "x"), _vector3(y, "y"), _integer_matrix(A, "A"))


@lru_cache(maxsize=4096)
def _derivation(xv, yv, Av):
    v = _Values(xv, yv, Av)
    results = {
        "norm_x": Result(v.norm_x, Norm(x)),
        "norm_y": Result(v.norm_y, Norm(y)),
        "inner_xy": Result(v.inner_xy, written(v.inner_xy)),
        "cos_angle": Result(v.cos, v.cos_form),
        "angle": Result(sp.acos(v.cos), sp.acos(v.cos_form)),
        "z": Result(v.z, sp.ImmutableMatrix([written(e) for e in v.z])),
        "norm_z": Result(v.norm_z, v.norm_z),
        "z_hat": Result(v.z_hat, sp.MatMul(1 / v.norm_z, v.z, evaluate=False)),
        "u": Result(v.u, sp.MatMul(1 / v.norm_z, v.Az, evaluate=False)),
    }
    notes = [NOTES[0], NOTES[1].format(norm_z=plain(v.norm_z, spaced=False))]
    return Derivation("exercise1", "Exercise 1: vectors x, y and the matrix A", _steps(v), results, _bindings(v), notes)
