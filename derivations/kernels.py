"""Kernels generated from the formulations: specialise by what is needed, cse, then NumPy or Numba code.

``kernel(method, backend, dtype, need, unit)`` returns a compiled callable for (o, d, c, r) arrays of shape
(N, 3), (N, 3), (N, 3), (N,) (any strides) that returns the needed outputs. Specialisations: ``need`` picks
outputs among hit (the sign of the discriminant: no square root), t_near and t_far (closest hit: no far root);
``unit=True`` declares ‖d‖ = 1 (a = d·d becomes 1). Numba kernels are one fused loop around straight-line
scalar code printed from the cse'd expressions; the source is written to an on-disk cache and compiled with
Numba's cache, once per specialisation and process. ``robust`` evaluates its expressions in float64 (the
wider type for float32 inputs) with a per-lane error bound; lanes that fail it are recomputed in
double-double arithmetic (eft.py), generated from the same expressions.
"""

import ast
import hashlib
import importlib.util
import os
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from . import formulations as fm

NEEDS = ("hit", "t_near", "t_far")
BACKENDS = ("numpy", "numba")
ARGS = fm.INPUTS
CACHE = Path(os.environ.get("DERIVATIONS_CACHE", Path.home() / ".cache" / "derivations"))


def _need(need):
    """The needed outputs as a tuple in NEEDS order; a clear error for anything else."""
    need = (need,) if isinstance(need, str) else tuple(need)
    unknown = [n for n in need if n not in NEEDS]
    if unknown or not need:
        raise ValueError(f"need: expected a non-empty subset of {', '.join(NEEDS)}, got {need!r}")
    return tuple(n for n in NEEDS if n in need)


def specialised(method, need=NEEDS, unit=False):
    """The formulation's outputs for ``need``, in the inputs: hit is discriminant ≥ 0; unit d makes a = 1."""
    form = fm.formulation(method)
    fixed = {fm.a: sp.S.One} if unit else None
    names = ["discriminant" if n == "hit" else n for n in _need(need)]
    exprs = form.expressions(tuple(names), fixed)
    return {n: (sp.Ge(exprs["discriminant"], 0) if n == "hit" else exprs[n]) for n in _need(need)}


def count_ops(method, need=NEEDS, unit=False):
    """Operations of the specialised kernel after common-subexpression elimination (what the code computes)."""
    exprs = specialised(method, need, unit)
    replacements, reduced = sp.cse(list(exprs.values()))
    return int(sum(sp.count_ops(e) for _, e in replacements) + sum(sp.count_ops(e) for e in reduced))


class _Printer(PythonCodePrinter):
    """Python for Numba: x² as x*x, √ as math.sqrt, numbers as T(…) so float32 code stays float32."""

    def _print_Pow(self, expr, rational=False):
        base = self.parenthesize(expr.base, 100)
        if expr.exp == 2:
            return f"({base}*{base})"
        if expr.exp == sp.S.Half:
            return f"math.sqrt({self._print(expr.base)})"
        if expr.exp == -1:
            return f"(T(1.0)/{base})"
        if expr.exp == -sp.S.Half:
            return f"(T(1.0)/math.sqrt({self._print(expr.base)}))"
        return super()._print_Pow(expr, rational)

    def _print_Integer(self, expr):
        return f"T({float(expr)!r})"

    _print_Float = _print_Integer

    def _print_Rational(self, expr):
        return f"(T({float(expr.p)!r})/T({float(expr.q)!r}))"

    def _print_BooleanTrue(self, expr):
        return "True"


def _scalar_source(name, exprs, args=ARGS):
    """def name(args): straight-line cse'd assignments, then a tuple of the outputs."""
    printer = _Printer({"fully_qualified_modules": False, "standard": "python3"})
    replacements, reduced = sp.cse(list(exprs))
    lines = [f"def {name}({', '.join(map(str, args))}):"]
    lines += [f"    {symbol} = {printer.doprint(value)}" for symbol, value in replacements]
    lines.append(f"    return ({', '.join(printer.doprint(e) for e in reduced)},)")
    return "\n".join(lines)


class _DDPrinter:
    """An expression as double-double operations (eft.py): every value a (hi, lo) pair of float64."""

    def __init__(self, variables=()):
        self.variables = set(variables)

    def __call__(self, expr):
        if expr.is_Symbol:
            return str(expr) if expr in self.variables else f"dd({expr})"
        if expr.is_Number:
            return f"dd({float(expr)!r})"
        if isinstance(expr, sp.Piecewise):
            (value, condition), *rest = expr.args
            other = self(sp.Piecewise(*rest)) if rest and rest[0][1] != sp.true else self(rest[0][0])
            return f"({self(value)} if {self._condition(condition)} else {other})"
        if expr.is_Add:
            terms = list(expr.args)
            code = self(terms[0])
            for term in terms[1:]:
                code = f"dd_add({code}, {self(term)})"
            return code
        if expr.is_Mul:
            coefficient, factors = expr.as_coeff_mul()
            code = self(factors[0]) if len(factors) else "dd(1.0)"
            for factor in factors[1:]:
                code = f"dd_mul({code}, {self(factor)})"
            if coefficient == -1:
                return f"dd_neg({code})"
            return code if coefficient == 1 else f"dd_mul({self(coefficient)}, {code})"
        if expr.is_Pow:
            if expr.exp == 2:
                return f"dd_sq({self(expr.base)})"
            if expr.exp == sp.S.Half:
                return f"dd_sqrt({self(expr.base)})"
            if expr.exp == -1:
                return f"dd_div(dd(1.0), {self(expr.base)})"
            if expr.exp.is_Integer and expr.exp > 2:
                return f"dd_mul({self(expr.base)}, {self(expr.base ** (expr.exp - 1))})"
        raise NotImplementedError(f"double-double code for {expr}")

    def _condition(self, condition):
        if isinstance(condition, sp.Ne):
            return f"({self(condition.lhs)}[0] != {self(condition.rhs)}[0])"
        if isinstance(condition, sp.Ge):
            return f"({self(condition.lhs)}[0] >= {self(condition.rhs)}[0])"
        if isinstance(condition, sp.StrictGreaterThan):
            return f"({self(condition.lhs)}[0] > {self(condition.rhs)}[0])"
        raise NotImplementedError(f"double-double condition {condition}")


def _precise_source(name, need, unit):
    """robust's program in double-double arithmetic: straight-line, one rounding per output at the end."""
    form = fm.formulation("robust")
    fixed = {fm.a: sp.S.One} if unit else {}
    printer = _DDPrinter(s for s, _ in form.assignments)
    lines = [f"def {name}({', '.join(map(str, ARGS))}):"]
    assignments = list(form.assignments)
    if need == ("hit",):  # the sign of the discriminant: nothing after it, no square root
        assignments = assignments[:[s for s, _ in assignments].index(fm.discriminant) + 1]
    for symbol, value in assignments:
        lines.append(f"    {symbol} = {printer(fixed.get(symbol, value))}")
    outputs = []
    for n in need:
        if n == "hit":
            outputs.append("discriminant[0] >= 0.0")
        else:
            lines.append(f"    {n} = {printer(form.outputs[n])}")
            outputs.append(f"dd_round({n})")
    lines.append(f"    return ({', '.join(outputs)}, True)")
    return "\n".join(lines)


def _bound_exprs(unit, dtype):
    """robust's per-lane error bound, in its own names: a fast result within ``tol`` of exact, or a certain sign.

    With u the unit roundoff of float64 (the working type): |Δ̃ − Δ| ≤ E = 24u·a(‖f‖² + r²) (first order, f = o − c
    rounded included); q = −(b' + σ√Δ) then has relative error ≤ 2u(a‖f‖²/q² + 1) + E/(√Δ|q|) + 5u, q/a three
    more u and c/q the relative error 5u(‖f‖² + r²)/|c| of c. tol is 2⁻²⁴ for float32 output (≤ 1.5 ulp after
    the final rounding) and 2⁻⁵³ for float64 (which the bound never meets: float64 roots take the precise path).
    """
    u = sp.Rational(1, 2**53)
    tol = sp.Rational(1, 2**24) if np.dtype(dtype) == np.float32 else u
    a = sp.S.One if unit else fm.a
    error = 24 * u * a * (fm.ff + fm.rr)
    size = abs(fm.half_b) + fm.root
    relative = (2 * u * (a * fm.ff / size**2 + 1) + error / (fm.root * size) + 9 * u
                + 5 * u * (fm.ff + fm.rr) / abs(fm.C))
    miss = fm.discriminant < -error
    return {"t": sp.Or(sp.And(fm.discriminant > 4 * error, relative <= tol), miss),
            "hit": sp.Or(abs(fm.discriminant) > error)}


def _fast_source(name, need, unit, dtype):
    """robust's program in float64 (the wider type for float32), the outputs and the bound's verdict last."""
    form = fm.formulation("robust")
    program = dict(form.program())
    fixed = {fm.a: sp.S.One} if unit else {}
    bounds = _bound_exprs(unit, dtype)
    outputs = [sp.Ge(sp.Symbol("discriminant"), 0) if n == "hit" else sp.Symbol(n) for n in need]
    outputs.append(bounds["t"] if set(need) - {"hit"} else bounds["hit"])
    for symbol, value in reversed(list(program.items())):
        outputs = [e.xreplace({symbol: fixed.get(symbol, value)}) for e in outputs]
    return _scalar_source(name, outputs).replace("T(", "W(")


@dataclass(frozen=True)
class Kernel:
    """A compiled kernel and what it is: call it as kernel(o, d, c, r) -> tuple of the needed outputs."""

    method: str
    backend: str
    dtype: str
    need: tuple
    unit: bool
    ops: int
    source: str
    module: object

    def __call__(self, o, d, c, r):
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            return self.module.loop(o, d, c, r)

    def closest(self, o, d, centers, radii, t_min, t_max, hit_only):
        """Closest hit of each ray over all spheres (Numba, need t_near and t_far): (t, index)."""
        return self.module.closest(o, d, centers, radii, t_min, t_max, hit_only)


def _loop_source(need, dtype, robust):
    """The fused Numba loop: one pass over the rows, scalar code per row, results stored in place."""
    outs = ", ".join(f"out{i}" for i in range(len(need)))
    loads = ", ".join([f"W(o[i, {k}])" for k in range(3)] + [f"W(d[i, {k}])" for k in range(3)]
                      + [f"W(c[i, {k}])" for k in range(3)] + ["W(r[i])"])
    body = [f"        res = scalar({loads})"]
    if robust:
        body = [f"        res = fast({loads})",
                f"        if not res[{len(need)}]:",
                f"            res = precise({loads})"]
    stores = [f"        out{i}[i] = res[{i}]" for i in range(len(need))]
    allocs = [f"    out{i} = np.empty(o.shape[0], {'np.bool_' if n == 'hit' else 'T'})" for i, n in enumerate(need)]
    return "\n".join([
        "@numba.njit(cache=True, error_model='numpy')",
        "def loop(o, d, c, r):",
        *allocs,
        "    for i in range(o.shape[0]):",
        *body, *stores,
        f"    return ({outs},)",
    ])


def _closest_source(robust, unit):
    """Closest hit over spheres: per-sphere f = o − c and c = ‖f‖² − r² hoisted when all rays share one origin;
    a sphere whose nearest root cannot beat the best t (or whose far root is behind t_min) costs no square root."""
    loads = ("W(o[k, 0]), W(o[k, 1]), W(o[k, 2]), dx, dy, dz, "
             "W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2]), W(radii[j])")
    pair = ([f"            res = fast({loads})", "            if not res[2]:",
             f"                res = precise({loads})"] if robust else [f"            res = scalar({loads})"])
    return "\n".join([
        "@numba.njit(cache=True, error_model='numpy')",
        "def closest(o, d, centers, radii, t_min, t_max, hit_only):",
        "    n, m = d.shape[0], centers.shape[0]",
        "    shared = o.shape[0] == 1",
        "    best_t = np.full(n, np.inf, T)",
        "    index = np.full(n, -1, np.int64)",
        "    F = np.empty((m, 4), W)",
        "    if shared:",
        "        for j in range(m):",
        "            for q in range(3):",
        "                F[j, q] = W(o[0, q]) - W(centers[j, q])",
        "            F[j, 3] = F[j, 0] * F[j, 0] + F[j, 1] * F[j, 1] + F[j, 2] * F[j, 2] - W(radii[j]) * W(radii[j])",
        "    lo, hi = W(t_min), W(t_max)",
        "    for i in range(n):",
        "        k = 0 if shared else i",
        "        dx, dy, dz = W(d[i, 0]), W(d[i, 1]), W(d[i, 2])",
        "        a = W(1.0)" if unit else "        a = dx * dx + dy * dy + dz * dz",
        "        best = hi",
        "        for j in range(m):",
        "            if shared:",
        "                fx, fy, fz, C = F[j, 0], F[j, 1], F[j, 2], F[j, 3]",
        "            else:",
        "                fx, fy, fz = W(o[k, 0]) - W(centers[j, 0]), W(o[k, 1]) - W(centers[j, 1]), W(o[k, 2]) - W(centers[j, 2])",
        "                C = fx * fx + fy * fy + fz * fz - W(radii[j]) * W(radii[j])",
        "            h = dx * fx + dy * fy + dz * fz",
        "            disc = h * h - a * C",
        "            if disc < 0:",
        "                continue",
        "            g = -h - a * best",
        "            if g > 0 and g * g > disc:",
        "                continue",
        "            g = a * lo + h",
        "            if g > 0 and g * g > disc:",
        "                continue",
        "            if hit_only:",
        "                index[i] = j",
        "                break",
        *pair,
        "            t = res[0] if res[0] >= lo else res[1]",
        "            if t >= lo and t <= best and (index[i] < 0 or t < best):",
        "                best = t",
        "                index[i] = j",
        "        if index[i] >= 0 and not hit_only:",
        "            best_t[i] = best",
        "    return best_t, index",
    ])


def _module(source):
    """Import generated source from the on-disk cache (a file per source text, so Numba can cache it)."""
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    CACHE.mkdir(parents=True, exist_ok=True)
    path = CACHE / f"kernel_{digest}.py"
    if not path.exists() or path.read_text() != source:
        temporary = path.with_suffix(f".{os.getpid()}.tmp")
        temporary.write_text(source)
        os.replace(temporary, path)
    name = f"derivations_kernel_{digest}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def _numba_kernel(method, need, unit, dtype):
    """Source for one specialisation: imports, scalar function(s), the loop; compiled via the cache."""
    T = np.dtype(dtype).name
    header = ["import math", "import numba", "import numpy as np",
              "from derivations.eft_numba import dd, dd_add, dd_sub, dd_neg, dd_mul, dd_sq, dd_div, dd_sqrt, dd_round",
              f"T = np.{T}", "W = np.float64" if method == "robust" else f"W = np.{T}",
              "jit = numba.njit(inline='always', cache=True, error_model='numpy')", ""]
    if method == "robust":
        parts = ["@jit\n" + _fast_source("fast", need, unit, dtype),
                 "@jit\n" + _precise_source("precise", need, unit)]
    else:
        parts = ["@jit\n" + _scalar_source("scalar", specialised(method, need, unit).values())]
    loops = [_loop_source(need, dtype, method == "robust")]
    if need == ("t_near", "t_far"):
        loops.append(_closest_source(method == "robust", unit))
    source = "\n".join(header) + "\n\n" + "\n\n\n".join(parts + loops) + "\n"
    return source, _module(source)


@dataclass(frozen=True)
class _Loop:
    """The NumPy backend's stand-in for a generated module: ``loop`` is the whole-array function."""

    loop: object


def _numpy_kernel(method, need, unit, dtype):
    """sympy.lambdify with cse over arrays; robust: float64 with the bound, double-double on the lanes it flags."""
    from . import eft

    exprs = specialised(method, need, unit)
    if method != "robust":
        function = sp.lambdify(ARGS, list(exprs.values()), modules="numpy", cse=True)

        def run(o, d, c, r):
            return tuple(np.asarray(x, np.bool_ if n == "hit" else dtype) for x, n in zip(function(*o.T, *d.T, *c.T, r), need))

        return "lambdify(cse=True)", _Loop(run)
    fast_source = _fast_source("fast", need, unit, dtype).replace("math.sqrt", "np.sqrt")
    namespace = {"np": np, "W": np.float64, "T": np.dtype(dtype).type, "pick": pick, **eft.NUMPY}
    fast_source = _vectorise(fast_source)
    exec(fast_source, namespace)
    precise_source = _vectorise(_precise_source("precise", need, unit))
    exec(precise_source, namespace)

    def run(o, d, c, r):
        wide = [np.asarray(x, np.float64) for x in (*o.T, *d.T, *c.T, r)]
        result = [np.array(np.broadcast_to(x, wide[0].shape)) for x in namespace["fast"](*wide)]
        redo = ~result[-1].astype(bool)
        if redo.any():
            precise = namespace["precise"](*(x[redo] for x in wide))
            for out, value in zip(result, precise):
                out[redo] = value
        return tuple(np.asarray(x, np.bool_ if n == "hit" else dtype) for x, n in zip(result, need))

    return fast_source + "\n\n" + precise_source, _Loop(run)


def pick(condition, x, y):
    """np.where for values and for (hi, lo) pairs, component by component."""
    if isinstance(x, tuple):
        return tuple(np.where(condition, xi, yi) for xi, yi in zip(x, y))
    return np.where(condition, x, y)


def _vectorise(source):
    """Scalar Python to NumPy: conditional expressions become np.where, and/or/not elementwise."""
    class Rewrite(ast.NodeTransformer):
        def visit_IfExp(self, node):
            self.generic_visit(node)
            return ast.Call(ast.Name("pick", ast.Load()), [node.test, node.body, node.orelse], [])

        def visit_BoolOp(self, node):
            self.generic_visit(node)
            function = "logical_and" if isinstance(node.op, ast.And) else "logical_or"
            code = node.values[0]
            for value in node.values[1:]:
                code = ast.Call(ast.Attribute(ast.Name("np", ast.Load()), function, ast.Load()), [code, value], [])
            return code

        def visit_UnaryOp(self, node):
            self.generic_visit(node)
            if isinstance(node.op, ast.Not):
                return ast.Call(ast.Attribute(ast.Name("np", ast.Load()), "logical_not", ast.Load()), [node.operand], [])
            return node

    tree = Rewrite().visit(ast.parse(source))
    return ast.unparse(ast.fix_missing_locations(tree))


@cache
def kernel(method="robust", backend="numba", dtype="float64", need=("t_near", "t_far"), unit=False):
    """The compiled kernel for one specialisation (cached per process; Numba's cache keeps it across processes)."""
    fm.formulation(method)
    if backend not in BACKENDS:
        raise ValueError(f"backend: expected one of {', '.join(BACKENDS)}, got {backend!r}")
    dtype = np.dtype(dtype).name
    if dtype not in ("float32", "float64"):
        raise TypeError(f"dtype: expected float32 or float64, got {dtype}")
    need = _need(need)
    build = _numba_kernel if backend == "numba" else _numpy_kernel
    source, module = build(method, need, bool(unit), dtype)
    return Kernel(method, backend, dtype, need, bool(unit), count_ops(method, need, unit), source, module)
