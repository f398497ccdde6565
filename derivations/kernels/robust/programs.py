"""robust's straight-line programs, printed from the formulation's assignments in three arithmetics, for a target.

Arithmetics (``mode``): ``plain``: every value one float64 (the wider type, for float32 inputs). ``fast``: a value
is a float64 or an unnormalised pair hi + lo; products by TwoProduct, sums by a TwoSum chain whose errors are added
plainly (Ogita, Rump and Oishi's Dot2), for float64 inputs. ``precise``: every product split into exact TwoProduct
terms and the terms summed by distillation (two VecSum passes, then Sum2: Ogita–Rump–Oishi's SumK, K = 3), so
f = o − c is exact and c = ‖f‖² − r² is right even when the origin lies on the surface.

Targets: ``numba`` prints scalar code for a fused Numba loop, where a division costs more than a choice: a root is
one division of the chosen operands, and in ``plain`` (both roots needed, d not declared unit) w = 1/(a·q) serves
both (1/a = q·w, 1/q = a·w). ``numpy`` prints code over whole arrays, where every operation is a pass: choices are
np.where (``pick``), conditions np.logical_and/or, x + (−1·y) is x − y, and ``plain`` divides each quotient once,
then chooses.

``plain`` and ``fast`` end with a per-lane verdict from an a-priori error bound (Shewchuk's idea): True when the
rounded outputs are certainly within 1 ulp of the exact ones (or the line certainly misses); lanes that are not go
on to a more precise program. The code calls two_sum, fast_two_sum, two_prod, math.sqrt and abs, which
eft_numba.py (FMA) and eft_numpy.py (Dekker) provide, and settled, rescale and unscale (exact_discriminant.py,
rescale.py).

robust's domain is every finite input. The float64 fast bound holds where a = ‖d‖² and S_c = ‖f‖² + r² lie in
[LOW, HIGH]; the precise program also trusts Δ's sign only beyond its error, and settles it exactly otherwise;
extreme_source's program (Numba's lane-by-lane precise pass) solves a ray rescaled by powers of two: ±inf where a
root passes the largest float, a subnormal root rounded once (rescale.unscale).
"""

import sympy as sp

from ...sheet import formulations as fm
from .exact_discriminant import FLOOR, MARGIN
from .printer import PRINTERS, Pair, Single

U = 2.0**-53  # unit roundoff of float64, the working type
TOLERANCE = {"plain": 2.0**-25, "fast": 2.0**-56}  # relative error allowed before the final rounding
# a = ‖d‖² and S_c = ‖f‖² + r² within [LOW, HIGH]: no product of a float64 program overflows, and what underflows
# is far below its error bound. Outside, the precise pass hands the lane to extreme_source's program.
LOW, HIGH = 2.0**-450, 2.0**450


# Per mode: relative errors of b' and c in their magnitudes S_h, S_c; of c when it was hoisted (computed precisely,
# then c = hi + lo rounded in plain); and the coefficient of E_Δ in the magnitude M of the discriminant.
ERRORS = {"plain": {"h": 8 * U, "c": 8 * U, "c_hoisted": 2 * U, "discriminant": 32 * U},
          "fast": {"h": 2.0**-95, "c": 2.0**-95, "c_hoisted": 2.0**-100, "discriminant": 2.0**-92}}


def _bound(printer, need, hoisted):
    """The verdict: True where every needed output is certainly within tolerance τ, or the line certainly misses.

    First-order bounds in S_h = Σ|d_k f_k| and S_c = ‖f‖² + r²: E_h = ε_h S_h, E_c = ε_c S_c (hoisted: ε_c|c|, plus
    2⁻¹³⁵ S_c), E_a = ε a, and E_Δ = 2|b'|E_h + a E_c + |c| E_a + ε(b'² + a|c|) ≤ ε_Δ M with M = |b'| S_h + a S_c
    (hoisted: a(|c| + 2⁻⁴⁰ S_c); otherwise M ≤ b'² + 2a S_c, and E_h ≤ ε_h‖d‖‖f‖). With |Δ| ≥ 4 ε_Δ M the sign
    of Δ is certain; √Δ is then off by |Δ − Δ_exact|/(√Δ + √Δ_exact) ≤ E_Δ/√Δ, which 4 ε_Δ M ≤ τ/4 · |q| √Δ keeps
    within τ/16 · |q|: a grazing ray (Δ ≪ b'², |q| ≥ |b'|) is certain long before Δ's own relative error is small
    (``plain``; ``fast`` asks E_Δ ≤ τΔ/4, so √Δ is off by at most τ/4 · √Δ ≤ τ/4 · |q|).
    With E_h ≤ τ|q|/4 and E_c ≤ τ|c|/2, q/a and c/q are within τ (the roundings add a few u ≪ τ).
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
        S_c = printer.single("S_c", f"{ff} + {printer.high(fm.rr)}").name
        M = f"({h} * {h} + 2.0 * {a} * {S_c})"
        c_ok = f"{S_c} <= {tol / 2 / errors['c']!r} * abs({C})"
        if need != ("hit",):
            q = printer.high(fm.q)
            h_ok = f"{a} * {ff} <= {(tol / 4 / errors['h']) ** 2!r} * ({q} * {q})"
    M = printer.single("M", M).name
    if need == ("hit",):
        verdict = f"abs({disc}) > {errors['discriminant']!r} * {M}"
    elif printer.mode == "plain":
        certain = f"abs({disc}) >= {4 * errors['discriminant']!r} * {M}"
        q, root = printer.high(fm.q), printer.high(fm.root)
        root_ok = f"{M} <= {tol / 16 / errors['discriminant']!r} * (abs({q}) * {root})"
        verdict = printer.all_of(certain, printer.any_of(f"{disc} < 0.0",
                                                         printer.all_of(root_ok, printer.all_of(h_ok, c_ok))))
    else:  # fast: Δ within τ/4 of itself (fails only for Δ < 2⁻³⁴ b'²), which costs its pairs fewer operations
        certain = f"abs({disc}) >= {4 / tol * errors['discriminant']!r} * {M}"
        verdict = printer.all_of(certain, printer.any_of(f"{disc} < 0.0", printer.all_of(h_ok, c_ok)))
    if printer.mode == "fast":  # float64 inputs: the bound holds only where nothing over- or underflows
        verdict = printer.all_of(_in_range(printer, a, "S_c" if hoisted else S_c), verdict)
    printer.emit("verdict", verdict)


def _in_range(printer, a, S_c):
    """The test that a and S_c lie in [LOW, HIGH] (False for NaN); a = 1.0 when d is declared unit."""
    tests = [f"{S_c} >= {LOW!r}", f"{S_c} <= {HIGH!r}"]
    tests += [f"{a} >= {LOW!r}", f"{a} <= {HIGH!r}"] if a != "1.0" else []
    text = tests[0]
    for test in tests[1:]:
        text = printer.all_of(text, test)
    return text


def _program(printer, need, unit, given=(), finish=None, at_discriminant=None):
    """Assignments of robust (a = 1 when unit; names in ``given`` already bound), up to what ``need`` uses; a
    root's value becomes output text by ``finish`` (default: hi + lo rounded); ``at_discriminant()`` is called
    once Δ is bound."""
    finish = finish or printer.rounded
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
            printer.values[symbol] = Single("1.0")
        elif symbol not in printer.values and not ((given or symbol in definitions) and symbol in (fm.ff, fm.rr)):
            printer.values[symbol] = printer.value(value.xreplace(fixed), str(symbol))
        if symbol == fm.discriminant and at_discriminant:
            at_discriminant()
        if symbol == last:
            break
    if printer.shares_reciprocal and printer.mode == "plain" and not unit and {"t_near", "t_far"} <= set(need):
        # 1/a = q·w and 1/q = a·w: one division, not two
        a, q = printer.high(fm.a), printer.high(fm.q)
        w = printer.single("w", f"1.0 / ({a} * {q})").name
        printer.inverses = {fm.a: printer.single("inverse", f"{q} * {w}").name,
                            fm.q: printer.single("inverse", f"{a} * {w}").name}
    outputs = []
    for n in need:
        if n == "hit":
            outputs.append(f"{printer.high(fm.discriminant)} >= 0.0")
        else:
            outputs.append(finish(printer.value(form.outputs[n].xreplace(definitions).xreplace(fixed), n)))
    return outputs


def printer(mode, target="numba", tolerance=None):
    """A fresh Printer for ``target`` (numba or numpy) in arithmetic ``mode``."""
    if target not in PRINTERS:
        raise ValueError(f"target: expected one of {', '.join(PRINTERS)}, got {target!r}")
    return PRINTERS[target](mode, tolerance or TOLERANCE.get(mode))


def _uncertain(printer, operator="<="):
    """The test that precise's Δ is too close to 0 for its sign to be certain (exact_discriminant.py); with
    operator ">", that it is certain."""
    h, a, C, disc = (printer.high(s) for s in (fm.half_b, fm.a, fm.C, fm.discriminant))
    return f"abs({disc}) {operator} {MARGIN!r} * ({h} * {h} + {a} * abs({C})) + {FLOOR!r}"


def _settle(printer, uncertain, scale):
    """Rebind Δ's pair to the exact Δ·2**scale where ``uncertain`` holds."""
    disc = printer.values[fm.discriminant]
    inputs = ", ".join(map(str, fm.INPUTS))
    printer.emit(f"{disc.hi}, {disc.lo}", f"settled({uncertain}, {disc.hi}, {disc.lo}, {inputs}, {scale})")


def source(name, mode, need, unit, target="numba", tolerance=None):
    """def name(o1, …, r): robust's outputs for ``need`` in ``mode``, then the verdict, printed for ``target``.

    The verdict of ``plain`` and ``fast`` is the bound's (``tolerance``: its τ, if not the mode's own); of
    ``precise``, that the ray is in range (a and S_c within [LOW, HIGH]) and, for Numba's inlined pass, that Δ's
    sign is certain; NumPy's precise program replaces an uncertain Δ by the exact one (exact_discriminant.py).
    What precise rejects, extreme_source's program answers.
    """
    printer_ = printer(mode, target, tolerance)
    printer_.values = {s: Single(str(s)) for s in fm.INPUTS}

    def at_discriminant():
        f_hi = [printer_.high(s) for s in fm.f]
        S_c = printer_.single("S_c", " + ".join(f"{x} * {x}" for x in (*f_hi, fm.r))).name
        in_range = _in_range(printer_, printer_.high(fm.a) if not unit else "1.0", S_c)
        if target == "numba":  # inlined and vectorised: the exact Δ is the next program's
            printer_.emit("verdict", printer_.all_of(in_range, _uncertain(printer_, ">")))
            return
        printer_.emit("verdict", in_range)
        _settle(printer_, printer_.single("uncertain", printer_.all_of("verdict", _uncertain(printer_))).name, "0")

    outputs = _program(printer_, need, unit, at_discriminant=at_discriminant if mode == "precise" else None)
    if mode != "precise":
        _bound(printer_, need, hoisted=False)
    lines = [f"def {name}({', '.join(map(str, fm.INPUTS))}):", *printer_.lines]
    return "\n".join([*lines, f"    return ({', '.join([*outputs, 'verdict'])},)"])


def extreme_source(name, need, unit, target="numba"):
    """def name(o1, …, r): the precise program on the ray rescaled by powers of two (rescale.py), Δ settled
    exactly where its sign is uncertain, the roots scaled back with one rounding; right for every finite input
    (for a ray in range, the same bits as precise: the scaling is exact). Verdict True."""
    printer_ = printer("precise", target)
    printer_.values = {s: Single(f"{s}_s") for s in (*fm.d, fm.r)}
    printer_.values.update({s: Pair(f"{s}_hi", f"{s}_lo") for s in fm.f})
    scaled = ", ".join([*(f"{s}_{part}" for s in fm.f for part in ("hi", "lo")), *(f"{s}_s" for s in (*fm.d, fm.r))])
    printer_.emit(f"{scaled}, shift, scale", f"rescale({', '.join(map(str, fm.INPUTS))})")
    outputs = _program(printer_, need, unit, finish=lambda value: f"unscale({', '.join(value.pair)}, shift)",
                       at_discriminant=lambda: _settle(printer_, _uncertain(printer_), "scale"))
    lines = [f"def {name}({', '.join(map(str, fm.INPUTS))}):", *printer_.lines]
    return "\n".join([*lines, f"    return ({', '.join([*outputs, 'True'])},)"])


SPHERE_ARGS = ("f1_hi", "f1_lo", "f2_hi", "f2_lo", "f3_hi", "f3_lo", "C_hi", "C_lo", "S_c")


def sphere_source(name):
    """def name(o1, o2, o3, c1, c2, c3, r): f = o − c exact and c = ‖f‖² − r² precise, once per sphere."""
    printer_ = printer("precise")
    printer_.values = {s: Single(str(s)) for s in fm.INPUTS}
    form = dict(fm.formulation("robust").assignments)
    for symbol in fm.f:
        printer_.values[symbol] = printer_.value(form[symbol], str(symbol))
    printer_.values[fm.C] = printer_.value(form[fm.C].xreplace({fm.ff: form[fm.ff], fm.rr: form[fm.rr]}), "C")
    parts = [x for s in (*fm.f, fm.C) for x in printer_.values[s].pair]
    parts.append(" + ".join(f"{parts[2 * k]} * {parts[2 * k]}" for k in range(3)) + f" + {fm.r} * {fm.r}")
    args = ", ".join(map(str, (*fm.o, *fm.c, fm.r)))
    return "\n".join([f"def {name}({args}):", *printer_.lines, f"    return ({', '.join(parts)},)"])


def hoisted_source(name, mode, unit, need=("t_near", "t_far")):
    """def name(d1, d2, d3, *SPHERE_ARGS): the needed roots and the verdict, for a ray from a shared origin (f, c
    given)."""
    printer_ = printer(mode)
    printer_.values = {s: Single(str(s)) for s in fm.d}
    pairs = zip(fm.f, (("f1_hi", "f1_lo"), ("f2_hi", "f2_lo"), ("f3_hi", "f3_lo")))
    if mode == "plain":
        printer_.values.update({s: Single(hi) for s, (hi, _) in pairs})
        printer_.emit("C_sum", "C_hi + C_lo")
        printer_.values[fm.C] = Single("C_sum")
    else:
        printer_.values.update({s: Pair(hi, lo) for s, (hi, lo) in pairs})
        printer_.values[fm.C] = Pair("C_hi", "C_lo")
    outputs = _program(printer_, need, unit, given=True)
    _bound(printer_, need, hoisted=True)
    args = ", ".join([*map(str, fm.d), *SPHERE_ARGS])
    return "\n".join([f"def {name}({args}):", *printer_.lines, f"    return ({', '.join(outputs)}, verdict)"])
