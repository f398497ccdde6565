"""The problem each exercise poses, in the sheet's words, its givens printed from the derivation's own values.

A statement is a list of paragraphs in a shared subset of Markdown and LaTeX: plain ASCII text with inline math
between single dollars (one ``$…$`` per formula), so the Markdown and the LaTeX handout print the same words.
"""

import sympy as sp

from ..proof.printer import latex

TITLE = "Assignment 1: vectors, the cross product and the ray-sphere intersection"
SUBTITLE = "Worked solutions, every step decided exactly"


def _given(derivation, name):
    """The value bound to the vector (or matrix) called ``name`` in a derivation, printed in LaTeX."""
    for symbol, value in derivation.bindings.items():
        if isinstance(symbol, sp.MatrixSymbol) and symbol.name == name:
            return latex(value)
    raise ValueError(f"derivation {derivation.name} binds no vector {name!r}")


def _exercise1(derivation):
    givens = r"$\mathbf{x} = %s,\quad \mathbf{y} = %s,\quad \mathbf{A} = %s$" % (
        _given(derivation, "x"), _given(derivation, "y"), _given(derivation, "A"))
    return [
        "Given the vectors and the matrix",
        givens,
        r"**Task 1.** Compute $\lVert \mathbf{x} \rVert$, $\lVert \mathbf{y} \rVert$, "
        r"$\langle \mathbf{x}, \mathbf{y} \rangle$ and the angle between $\mathbf{x}$ and $\mathbf{y}$.",
        r"**Task 2.** Compute $\mathbf{z} = \mathbf{x} \times \mathbf{y}$, show that $\mathbf{z} \perp \mathbf{x}$ "
        r"and $\mathbf{z} \perp \mathbf{y}$, and normalise it: "
        r"$\hat{\mathbf{z}} = \mathbf{z} / \lVert \mathbf{z} \rVert$.",
        r"**Task 3.** Compute $\mathbf{u} = \mathbf{A} \hat{\mathbf{z}}$.",
    ]


def _exercise2(derivation):
    return [
        "Derive the intersection directly from the ray equation and the implicit definition of the sphere: "
        r"the ray $\gamma(t) = t \mathbf{d}$ with direction $\mathbf{d}$ (from a general origin "
        r"$\gamma(t) = \mathbf{o} + t \mathbf{d}$ below), the sphere "
        r"$F(x, y, z) = (x - c_{1})^{2} + (y - c_{2})^{2} + (z - c_{3})^{2} - r^{2} = 0$ "
        r"with centre $\mathbf{c}$ and radius $r$.",
        r"**Task 2.** Show that the sphere is $\lVert \mathbf{p} - \mathbf{c} \rVert^{2} - r^{2} = 0$.",
        r"**Task 3.** Show that to find the intersections of the ray with the sphere you need $t$ such that "
        r"$\lVert t \mathbf{d} - \mathbf{c} \rVert^{2} - r^{2} = 0$.",
        r"**Task 4.** Use the properties of the dot product to transform this equation into "
        r"$t^{2} - 2 \langle \mathbf{d}, \mathbf{c} \rangle t + \lVert \mathbf{c} \rVert^{2} - r^{2} = 0$.",
        "**Task 5.** Solve it for $t$, write formulas for the intersection points and verify the results.",
    ]


def _formulations(derivation):
    return [
        "Not on the sheet: the roots are computed by kernels in several algebraically equal forms. "
        "Prove each form equal to exercise 2's roots for a unit direction, and a solution of the general "
        r"quadratic $A t^{2} + 2 B' t + C = 0$ (with $A = \mathbf{d} \cdot \mathbf{d}$, "
        r"$B' = \mathbf{d} \cdot (\mathbf{o} - \mathbf{c})$, "
        r"$C = \lVert \mathbf{o} - \mathbf{c} \rVert^{2} - r^{2}$) for any direction.",
    ]


STATEMENTS = {"exercise1": _exercise1, "exercise2": _exercise2, "formulations": _formulations}


def statement(derivation):
    """The paragraphs that pose ``derivation``'s problem (empty for a derivation the sheet does not pose)."""
    make = STATEMENTS.get(derivation.name)
    return make(derivation) if make else []
