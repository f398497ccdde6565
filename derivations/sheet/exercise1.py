"""Exercise 1: norms, inner product and angle of x and y, the cross product z = x × y, ẑ and u = Aẑ."""

from functools import cache

import sympy as sp

from ..proof.notation import Cross, Inner, Norm, vector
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

z_value = sp.ImmutableMatrix([1, -sqrt2, sqrt2 - 1])
norm_z_value = sp.sqrt(6 - 2 * sqrt2)
z_hat_value = z_value / norm_z_value
u_value = sp.ImmutableMatrix([0, 1 - sqrt2, 2]) / norm_z_value
cos_value = (1 + sqrt2) / 3

NOTES = [
    "The sheet writes the inner product as x · yᵀ (a row times a column is meant); the claims here use ⟨x, y⟩.",
    "The sheet writes 'z = x × y ∧ ‖z‖ = 1 = ẑ': x × y is not a unit vector (‖z‖ = √(6−2√2)); "
    "ẑ = z/‖z‖ is, and u = Aẑ is built from ẑ, as the sheet's final line does.",
]


def _bindings():
    """The sheet's values for every vector and component symbol of exercise 1."""
    values = {x: x_value, y: y_value, A: A_value, z: z_value, z_hat: z_hat_value, u: u_value,
              theta: sp.acos(cos_value)}
    values.update(zip((x1, x2, x3), x_value))
    values.update(zip((y1, y2, y3), y_value))
    return values


def _det(*rows):
    return sp.Determinant(sp.ImmutableMatrix(rows))


def _steps():
    """Every step of exercise 1 in the order and form of the sheet."""
    s3 = sp.sqrt(3)
    z_rows = [
        plus(times(1, 1), times(1, -sqrt2), times(1, sqrt2 - 1)),
        plus(times(2, 1), times(2, -sqrt2), times(1, sqrt2 - 1)),
        plus(times(-1, 1), times(-3, -sqrt2), times(-3, sqrt2 - 1)),
    ]
    z_expanded = [plus(1, -sqrt2, sqrt2, -1), plus(2, -2 * sqrt2, sqrt2, -1), plus(-1, 3 * sqrt2, -3 * sqrt2, 3)]
    Az_value = sp.ImmutableMatrix([0, 1 - sqrt2, 2])
    return [
        Step("inner_xx", "⟨x, x⟩ term by term", (Inner(x, x), plus(times(sqrt2, sqrt2), times(1, 1), times(0, 0)), plus(2, 1, 0)),
             "definition of the inner product: sum of the products of the entries"),
        Step("norm_x", "norm of x", (Norm(x), sp.sqrt(Inner(x, x)), sp.sqrt(plus(2, 1, 0)), s3),
             "definition of the norm ‖v‖ = √⟨v, v⟩"),
        Step("norm_y", "norm of y", (Norm(y), sp.sqrt(plus(times(1, 1), times(1, 1), times(1, 1))), s3),
             "definition of the norm ‖v‖ = √⟨v, v⟩"),
        Step("inner_xy", "inner product of x and y", (Inner(x, y), plus(times(sqrt2, 1), times(1, 1), times(0, 1)), plus(sqrt2, 1), plus(1, sqrt2)),
             "definition of the inner product; addition commutes"),
        Step("cos_angle", "cosine of the angle", (over(Inner(x, y), times(Norm(x), Norm(y))), over(plus(1, sqrt2), times(s3, s3)), over(plus(1, sqrt2), 3)),
             "cos∠(x, y) = ⟨x, y⟩ / (‖x‖ ‖y‖), with ‖x‖ = ‖y‖ = √3"),
        Step("angle", "the angle itself", (theta, sp.acos(over(Inner(x, y), times(Norm(x), Norm(y)))), sp.acos(over(plus(1, sqrt2), 3))),
             "θ = arccos of the cosine, the principal value in [0, π]"),
        Step("z1", "first entry of z by its 2×2 determinant", (_det((x2, y2), (x3, y3)), _det((1, 1), (0, 1)), 1),
             "cofactor expansion along the row of unit vectors"),
        Step("z2", "second entry of z", (-_det((x1, y1), (x3, y3)), -_det((sqrt2, 1), (0, 1)), -sqrt2),
             "cofactor expansion: the middle cofactor carries a minus sign"),
        Step("z3", "third entry of z", (_det((x1, y1), (x2, y2)), _det((sqrt2, 1), (1, 1)), plus(sqrt2, -1)),
             "cofactor expansion along the row of unit vectors"),
        Step("cross", "the cross product", (z, Cross(x, y), sp.ImmutableMatrix([1, -sqrt2, plus(sqrt2, -1)])),
             "z = x × y, entries z1, z2, z3 from the determinants"),
        Step("z_perp_x", "z is orthogonal to x", (Inner(z, x), plus(times(1, sqrt2), times(-sqrt2, 1), times(sqrt2 - 1, 0)), 0),
             "x × y is orthogonal to both factors"),
        Step("z_perp_y", "z is orthogonal to y", (Inner(z, y), plus(1, -sqrt2, sqrt2, -1), 0),
             "x × y is orthogonal to both factors"),
        Step("inner_zz", "⟨z, z⟩ expanded as on the sheet", (Inner(z, z), plus(1, 2, 2, 1, -2 * sqrt2), 6 - 2 * sqrt2),
             "1² + (−√2)² + (√2 − 1)², with (√2 − 1)² = 2 + 1 − 2√2"),
        Step("norm_z", "norm of z", (Norm(z), sp.sqrt(Inner(z, z)), sp.sqrt(plus(1, 2, 2, 1, -2 * sqrt2)), norm_z_value),
             "definition of the norm ‖v‖ = √⟨v, v⟩"),
        Step("z_hat", "z normalised", (z_hat, z / Norm(z), sp.MatMul(1 / norm_z_value, z_value, evaluate=False)),
             "ẑ = z / ‖z‖"),
        Step("z_hat_unit", "ẑ has length one", (Norm(z_hat), 1),
             "‖z / ‖z‖‖ = ‖z‖ / ‖z‖ = 1"),
        Step("A_z", "A z row by row", (A * z, sp.ImmutableMatrix(z_rows), sp.ImmutableMatrix(z_expanded), Az_value),
             "matrix–vector product: each row of A with z"),
        Step("u", "u = A ẑ", (u, A * z_hat, sp.MatMul(1 / norm_z_value, Az_value, evaluate=False)),
             "linearity: A (z / ‖z‖) = (A z) / ‖z‖"),
    ]


@cache
def derivation():
    """Exercise 1 as a Derivation: steps, results by name, notes."""
    results = {
        "norm_x": Result(sp.sqrt(3), Norm(x)),
        "norm_y": Result(sp.sqrt(3), Norm(y)),
        "inner_xy": Result(1 + sqrt2, plus(1, sqrt2)),
        "cos_angle": Result(cos_value, over(plus(1, sqrt2), 3)),
        "angle": Result(sp.acos(cos_value), sp.acos(over(plus(1, sqrt2), 3))),
        "z": Result(z_value, sp.ImmutableMatrix([1, -sqrt2, plus(sqrt2, -1)])),
        "norm_z": Result(norm_z_value, norm_z_value),
        "z_hat": Result(z_hat_value, sp.MatMul(1 / norm_z_value, z_value, evaluate=False)),
        "u": Result(u_value, sp.MatMul(1 / norm_z_value, sp.ImmutableMatrix([0, 1 - sqrt2, 2]), evaluate=False)),
    }
    return Derivation("exercise1", "Exercise 1: vectors x, y and the matrix A", _steps(), results, _bindings(), NOTES)
