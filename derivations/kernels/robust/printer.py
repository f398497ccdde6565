"""The printer of robust's straight-line programs: value types (Single, Pair, Sign), summands, one printer per target.

A Printer turns SymPy assignments into lines of Python in one of three arithmetics (``plain``, ``fast``,
``precise``: see robust.py); its subclass for a target says how choices, conditions and sums are written:
NumbaPrinter for a fused Numba loop, NumpyPrinter for whole float64 arrays (choices by ``pick`` = np.where,
conditions by np.logical_and/or, x + (−1·y) as x − y).
"""

from dataclasses import dataclass

import sympy as sp

MODES = ("plain", "fast", "precise")


@dataclass(frozen=True)
class Single:
    """One float64, by name (or a literal)."""

    name: str

    @property
    def high(self):
        return self.name

    @property
    def parts(self):
        """The value's terms: one here, two for a Pair."""
        return (self.name,)

    @property
    def pair(self):
        """(hi, lo), lo the literal 0.0."""
        return (self.name, "0.0")


@dataclass(frozen=True)
class Pair:
    """A compensated pair: the value is hi + lo, |lo| small beside |hi| (hi's sign is the value's)."""

    hi: str
    lo: str

    @property
    def high(self):
        return self.hi

    @property
    def parts(self):
        return (self.hi, self.lo)

    @property
    def pair(self):
        return (self.hi, self.lo)


@dataclass(frozen=True)
class Sign:
    """±1.0 chosen by a condition: an exact factor, printed into the coefficient of a product."""

    name: str

    @property
    def high(self):
        return self.name


@dataclass(frozen=True)
class Term:
    """A summand: coefficient × factors (names), and whether it is a leading part (big) or an error term."""

    factors: tuple
    big: bool
    coefficient: float = 1.0

    @property
    def text(self):
        """The product as code: the bare name, or (coefficient*factor*…)."""
        if self.coefficient == 1 and len(self.factors) == 1:
            return self.factors[0]
        scale = [repr(self.coefficient)] if self.coefficient != 1 else []
        return "(" + "*".join(scale + list(self.factors)) + ")"

    @property
    def negated(self):
        """The product without a coefficient of −1 (None for any other coefficient)."""
        return "*".join(self.factors) if self.coefficient == -1 else None


class Printer:
    """Prints robust's assignments one by one in one arithmetic (``mode``); a target subclass says how choices,
    conditions and sums are written. Values are Single, Pair or Sign."""

    shares_reciprocal = False  # plain, both roots: one division w = 1/(a·q) serves 1/a and 1/q
    divides_before_choosing = False  # plain: each quotient divided once, then chosen (not the chosen operands)

    def __init__(self, mode, tolerance=None):
        if mode not in MODES:
            raise ValueError(f"mode: expected one of {', '.join(MODES)}, got {mode!r}")
        self.mode, self.lines, self.count, self.values = mode, [], 0, {}
        self.tolerance = tolerance  # the verdict's τ (precise mode has no verdict)
        self.inverses = {}  # denominator → name of its reciprocal, when one division serves both roots
        self.conditions = {}  # a comparison's text → the name it was bound to
        self.exact = set()  # (p, e) names of TwoProducts: p + e = x·y exactly, |e| ≤ ulp(p)/2

    # What a target writes differently.
    def choice(self, test, x, y):
        """x where test holds, else y."""
        raise NotImplementedError

    def all_of(self, x, y):
        raise NotImplementedError

    def any_of(self, x, y):
        raise NotImplementedError

    def sum_text(self, terms):
        """The plain sum of Terms as code."""
        raise NotImplementedError

    # Shared by every target.
    def name(self, stem):
        self.count += 1
        return f"{stem}_{self.count}"

    def emit(self, target, text):
        self.lines.append(f"    {target} = {text}")

    def single(self, stem, text):
        name = self.name(stem)
        self.emit(name, text)
        return Single(name)

    def value(self, expr, stem="v"):
        """Code for expr (earlier names already bound in ``values``); returns the value it computed."""
        if expr in self.values:
            return self.values[expr]
        if expr.is_Number:
            return Single(repr(float(expr)))
        if isinstance(expr, sp.Piecewise):
            return self._piecewise(expr, stem)
        if expr.is_Pow and expr.exp == sp.S.Half:
            return self._sqrt(self.value(expr.base), stem)
        numerator, denominator = sp.fraction(expr)
        if denominator != 1:
            return self._divide(self.value(numerator), self.value(denominator), stem)
        return self._sum(stem, [t for term in sp.Add.make_args(sp.expand(expr)) for t in self._product(term)])

    def _product(self, term):
        """A term k·x·y (k = ±1, ±2, at most two factors besides ±1 signs) as Terms."""
        coefficient, factors = term.as_coeff_mul()
        flat = [f for factor in factors for f in ([factor.base] * int(factor.exp) if factor.is_Pow else [factor])]
        values = [self.value(f) for f in flat]
        signs = tuple(v.name for v in values if isinstance(v, Sign))
        values = [v for v in values if not isinstance(v, Sign)]
        if len(values) > 2 or (abs(coefficient) not in (1, 2)):
            raise NotImplementedError(f"robust code for the term {term}")
        k = float(coefficient)

        def scaled(*names, big=False):
            return Term(signs + names, big, k)

        if len(values) == 1:
            return [scaled(x, big=i == 0) for i, x in enumerate(values[0].parts)]
        (x, *xl), (y, *yl) = values[0].parts, values[1].parts
        if self.mode == "plain":
            return [scaled(x, y, big=True)]
        out = self._two_prod(scaled(x).text, y)
        cross = [((x,), yl[0])] if yl else []
        cross += [((xl[0],), y)] if xl else []
        if self.mode == "fast":
            if len(cross) == 2 and (x, xl) == (y, yl):  # a square: x·xl + xl·x is 2x·xl, exactly
                cross = [(("2.0", x), xl[0])]
            return out + [scaled(*p, q) for p, q in cross]
        out += [t for p, q in cross for t in self._two_prod(scaled(*p).text, q)]
        return out + ([scaled(xl[0], yl[0])] if xl and yl else [])

    def _two_prod(self, x, y):
        p, e = self.name("p"), self.name("e")
        self.emit(f"{p}, {e}", f"two_prod({x}, {y})")
        self.exact.add((p, e))
        return [Term((p,), True), Term((e,), False)]

    def _two_sum(self, x, y, stem="s"):
        s, e = self.name(stem), self.name("e")
        self.emit(f"{s}, {e}", f"two_sum({x}, {y})")
        return s, e

    def _sum(self, stem, terms):
        """The Terms as one value: a plain sum, Dot2's (TwoSum chain, errors added) or SumK's (K = 3)."""
        if len(terms) == 1:
            return self.single(stem, terms[0].text)
        if self.mode == "plain":
            return self.single(stem, self.sum_text(terms))
        if self.mode == "fast":
            if tuple(t.text for t in terms) in self.exact:
                return Pair(*(t.text for t in terms))  # a TwoProduct's p + e: already a normalised pair
            big = [t.text for t in terms if t.big]
            small = [t for t in terms if not t.big]
            s = big[0]
            for t in big[1:]:
                s, e = self._two_sum(s, t, stem if len(terms) == 2 else "s")
                small.append(Term((e,), False))
            if len(terms) == 2 and len(big) == 2:
                return Pair(s, e)  # x + y as TwoSum's s + e: already a normalised pair
            hi, lo = self.name(stem), self.name(f"{stem}_lo")
            rest = self.sum_text(small) if small else "0.0"
            self.emit(f"{hi}, {lo}", f"fast_two_sum({s}, {rest})")  # |lo| ≤ ulp(hi)/2 again
            return Pair(hi, lo)
        parts = [t.text for t in terms]
        for _ in range(2):  # VecSum: the sum moves into the last element, exactly
            for i in range(1, len(parts)):
                parts[i], parts[i - 1] = self._two_sum(parts[i], parts[i - 1])
        hi, lo = self.name(stem), self.name(f"{stem}_lo")
        self.emit(f"{hi}, {lo}", f"fast_two_sum({parts[-1]}, {' + '.join(parts[:-1])})")
        return Pair(hi, lo)

    def _sqrt(self, x, stem):
        if self.mode == "plain":
            return self.single(stem, f"math.sqrt({x.high})")
        hi, low = x.pair
        root = self.single(stem, f"math.sqrt({hi})").name
        p, e = (t.text for t in self._two_prod(root, root))
        correction = f"(({hi} - {p}) - {e} + {low}) * (0.5 / {root})"
        if self.mode == "precise":  # Δ = 0 exactly (tangent): the root is 0, not 0·∞
            correction = self.choice(f"{hi} > 0.0", correction, "0.0")
        return Pair(root, self.single(f"{stem}_lo", correction).name)

    def _divide(self, x, y, stem):
        """x / y; pairs: the quotient t1 of the high parts, then the exact residual x − t1·y over y."""
        if self.mode == "plain":
            return self.single(stem, f"{x.high} / {y.high}")
        if self.mode == "fast":  # one division: t1 = x·(1/y) is within 2u, the residual corrects it
            inverse = self.single(f"{stem}_inverse", f"1.0 / {y.high}").name
            t1 = self.single(stem, f"{x.high} * {inverse}").name
            over = f" * {inverse}"
        else:
            t1 = self.single(stem, f"{x.high} / {y.high}").name
            over = f" / {y.high}"
        p, e = (t.text for t in self._two_prod(t1, y.high))
        rest = f"(({x.high} - {p}) - {e})" + (f" + {x.lo}" if isinstance(x, Pair) else "") + (
            f" - {t1} * {y.lo}" if isinstance(y, Pair) else "")
        return Pair(t1, self.single(f"{stem}_lo", f"({rest}){over}").name)

    def _piecewise(self, expr, stem):
        (value, condition), (other, _) = expr.args[0], expr.args[-1]
        if isinstance(condition, sp.Ne) and self.mode != "precise":
            return self.value(value, stem)  # q = 0 only where the bound fails: the precise pass decides it
        test = self.condition(condition)
        (x_num, x_den), (y_num, y_den) = sp.fraction(value), sp.fraction(other)
        quotients = x_den != 1 or y_den != 1
        if quotients and self.mode == "plain" and self.divides_before_choosing:
            for quotient in (value, other):
                if quotient not in self.values:
                    self.values[quotient] = self.value(quotient)
            return self.single(stem, self.choice(test, self.values[value].high, self.values[other].high))
        if quotients:  # one division of the chosen operands, not two divisions and a choice
            numerator = self.value(sp.Piecewise((x_num, condition), (y_num, True)))
            if x_den in self.inverses and y_den in self.inverses:  # times the chosen reciprocal
                chosen = self.choice(test, self.inverses[x_den], self.inverses[y_den])
                inverse = self.single(f"{stem}_inverse", chosen)
                return self.single(stem, f"{numerator.high} * {inverse.name}")
            return self._divide(numerator, self.value(sp.Piecewise((x_den, condition), (y_den, True))), stem)
        if value.is_Number and other.is_Number:
            return Sign(self.single(stem, self.choice(test, repr(float(value)), repr(float(other)))).name)
        x, y = self.value(value), self.value(other)
        if isinstance(x, Single) and isinstance(y, Single):
            return self.single(stem, self.choice(test, x.name, y.name))
        (x_hi, x_lo), (y_hi, y_lo) = x.pair, y.pair
        return Pair(self.single(stem, self.choice(test, x_hi, y_hi)).name,
                    self.single(f"{stem}_lo", self.choice(test, x_lo, y_lo)).name)

    def condition(self, condition):
        """A comparison with 0 on the high part (a pair's sign is its high part's), named once: NumPy then
        compares once, not once per choice."""
        operator = {sp.Ne: "!=", sp.GreaterThan: ">=", sp.StrictGreaterThan: ">"}[type(condition)]
        text = f"{self.high(condition.lhs)} {operator} {self.high(condition.rhs)}"
        if text not in self.conditions:
            self.conditions[text] = self.single("test", f"({text})").name
        return self.conditions[text]

    def high(self, expr):
        return self.value(expr).high

    def rounded(self, value):
        return f"({value.hi} + {value.lo})" if isinstance(value, Pair) else value.high


class NumbaPrinter(Printer):
    """Scalar code for a fused Numba loop."""

    shares_reciprocal = True

    def choice(self, test, x, y):
        return f"({x} if {test} else {y})"

    def all_of(self, x, y):
        return f"({x}) and ({y})"

    def any_of(self, x, y):
        return f"({x}) or ({y})"

    def sum_text(self, terms):
        return " + ".join(t.text for t in terms)


class NumpyPrinter(Printer):
    """Code over float64 arrays (``pick`` is np.where); TwoProduct by Veltkamp's split, each operand split once."""

    divides_before_choosing = True

    def __init__(self, mode, tolerance=None):
        super().__init__(mode, tolerance)
        self.splits = {}  # operand text -> the names of its split (hi, lo)

    def _split(self, x):
        if x not in self.splits:
            hi, lo = self.name("h"), self.name("l")
            self.emit(f"{hi}, {lo}", f"split({x})")
            self.splits[x] = hi, lo
        return self.splits[x]

    def _two_prod(self, x, y):
        p, e = self.name("p"), self.name("e")
        (xh, xl), (yh, yl) = self._split(x), self._split(y)
        if x == y:
            self.emit(f"{p}, {e}", f"two_square({x}, {xh}, {xl})")
        else:
            self.emit(f"{p}, {e}", f"two_prod_split({x}, {xh}, {xl}, {y}, {yh}, {yl})")
        self.exact.add((p, e))
        return [Term((p,), True), Term((e,), False)]

    def choice(self, test, x, y):
        return f"pick({test}, {x}, {y})"

    def all_of(self, x, y):
        return f"np.logical_and({x}, {y})"

    def any_of(self, x, y):
        return f"np.logical_or({x}, {y})"

    def sum_text(self, terms):
        """Left to right; a term −1·y is subtracted (one array pass fewer, the same value exactly)."""
        text, first = terms[0].text, terms[0]
        for i, term in enumerate(terms[1:]):
            if term.negated is not None:
                text = f"{text} - {term.negated}"
            elif i == 0 and first.negated is not None:
                text = f"{term.text} - {first.negated}"
            else:
                text = f"{text} + {term.text}"
        return text


PRINTERS = {"numba": NumbaPrinter, "numpy": NumpyPrinter}
