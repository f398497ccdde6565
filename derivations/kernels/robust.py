"""robust's straight-line programs, printed from the formulation's assignments in three arithmetics.

``plain``: every value one float64 (the wider type, for float32 inputs). ``fast``: a value is a float64 or an
unnormalised pair hi + lo; products by TwoProduct, sums by a TwoSum chain whose errors are added plainly (Ogita,
Rump and Oishi's Dot2), for float64 inputs. ``precise``: every product split into exact TwoProduct terms and
the terms summed by distillation (two VecSum passes, then Sum2: Ogita–Rump–Oishi's SumK, K = 3), so f = o − c
is exact and c = ‖f‖² − r² is right even when the origin lies on the surface.

``fused`` code is for a fused Numba loop, where a division costs more than a choice: a root is one division of
the chosen operands, and in ``plain`` (both roots needed, d not declared unit) w = 1/(a·q) serves both (1/a =
q·w, 1/q = a·w; for float32 inputs in float64 nothing overflows or underflows, and the few extra roundings are
far below τ; tried in ``fast`` mode too, √Δ's correction sharing it: slower). Otherwise the code is for NumPy,
where every operation is a pass over an array: ``plain`` divides each quotient once, then chooses.

``plain`` and ``fast`` end with a per-lane verdict from an a-priori error bound (Shewchuk's idea): True when
the rounded outputs are certainly within 1 ulp of the exact ones (or the line certainly misses); lanes that
are not go on to a more precise program (kernels.py: float32's ``fast`` with τ of float32, then ``precise``). The code calls two_sum, fast_two_sum, two_prod,
math.sqrt and abs, which eft_numba.py (FMA) and eft.py (NumPy, Dekker) provide.
"""

import sympy as sp

from ..sheet import formulations as fm

U = 2.0**-53  # unit roundoff of float64, the working type
TOLERANCE = {"plain": 2.0**-25, "fast": 2.0**-56}  # relative error allowed before the final rounding


class _Printer:
    """Prints assignments one by one; a value is ("s", name), ("p", hi, lo) or ("sign", name)."""

    def __init__(self, mode, fused=False, tolerance=None):
        self.mode, self.lines, self.count, self.values = mode, [], 0, {}
        self.fused = fused
        self.tolerance = tolerance or TOLERANCE.get(mode)  # the verdict's τ (precise mode has no verdict)
        self.inverses = {}  # denominator → name of its reciprocal, when one division serves both roots
        self.conditions = {}  # a comparison's text → the name it was bound to
        self.exact = set()  # (p, e) names of TwoProducts: p + e = x·y exactly, |e| ≤ ulp(p)/2

    def name(self, stem):
        self.count += 1
        return f"{stem}_{self.count}"

    def emit(self, target, text):
        self.lines.append(f"    {target} = {text}")

    def single(self, stem, text):
        name = self.name(stem)
        self.emit(name, text)
        return ("s", name)

    def value(self, expr, stem="v"):
        """Code for expr (earlier names already bound in ``values``); returns the value it computed."""
        if expr in self.values:
            return self.values[expr]
        if expr.is_Number:
            return ("s", repr(float(expr)))
        if isinstance(expr, sp.Piecewise):
            return self._piecewise(expr, stem)
        if expr.is_Pow and expr.exp == sp.S.Half:
            return self._sqrt(self.value(expr.base), stem)
        numerator, denominator = sp.fraction(expr)
        if denominator != 1:
            return self._divide(self.value(numerator), self.value(denominator), stem)
        return self._sum(stem, [t for term in sp.Add.make_args(sp.expand(expr)) for t in self._product(term)])

    def _product(self, term):
        """A term k·x·y (k = ±1, ±2, at most two factors besides a ±1 sign) as summands [(code, big)]."""
        coefficient, factors = term.as_coeff_mul()
        flat = [f for factor in factors for f in ([factor.base] * int(factor.exp) if factor.is_Pow else [factor])]
        values = [self.value(f) for f in flat]
        signs = [v[1] for v in values if v[0] == "sign"]
        values = [v for v in values if v[0] != "sign"]
        scale = "*".join([repr(float(coefficient))] * (coefficient != 1) + signs)
        if len(values) > 2 or (abs(coefficient) not in (1, 2)):
            raise NotImplementedError(f"robust code for the term {term}")
        parts = [values[0][1:]] if len(values) == 1 else [values[0][1:], values[1][1:]]
        scaled = (lambda x: f"({scale}*{x})") if scale else (lambda x: x)
        if len(parts) == 1:
            return [(scaled(x), i == 0) for i, x in enumerate(parts[0])]
        (x, *xl), (y, *yl) = parts
        if self.mode == "plain":
            return [(scaled(f"{x}*{y}"), True)]
        out = self._two_prod(scaled(x), y)
        cross = [(scaled(x), yl[0])] if yl else []
        cross += [(scaled(xl[0]), y)] if xl else []
        if self.mode == "fast":
            if len(cross) == 2 and (x, xl) == (y, yl):  # a square: x·xl + xl·x is 2x·xl, exactly
                cross = [(scaled(f"2.0*{x}"), xl[0])]
            return out + [(f"{p}*{q}", False) for p, q in cross]
        out += [t for p, q in cross for t in self._two_prod(p, q)]
        return out + ([(scaled(f"{xl[0]}*{yl[0]}"), False)] if xl and yl else [])

    def _two_prod(self, x, y):
        p, e = self.name("p"), self.name("e")
        self.emit(f"{p}, {e}", f"two_prod({x}, {y})")
        self.exact.add((p, e))
        return [(p, True), (e, False)]

    def _two_sum(self, x, y, stem="s"):
        s, e = self.name(stem), self.name("e")
        self.emit(f"{s}, {e}", f"two_sum({x}, {y})")
        return s, e

    def _sum(self, stem, terms):
        """The summands as one value: a plain sum, Dot2's (TwoSum chain, errors added) or SumK's (K = 3)."""
        if len(terms) == 1:
            return self.single(stem, terms[0][0])
        if self.mode == "plain":
            return self.single(stem, " + ".join(t for t, _ in terms))
        if self.mode == "fast":
            big = [t for t, is_big in terms if is_big]
            small = [t for t, is_big in terms if not is_big]
            if tuple(t for t, _ in terms) in self.exact:
                return ("p", *(t for t, _ in terms))  # a TwoProduct's p + e: already a normalised pair
            s = big[0]
            for t in big[1:]:
                s, e = self._two_sum(s, t, stem if len(terms) == 2 else "s")
                small.append(e)
            if len(terms) == 2 and len(big) == 2:
                return ("p", s, e)  # x + y as TwoSum's s + e: already a normalised pair
            hi, lo = self.name(stem), self.name(f"{stem}_lo")
            self.emit(f"{hi}, {lo}", f"fast_two_sum({s}, {' + '.join(small) or '0.0'})")  # |lo| ≤ ulp(hi)/2 again
            return ("p", hi, lo)
        parts = [t for t, _ in terms]
        for _ in range(2):  # VecSum: the sum moves into the last element, exactly
            for i in range(1, len(parts)):
                parts[i], parts[i - 1] = self._two_sum(parts[i], parts[i - 1])
        hi, lo = self.name(stem), self.name(f"{stem}_lo")
        self.emit(f"{hi}, {lo}", f"fast_two_sum({parts[-1]}, {' + '.join(parts[:-1])})")
        return ("p", hi, lo)

    def _sqrt(self, x, stem):
        if self.mode == "plain":
            return self.single(stem, f"math.sqrt({x[1]})")
        hi, low = x[1], (x[2] if x[0] == "p" else "0.0")
        root = self.single(stem, f"math.sqrt({hi})")[1]
        p, e = (n for n, _ in self._two_prod(root, root))
        correction = f"(({hi} - {p}) - {e} + {low}) * (0.5 / {root})"
        if self.mode == "precise":  # Δ = 0 exactly (tangent): the root is 0, not 0·∞
            correction = f"({correction} if {hi} > 0.0 else 0.0)"
        return ("p", root, self.single(f"{stem}_lo", correction)[1])

    def _divide(self, x, y, stem):
        """x / y; pairs: the quotient t1 of the high parts, then the exact residual x − t1·y over y."""
        if self.mode == "plain":
            return self.single(stem, f"{x[1]} / {y[1]}")
        if self.mode == "fast":  # one division: t1 = x·(1/y) is within 2u, the residual corrects it
            inverse = self.single(f"{stem}_inverse", f"1.0 / {y[1]}")[1]
            t1 = self.single(stem, f"{x[1]} * {inverse}")[1]
            over = f" * {inverse}"
        else:
            t1 = self.single(stem, f"{x[1]} / {y[1]}")[1]
            over = f" / {y[1]}"
        p, e = (n for n, _ in self._two_prod(t1, y[1]))
        rest = f"(({x[1]} - {p}) - {e})" + (f" + {x[2]}" if x[0] == "p" else "") + (
            f" - {t1} * {y[2]}" if y[0] == "p" else "")
        return ("p", t1, self.single(f"{stem}_lo", f"({rest}){over}")[1])

    def _piecewise(self, expr, stem):
        (value, condition), (other, _) = expr.args[0], expr.args[-1]
        if isinstance(condition, sp.Ne) and self.mode != "precise":
            return self.value(value, stem)  # q = 0 only where the bound fails: the precise pass decides it
        test = self.condition(condition)
        (x_num, x_den), (y_num, y_den) = sp.fraction(value), sp.fraction(other)
        if (x_den != 1 or y_den != 1) and self.mode == "plain" and not self.fused:  # NumPy: each quotient once
            for quotient in (value, other):
                if quotient not in self.values:
                    self.values[quotient] = self.value(quotient)
            return self.single(stem, f"({self.values[value][1]} if {test} else {self.values[other][1]})")
        if x_den != 1 or y_den != 1:  # one division of the chosen operands, not two divisions and a choice
            numerator = self.value(sp.Piecewise((x_num, condition), (y_num, True)))
            if x_den in self.inverses and y_den in self.inverses:  # plain, fused: times the chosen reciprocal
                inverse = self.single(f"{stem}_inverse", f"({self.inverses[x_den]} if {test} else {self.inverses[y_den]})")
                return self.single(stem, f"{numerator[1]} * {inverse[1]}")
            return self._divide(numerator, self.value(sp.Piecewise((x_den, condition), (y_den, True))), stem)
        if value.is_Number and other.is_Number:
            return ("sign", self.single(stem, f"({float(value)!r} if {test} else {float(other)!r})")[1])
        x, y = self.value(value), self.value(other)
        if x[0] == y[0] == "s":
            return self.single(stem, f"({x[1]} if {test} else {y[1]})")
        xs, ys = (v[1:] if v[0] == "p" else (v[1], "0.0") for v in (x, y))
        return ("p", self.single(stem, f"({xs[0]} if {test} else {ys[0]})")[1],
                self.single(f"{stem}_lo", f"({xs[1]} if {test} else {ys[1]})")[1])

    def condition(self, condition):
        """A comparison with 0 on the high part (a pair's sign is its high part's), named once: NumPy then
        compares once, not once per choice."""
        operator = {sp.Ne: "!=", sp.GreaterThan: ">=", sp.StrictGreaterThan: ">"}[type(condition)]
        text = f"{self.high(condition.lhs)} {operator} {self.high(condition.rhs)}"
        if text not in self.conditions:
            self.conditions[text] = self.single("test", f"({text})")[1]
        return self.conditions[text]

    def high(self, expr):
        value = self.value(expr)
        return value[1]

    def rounded(self, value):
        return value[1] if value[0] != "p" else f"({value[1]} + {value[2]})"


# Per mode: relative errors of b' and c in their magnitudes S_h, S_c; of c when it was hoisted (computed precisely,
# then c = hi + lo rounded in plain); and the coefficient of E_Δ in the magnitude M of the discriminant.
ERRORS = {"plain": {"h": 8 * U, "c": 8 * U, "c_hoisted": 2 * U, "discriminant": 32 * U},
          "fast": {"h": 2.0**-95, "c": 2.0**-95, "c_hoisted": 2.0**-100, "discriminant": 2.0**-92}}


def _bound(printer, need, hoisted):
    """The verdict: True where every needed output is certainly within tolerance τ, or the line certainly misses.

    First-order bounds in S_h = Σ|d_k f_k| and S_c = ‖f‖² + r²: E_h = ε_h S_h, E_c = ε_c S_c (hoisted: ε_c|c|, plus
    2⁻¹³⁵ S_c), E_a = ε a, and E_Δ = 2|b'|E_h + a E_c + |c| E_a + ε(b'² + a|c|) ≤ ε_Δ M with M = |b'| S_h + a S_c
    (hoisted: a(|c| + 2⁻⁴⁰ S_c); otherwise M ≤ b'² + 2a S_c, and E_h ≤ ε_h‖d‖‖f‖). With E_Δ ≤ τΔ/4 the sign of Δ is certain and √Δ is off by E_Δ/√Δ ≤ τ/4 · |q|
    (|q| ≥ √Δ); with E_h ≤ τ|q|/4 and E_c ≤ τ|c|/2, q/a and c/q are within τ (the roundings add a few u ≪ τ).
    """
    h, a, C, disc = (printer.high(s) for s in (fm.half_b, fm.a, fm.C, fm.discriminant))
    f = [printer.high(s) for s in fm.f]
    errors, tol = ERRORS[printer.mode], printer.tolerance
    S_h = f"(abs({fm.d[0]}*{f[0]}) + abs({fm.d[1]}*{f[1]}) + abs({fm.d[2]}*{f[2]}))"
    if hoisted:
        M = f"(abs({h}) * {S_h} + {a} * (abs({C}) + {2.0**-40!r} * S_c))"
        c_ok = f"S_c <= {tol / 4 * 2.0**135!r} * abs({C})"  # ε_c|c| ≤ τ|c|/4 always
        h_ok = f"{S_h} <= {tol / 4 / errors['h']!r} * abs({printer.high(fm.q)})" if need != ("hit",) else ""
    else:  # S_h ≤ ‖d‖‖f‖ (Cauchy–Schwarz), so |b'| S_h ≤ (b'² + a‖f‖²)/2 and M ≤ b'² + 2a S_c: no absolute values
        ff = printer.high(fm.ff)
        S_c = printer.single("S_c", f"{ff} + {printer.high(fm.rr)}")[1]
        M = f"({h} * {h} + 2.0 * {a} * {S_c})"
        c_ok = f"{S_c} <= {tol / 2 / errors['c']!r} * abs({C})"
        if need != ("hit",):
            q = printer.high(fm.q)
            h_ok = f"{a} * {ff} <= {(tol / 4 / errors['h']) ** 2!r} * ({q} * {q})"
    if need == ("hit",):
        verdict = f"abs({disc}) > {errors['discriminant']!r} * {M}"
    else:
        certain = f"abs({disc}) >= {4 / tol * errors['discriminant']!r} * {M}"
        verdict = f"({certain}) and (({disc} < 0.0) or ({h_ok} and {c_ok}))"
    printer.emit("verdict", verdict)


def _program(printer, need, unit, given=()):
    """Assignments of robust (a = 1 when unit; names in ``given`` already bound), up to what ``need`` uses."""
    form = fm.formulation("robust")
    fixed = {fm.a: sp.S.One} if unit else {}
    last = fm.discriminant if need == ("hit",) else None
    definitions = {}
    for symbol, value in form.assignments:
        value = value.xreplace(definitions)
        if printer.mode == "precise" and symbol in (fm.ff, fm.rr):
            definitions[symbol] = value  # c = ‖f‖² − r² as one exact sum of its products, not of two rounded ones
        if symbol in (fm.t_q, fm.t_c) and printer.mode != "precise":
            definitions[symbol] = value.args[0][0] if isinstance(value, sp.Piecewise) else value
            continue  # q/a and c/q are divided where an output chooses between them (q ≠ 0 where the bound holds)
        if symbol in fixed:
            printer.values[symbol] = ("s", "1.0")
        elif symbol not in printer.values and not ((given or symbol in definitions) and symbol in (fm.ff, fm.rr)):
            printer.values[symbol] = printer.value(value.xreplace(fixed), str(symbol))
        if symbol == last:
            break
    if printer.fused and printer.mode == "plain" and not unit and {"t_near", "t_far"} <= set(need):
        # 1/a = q·w and 1/q = a·w: one division, not two
        a, q = printer.high(fm.a), printer.high(fm.q)
        w = printer.single("w", f"1.0 / ({a} * {q})")[1]
        printer.inverses = {fm.a: printer.single("inverse", f"{q} * {w}")[1], fm.q: printer.single("inverse", f"{a} * {w}")[1]}
    outputs = []
    for n in need:
        if n == "hit":
            outputs.append(f"{printer.high(fm.discriminant)} >= 0.0")
        else:
            outputs.append(printer.rounded(printer.value(form.outputs[n].xreplace(definitions).xreplace(fixed), n)))
    return outputs


def source(name, mode, need, unit, fused=False, tolerance=None):
    """def name(o1, …, r): robust's outputs for ``need`` in ``mode``, then the bound's verdict (precise: True);
    ``fused``: for a fused Numba loop, not for NumPy (see the module's docstring). ``tolerance``: the verdict's τ,
    if not the mode's own (TOLERANCE)."""
    printer = _Printer(mode, fused, tolerance)
    printer.values = {s: ("s", str(s)) for s in fm.INPUTS}
    outputs = _program(printer, need, unit)
    if mode != "precise":
        _bound(printer, need, hoisted=False)
    outputs.append("verdict" if mode != "precise" else "True")
    header = f"def {name}({', '.join(map(str, fm.INPUTS))}):"
    return "\n".join([header, *printer.lines, f"    return ({', '.join(outputs)},)"])


SPHERE_ARGS = ("f1_hi", "f1_lo", "f2_hi", "f2_lo", "f3_hi", "f3_lo", "C_hi", "C_lo", "S_c")


def sphere_source(name):
    """def name(o1, o2, o3, c1, c2, c3, r): f = o − c exact and c = ‖f‖² − r² precise, once per sphere."""
    printer = _Printer("precise")
    printer.values = {s: ("s", str(s)) for s in fm.INPUTS}
    form = dict(fm.formulation("robust").assignments)
    for symbol in fm.f:
        printer.values[symbol] = printer.value(form[symbol], str(symbol))
    printer.values[fm.C] = printer.value(form[fm.C].xreplace({fm.ff: form[fm.ff], fm.rr: form[fm.rr]}), "C")
    parts = [x for s in (*fm.f, fm.C) for x in (printer.values[s][1:] if printer.values[s][0] == "p"
                                                  else (printer.values[s][1], "0.0"))]
    parts.append(" + ".join(f"{parts[2 * k]} * {parts[2 * k]}" for k in range(3)) + f" + {fm.r} * {fm.r}")
    args = ", ".join(map(str, (*fm.o, *fm.c, fm.r)))
    return "\n".join([f"def {name}({args}):", *printer.lines, f"    return ({', '.join(parts)},)"])


def hoisted_source(name, mode, unit, need=("t_near", "t_far")):
    """def name(d1, d2, d3, *SPHERE_ARGS): the needed roots and the verdict, for a ray from a shared origin (f, c given)."""
    printer = _Printer(mode, fused=True)
    printer.values = {s: ("s", str(s)) for s in fm.d}
    pairs = zip(fm.f, (("f1_hi", "f1_lo"), ("f2_hi", "f2_lo"), ("f3_hi", "f3_lo")))
    if mode == "plain":
        printer.values.update({s: ("s", hi) for s, (hi, _) in pairs})
        printer.emit("C_sum", "C_hi + C_lo")
        printer.values[fm.C] = ("s", "C_sum")
    else:
        printer.values.update({s: ("p", hi, lo) for s, (hi, lo) in pairs})
        printer.values[fm.C] = ("p", "C_hi", "C_lo")
    outputs = _program(printer, need, unit, given=True)
    _bound(printer, need, hoisted=True)
    args = ", ".join([*map(str, fm.d), *SPHERE_ARGS])
    return "\n".join([f"def {name}({args}):", *printer.lines, f"    return ({', '.join(outputs)}, verdict)"])
