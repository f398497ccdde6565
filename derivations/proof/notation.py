"""The sheet's notation as SymPy objects: bold vectors, ⟨u, v⟩ and ‖v‖ that print like the sheet and expand on doit()."""

import sympy as sp


def vector(name):
    """A 3-vector symbol, printed bold as on the sheet, e.g. ``vector("d")``."""
    return sp.MatrixSymbol(name, 3, 1)


def components(prefix):
    """The real component symbols ``prefix1, prefix2, prefix3`` as a column Matrix."""
    return sp.Matrix(sp.symbols(f"{prefix}1:4", real=True))


def _explicit(value):
    """The entries of a vector expression once every vector name in it is bound to components."""
    if isinstance(value, sp.MatrixExpr) and not value.atoms(sp.MatrixSymbol):
        return value.as_explicit()
    return value


class Inner(sp.Function):
    """⟨u, v⟩, the inner product; stays unevaluated until doit() turns it into a sum of products."""

    nargs = 2
    is_commutative = True

    def doit(self, **hints):
        u, v = (_explicit(arg.doit(**hints)) for arg in self.args)
        if isinstance(u, sp.MatrixBase) and isinstance(v, sp.MatrixBase):
            if u.shape != v.shape:
                raise ValueError(f"Inner: shapes {u.shape} and {v.shape} differ")
            return sum((ui * vi for ui, vi in zip(u, v)), sp.S.Zero)
        return self.func(u, v)

    def _latex(self, printer, exp=None):
        u, v = (printer._print(arg) for arg in self.args)
        body = r"\left\langle %s, %s \right\rangle" % (u, v)
        return body if exp is None else "%s^{%s}" % (body, exp)

    def _sympystr(self, printer):
        return "⟨%s, %s⟩" % tuple(printer._print(arg) for arg in self.args)


class Norm(sp.Function):
    """‖v‖ = √⟨v, v⟩, the Euclidean norm, printed with double bars."""

    nargs = 1
    is_commutative = True
    is_nonnegative = True

    def doit(self, **hints):
        v = self.args[0].doit(**hints)
        inner = Inner(v, v).doit(**hints)
        return sp.sqrt(inner) if not isinstance(inner, Inner) else self.func(v)

    def _latex(self, printer, exp=None):
        body = r"\left\| %s \right\|" % printer._print(self.args[0])
        return body if exp is None else "%s^{%s}" % (body, exp)

    def _sympystr(self, printer):
        return "‖%s‖" % printer._print(self.args[0])


def latex(expr, **settings):
    """LaTeX in the sheet's order (terms as written, not SymPy's canonical order), vectors bold."""
    settings.setdefault("order", "none")
    settings.setdefault("mat_symbol_style", "bold")
    if isinstance(expr, sp.MatrixBase) and expr.shape[1] == 1 and expr.shape[0] > 1:
        entries = r" \\ ".join(sp.latex(e, **settings) for e in expr)
        return r"\begin{bmatrix} %s \end{bmatrix}" % entries
    return sp.latex(expr, **settings)


class Cross(sp.Function):
    """u × v, the cross product of two 3-vectors, unevaluated until doit()."""

    nargs = 2

    def doit(self, **hints):
        u, v = (_explicit(arg.doit(**hints)) for arg in self.args)
        if isinstance(u, sp.MatrixBase) and isinstance(v, sp.MatrixBase):
            return sp.ImmutableMatrix(u.cross(v))
        return self.func(u, v)

    def _latex(self, printer):
        return r"%s \times %s" % tuple(printer._print(arg) for arg in self.args)

    def _sympystr(self, printer):
        return "%s × %s" % tuple(printer._print(arg) for arg in self.args)


def sheet_sum(*terms):
    """A sum kept exactly as the sheet writes it (order and all), e.g. 2 + 1 + 0 or p − c."""
    if any(isinstance(term, sp.MatrixExpr) for term in terms):
        return sp.MatAdd(*terms, evaluate=False)
    return sp.Add(*terms, evaluate=False)


def sheet_quotient(numerator, denominator):
    """A fraction kept as the sheet writes it, e.g. (1 + √2) / 3 rather than 1/3 + √2/3."""
    return sp.Mul(numerator, sp.Pow(denominator, -1, evaluate=False), evaluate=False)


def sheet_product(*factors):
    """A product kept as the sheet writes it, e.g. √2 · √2."""
    return sp.Mul(*factors, evaluate=False)


SUPERSCRIPTS = {2: "²", 3: "³", 4: "⁴"}


class _TextPrinter(sp.printing.str.StrPrinter):
    """Plain text close to the sheet: √ for square roots, ⟨·,·⟩, ‖·‖, det|…|, column vectors as [a, b, c]ᵀ."""

    def _print_Pow(self, expr, rational=False):
        if expr.exp in (sp.S.Half, -sp.S.Half):
            base = self._print(expr.base)
            root = "√" + base if expr.base.is_Atom else "√(%s)" % base
            return root if expr.exp > 0 else "1/" + root
        if expr.exp in SUPERSCRIPTS:
            return self.parenthesize(expr.base, sp.printing.precedence.PRECEDENCE["Pow"]) + SUPERSCRIPTS[expr.exp]
        return super()._print_Pow(expr, rational)

    def _print_Mul(self, expr):
        denominators = [f.base for f in expr.args if f.is_Pow and f.exp == -1]
        if len(denominators) != 1:
            return super()._print_Mul(expr)
        numerator = sp.Mul(*(f for f in expr.args if not (f.is_Pow and f.exp == -1)), evaluate=False)
        below = denominators[0]
        below = self._print(below) if below.is_Atom or isinstance(below, sp.Function) else "(%s)" % self._print(below)
        return "%s/%s" % (self.parenthesize(numerator, sp.printing.precedence.PRECEDENCE["Mul"]), below)

    def _print_Determinant(self, expr):
        rows = "; ".join(", ".join(self._print(e) for e in expr.arg.row(i)) for i in range(expr.arg.rows))
        return "det[%s]" % rows

    def _print_MatrixBase(self, expr):
        if expr.shape[1] == 1:
            return "[%s]ᵀ" % ", ".join(self._print(e) for e in expr)
        return "[%s]" % "; ".join(", ".join(self._print(e) for e in expr.row(i)) for i in range(expr.rows))

    _print_ImmutableDenseMatrix = _print_MutableDenseMatrix = _print_MatrixBase


def text(expr):
    """One line of plain text in the sheet's order, for terminals."""
    return _TextPrinter({"order": "none"}).doprint(expr)
