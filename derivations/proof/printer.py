"""The sheet's printers: LaTeX and Unicode text that write signs, products, brackets and names as a teacher does.

Sums keep the order they were written in; a sum SymPy built itself starts with a positive term (√2 − 1, not
−1 + √2). A term's leading minus is pulled out through unevaluated products, so no ``+ −`` or ``(−1)·1``
appears; the sheet's term-by-term products (√2·√2, 1·1) keep a dot, and a negative factor that is not first
is bracketed. Multi-letter names are upright, ‖v‖ uses ``\\lVert \\rVert`` (MathJax mis-sizes ``\\left\\|``).

What is printed reads back, by the package's own answer parser, as the expression printed: a power of anything but
a name, a natural number, ⟨u, v⟩, ‖v‖ or a call is bracketed ((2√3)², (−2)², (2/3)²), and so is a slashed
fraction before another factor ((2/3)b); a rational coefficient goes under its product ((1 + √2)/3).
"""

import re
import unicodedata

import sympy as sp
from sympy.core.facts import InconsistentAssumptions
from sympy.printing.latex import LatexPrinter
from sympy.printing.pretty.pretty_symbology import pretty_symbol
from sympy.printing.str import StrPrinter

SUPERSCRIPTS = {2: "²", 3: "³", 4: "⁴"}
_PLAIN_NAME = re.compile(r"^[A-Za-z](_?[0-9A-Za-z]|'*)?$")


def _canonical(expr):
    """True when SymPy would build ``expr`` itself from its arguments (so their order is SymPy's, not the sheet's);
    False where it cannot: rebuilding an unevaluated product of zeros may meet facts SymPy cached inconsistently."""
    try:
        return type(expr)(*expr.args).args == expr.args
    except InconsistentAssumptions:
        return False


def split_sign(term):
    """(negative, magnitude) of one term: the leading minus, found through numbers and unevaluated products."""
    if term.is_Number and term.is_extended_negative:
        return True, -term
    if isinstance(term, (sp.Mul, sp.MatMul)) and term.args:
        negative, first = _factor_sign(term.args[0])
        if negative:
            written_one = len(term.args) > 1 and term.args[1].is_Number
            rest = ([] if first == 1 and not written_one else [first]) + list(term.args[1:])
            if len(rest) == 1:
                return True, rest[0]
            return True, type(term)(*rest, evaluate=False)
    return False, term


def _factor_sign(factor):
    """split_sign of a product's first factor; a bracketed sum of negative terms gives its minus too: −(a + b)."""
    if isinstance(factor, sp.Add):
        signs = [split_sign(term) for term in factor.args]
        if all(negative for negative, _ in signs):
            return True, sp.Add(*(magnitude for _, magnitude in signs), evaluate=False)
        return False, factor
    return split_sign(factor)


def terms_in_order(expr):
    """The terms of a sum as written; a sum SymPy ordered itself is rotated to start with a positive term."""
    terms = list(expr.args)
    if _canonical(expr) and split_sign(terms[0])[0]:
        first = next((i for i, term in enumerate(terms) if not split_sign(term)[0]), 0)
        terms = [terms[first]] + terms[:first] + terms[first + 1:]
    return terms


def _bracketed_term(negative, inner):
    """A bracketed sum after + or −, never opening with a minus: a positive term first, or the minus pulled out."""
    terms = terms_in_order(inner)
    signs = [split_sign(term) for term in terms]
    if not signs[0][0]:
        return negative, inner
    if all(minus for minus, _ in signs):
        return not negative, sp.Add(*(magnitude for _, magnitude in signs), evaluate=False)
    first = next(i for i, (minus, _) in enumerate(signs) if not minus)
    return negative, sp.Add(terms[first], *terms[:first], *terms[first + 1:], evaluate=False)


def _is_quotient(mul):
    return any(f.is_Pow and f.exp.is_negative for f in mul.args)


def _closed(base):
    """True when a power's base reads as one thing without brackets: a name, a natural number, ⟨u, v⟩, ‖v‖ or a
    function's call. Anything else (a product such as 2√3, a negative number, a fraction, a root) is bracketed."""
    if isinstance(base, (sp.Symbol, sp.MatrixSymbol)) or (base.is_Integer and base >= 0):
        return True
    return isinstance(base, sp.Function) and not base.is_Pow


def _slashed(expr):
    """True when ``expr`` prints with a slash at its top (2/3, 1/x, x/2): a factor before another is bracketed."""
    if isinstance(expr, sp.Rational):
        return not expr.is_Integer
    if expr.is_Pow:
        return expr.exp.is_negative is True
    return isinstance(expr, (sp.Mul, sp.MatMul)) and any(_slashed(f) for f in expr.args)


def _inverted(power):
    """b^n for a power b^−n, kept as written (1/(2√3)² stays over (2√3)², not 12)."""
    return power.base if power.exp == -1 else sp.Pow(power.base, -power.exp, evaluate=False)


def _is_numeric(expr):
    return not getattr(expr, "free_symbols", True) and not isinstance(expr, sp.MatrixExpr)


class _SheetPrinting:
    """What both printers share: sums and products with the sheet's signs."""

    minus = "-"
    dot = "·"

    def _bracket(self, text):
        return "(%s)" % text

    def _join_sum(self, terms):
        out = ""
        for i, term in enumerate(terms):
            negative, magnitude = split_sign(term)
            if i and isinstance(magnitude, sp.Add):
                negative, magnitude = _bracketed_term(negative, magnitude)
            body = self._print(magnitude)
            if isinstance(magnitude, (sp.Add, sp.MatAdd)):
                body = self._bracket(body)
            if i == 0:
                out = (self.minus + self._after_minus) + body if negative else body
            else:
                out += (" %s " % self.minus if negative else " + ") + body
        return out

    _after_minus = " "

    def _print_Add(self, expr, order=None):
        return self._join_sum(terms_in_order(expr))

    def _print_MatAdd(self, expr):
        return self._join_sum(terms_in_order(expr))

    slash_bracketed = False  # a fraction written with a slash is bracketed before a juxtaposed factor

    def _factor(self, factor, first, following=None):
        """One factor of a written-out product: sums, (after the first) negative factors and a slashed fraction
        that the next factor is juxtaposed to (``following`` is the separator after it: "" juxtaposes) bracketed."""
        body = self._print(factor)
        if (isinstance(factor, (sp.Add, sp.MatAdd)) or (not first and split_sign(factor)[0])
                or (self.slash_bracketed and following == "" and _slashed(factor))):
            return self._bracket(body)
        return body

    def _written_product(self, factors):
        """A product as the sheet writes it out: a dot before a number (or what prints with a leading digit) and
        between two constants, else juxtaposed; built from the right, since a factor's brackets depend on what
        follows it."""
        out = self._factor(factors[-1], len(factors) == 1)
        for i in range(len(factors) - 2, -1, -1):
            left, right = factors[i], factors[i + 1]
            dotted = right.is_Number or (_is_numeric(left) and _is_numeric(right)) or out[:1].isdigit()
            separator = self._product_separator(dotted)
            out = self._factor(left, i == 0, separator) + separator + out
        return out

    def _print_Mul(self, expr):
        negative, magnitude = split_sign(expr)
        if negative:
            body = self._print(magnitude)
            if isinstance(magnitude, (sp.Add, sp.MatAdd)):
                body = self._bracket(body)
            return self.minus + self._after_minus + body
        if not _canonical(expr) and not _is_quotient(expr):
            coefficient, *rest = expr.args
            if coefficient.is_Rational and not coefficient.is_Integer and rest and not any(f.is_Number for f in rest):
                # (1/3)(1 + √2) is (1 + √2)/3; the sheet's term-by-term 1/9 · 1/9 stays as written
                top = rest if coefficient.p == 1 else [sp.Integer(coefficient.p), *rest]
                numerator = top[0] if len(top) == 1 else sp.Mul(*top, evaluate=False)
                return self._print(sp.Mul(numerator, sp.Pow(sp.Integer(coefficient.q), -1, evaluate=False),
                                          evaluate=False))
            return self._written_product(list(expr.args))
        return self._canonical_mul(expr)

    def _print_MatMul(self, expr):
        negative, magnitude = split_sign(expr)
        if negative:
            return self.minus + self._after_minus + self._print(magnitude)
        return self._canonical_matmul(expr)


class SheetLatexPrinter(_SheetPrinting, LatexPrinter):
    """LaTeX as the sheet writes it: vectors bold, ‖v‖ as \\lVert v \\rVert, multi-letter names upright."""

    printmethod = "_sheet_latex"

    def __init__(self, settings=None):
        settings = {"order": "none", "mat_symbol_style": "bold", **(settings or {})}
        super().__init__(settings)

    def _bracket(self, text):
        return r"\left(%s\right)" % text

    def _product_separator(self, dotted):
        return r" \cdot " if dotted else " "

    def _canonical_mul(self, expr):
        if _canonical(expr):
            return LatexPrinter._print_Mul(self, expr)
        above = [f for f in expr.args if not (f.is_Pow and f.exp == -1)]
        below = [f.base for f in expr.args if f.is_Pow and f.exp == -1]
        if len(below) != 1 or any(f.is_Pow and f.exp.is_negative for f in above):
            return LatexPrinter._print_Mul(self, expr)
        top = self._print(above[0]) if len(above) == 1 else self._written_product(above) if above else "1"
        return r"\frac{%s}{%s}" % (top, self._print(below[0]))

    def _print_Pow(self, expr):
        if expr.exp.is_Rational and expr.exp.is_negative and not isinstance(expr.base, sp.MatrixExpr):
            return r"\frac{1}{%s}" % self._print(_inverted(expr))  # SymPy would hand it to _print_Mul as a product
        return LatexPrinter._print_Pow(self, expr)

    def _canonical_matmul(self, expr):
        return " ".join(self._factor(f, i == 0) for i, f in enumerate(expr.args))

    def _print_Symbol(self, expr, style="plain"):
        name = expr.name
        if _PLAIN_NAME.match(name) or name.startswith("\\") or name in _GREEK:
            return LatexPrinter._print_Symbol(self, expr, style)
        stem, _, sub = name.partition("_")
        if stem.isalpha() and len(stem) == 1 and sub:
            return r"%s_{\mathrm{%s}}" % (stem, sub.replace("_", r"\_"))
        if name.endswith("^2"):
            return LatexPrinter._print_Symbol(self, expr, style)
        return r"\mathrm{%s}" % name.replace("_", r"\_")

    def _print_Norm(self, expr, exp=None):
        body = r"\lVert %s \rVert" % self._print(expr.args[0])
        return body if exp is None else "%s^{%s}" % (body, exp)

    def _print_Inner(self, expr, exp=None):
        body = r"\langle %s, %s \rangle" % tuple(self._print(arg) for arg in expr.args)
        return body if exp is None else "%s^{%s}" % (body, exp)

    def _print_Cross(self, expr, exp=None):
        return r"%s \times %s" % tuple(self._factor(arg, True) for arg in expr.args)

    def _print_acos(self, expr, exp=None):
        body = r"\arccos\left(%s\right)" % self._print(expr.args[0])
        return body if exp is None else r"\arccos^{%s}\left(%s\right)" % (exp, self._print(expr.args[0]))

    def _print_Determinant(self, expr, exp=None):
        rows = r" \\ ".join(" & ".join(self._print(e) for e in expr.arg.row(i)) for i in range(expr.arg.rows))
        return r"\begin{vmatrix} %s \end{vmatrix}" % rows

    def _print_MatrixBase(self, expr):
        rows = r" \\ ".join(" & ".join(self._print(e) for e in expr.row(i)) for i in range(expr.rows))
        return r"\begin{bmatrix} %s \end{bmatrix}" % rows

    _print_ImmutableDenseMatrix = _print_MutableDenseMatrix = _print_ImmutableMatrix = _print_MatrixBase


_GREEK = {"alpha", "beta", "gamma", "delta", "theta", "sigma", "Delta", "lambda", "mu", "pi", "tau", "phi"}
_ACCENTS = {"hat": "\u0302", "tilde": "\u0303", "bar": "\u0304"}


class SheetTextPrinter(_SheetPrinting, StrPrinter):
    """Unicode text close to the sheet: √, ², ⟨·,·⟩, ‖·‖, subscripts c₁, products juxtaposed or with a dot."""

    printmethod = "_sheet_text"
    slash_bracketed = True
    minus = "−"
    _after_minus = ""

    def __init__(self, settings=None):
        super().__init__({"order": "none", **(settings or {})})

    def _product_separator(self, dotted):
        return "·" if dotted else ""

    def _canonical_mul(self, expr):
        numerator, denominator = [], []
        for factor in expr.as_ordered_factors():
            if factor.is_Pow and factor.exp.is_negative:
                denominator.append(_inverted(factor))
            elif factor.is_Rational and factor.q != 1:
                numerator += [sp.Integer(factor.p)] if factor.p != 1 else []
                denominator.append(sp.Integer(factor.q))
            else:
                numerator.append(factor)
        top = self._text_product(numerator) if numerator else "1"
        return top if not denominator else "%s/%s" % (top, self._denominator(denominator))

    def _denominator(self, factors):
        bottom = self._text_product(factors)
        bracketed = len(factors) > 1 or isinstance(factors[0], sp.Mul) or _slashed(factors[0])
        return self._bracket(bottom) if bracketed else bottom

    def _text_product(self, factors):
        """Factors juxtaposed where that reads unambiguously (2√3, 2x), else with a dot; built from the right, since
        a factor's brackets depend on what follows it."""
        out = self._factor(factors[-1], len(factors) == 1)
        for i in range(len(factors) - 2, -1, -1):
            left = factors[i]
            joined = left.is_Number and not out[0].isdigit() or not out[0].isdigit() and not _is_numeric(left)
            separator = "" if joined else "·"
            out = self._factor(left, i == 0, separator) + separator + out
        return out

    def _canonical_matmul(self, expr):
        scalar, *rest = expr.args
        if scalar.is_Pow and scalar.exp.is_negative and rest:
            return "%s/%s" % (self._text_product(rest), self._denominator([_inverted(scalar)]))
        return self._text_product(list(expr.args))

    def _print_Symbol(self, expr):
        name = expr.name.lstrip("\\")
        if re.fullmatch(r"[A-Za-z]_[A-Za-z]{2,}", name):
            return name
        accent = re.fullmatch(r"(hat|tilde|bar)\{(\w)\}", name)
        if accent:
            return unicodedata.normalize("NFC", accent.group(2) + _ACCENTS[accent.group(1)])
        return pretty_symbol(name).replace("'", "′")

    def _print_MatrixSymbol(self, expr):
        return self._print_Symbol(expr)

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.base, expr.exp
        if exp in (sp.S.Half, -sp.S.Half):
            inner = self._print(base)
            bare = base.is_Atom or type(base).__name__ in ("Inner", "Norm") or isinstance(base, sp.Symbol)
            root = "√" + inner if bare and not isinstance(base, sp.Rational) or base.is_Integer else "√(%s)" % inner
            return root if exp > 0 else "1/" + root
        if exp == -1:
            return "1/" + (self._print(base) if _closed(base) else self._bracket(self._print(base)))
        if exp.is_Integer and exp.is_negative:
            return "1/" + self._print(sp.Pow(base, -exp, evaluate=False))
        if exp.is_Integer:
            shown = self._print(base) if _closed(base) else self._bracket(self._print(base))
            return shown + SUPERSCRIPTS.get(int(exp), "^%s" % exp)
        return StrPrinter._print_Pow(self, expr, rational)

    def _print_Norm(self, expr):
        return "‖%s‖" % self._print(expr.args[0])

    def _print_Abs(self, expr):
        return "abs(%s)" % self._print(expr.args[0])  # as students type it, and as the answer parser reads it

    def _print_Inner(self, expr):
        return "⟨%s, %s⟩" % tuple(self._print(arg) for arg in expr.args)

    def _print_Cross(self, expr):
        return "%s × %s" % tuple(self._print(arg) for arg in expr.args)

    def _print_acos(self, expr):
        return "arccos(%s)" % self._print(expr.args[0])

    def _print_Rational(self, expr):
        return StrPrinter._print_Rational(self, expr).replace("-", "−")

    def _print_Integer(self, expr):
        return StrPrinter._print_Integer(self, expr).replace("-", "−")

    def _print_Relational(self, expr):
        return "%s %s %s" % (self._print(expr.lhs), {"==": "=", "!=": "≠"}.get(expr.rel_op, expr.rel_op),
                             self._print(expr.rhs))

    def _print_Determinant(self, expr):
        rows = "; ".join(", ".join(self._print(e) for e in expr.arg.row(i)) for i in range(expr.arg.rows))
        return "det[%s]" % rows

    def _print_MatrixBase(self, expr):
        if expr.shape[1] == 1:
            return "[%s]ᵀ" % ", ".join(self._print(e) for e in expr)
        return "[%s]" % "; ".join(", ".join(self._print(e) for e in expr.row(i)) for i in range(expr.rows))

    _print_ImmutableDenseMatrix = _print_MutableDenseMatrix = _print_ImmutableMatrix = _print_MatrixBase


def latex(expr, **settings):
    """LaTeX in the sheet's order and notation (terms as written, vectors bold, ‖v‖ with \\lVert \\rVert)."""
    return SheetLatexPrinter(settings).doprint(expr)


def text(expr):
    """One line of Unicode text in the sheet's order and notation, for terminals."""
    return SheetTextPrinter().doprint(expr)


LINE = 64


def width(expr):
    """About how many characters wide ``expr`` is when typeset: a column vector is as wide as its widest entry."""
    if isinstance(expr, sp.MatrixBase):
        return max(len(text(entry)) for entry in expr) + 4
    return len(text(expr))


def chain_latex(exprs, relation="=", where=(), line=LINE):
    """A chain e0 = e1 = … (and 'where' assumptions) in LaTeX: one line when it fits ``line`` characters,
    else aligned with one link per line (the first expression on a line of its own when it is long)."""
    parts, widths = [latex(e) for e in exprs], [width(e) for e in exprs]
    clause = r"\text{where } " + r",\ ".join(latex(a) for a in where) if where else ""
    clause_width = sum(width(a) + 2 for a in where) + 6 * bool(where)
    link = relation + " "
    if sum(widths) + 3 * (len(exprs) - 1) + clause_width <= line:
        return (" %s " % relation).join(parts) + (r" \quad " + clause if clause else "")
    if sum(widths) + 3 * (len(exprs) - 1) <= line:
        lines = ["& " + (" %s " % relation).join(parts)]
    elif widths[0] > line // 2:
        lines = ["& " + parts[0]] + ["&" + link + part for part in parts[1:]]
    else:
        lines = [parts[0] + " &" + link + parts[1]] + ["&" + link + part for part in parts[2:]]
    if clause and clause_width > line:  # one assumption per line, aligned under the first
        shown = [latex(a) for a in where]
        lines += [r"& \qquad \text{where } " + shown[0] + ","]
        lines += [r"& \qquad \phantom{\text{where }} " + a + ("," if i < len(shown) - 1 else "")
                  for i, a in enumerate(shown[1:], 1)]
    elif clause:
        lines.append(r"& \qquad " + clause)
    return r"\begin{aligned} %s \end{aligned}" % r" \\ ".join(lines)
