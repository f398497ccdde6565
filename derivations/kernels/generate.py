"""Kernels generated from the formulations: specialise by what is needed, cse, then NumPy or Numba code.

``kernel(method, backend, dtype, need, unit)`` returns a compiled callable for (o, d, c, r) arrays of shape
(N, 3), (N, 3), (N, 3), (N,) (any strides) that returns the needed outputs. Specialisations: ``need`` picks
outputs among hit (the sign of the discriminant: no square root), t_near and t_far (closest hit: no far root);
``unit=True`` declares ‖d‖ = 1 (a = d·d becomes 1). Numba kernels are one fused loop around straight-line
scalar code printed from the cse'd expressions, over flat rows (``rows``) so that LLVM vectorises it, with
512-bit registers where the CPU has them (simd.py); the source is written to an on-disk cache and compiled
with Numba's cache, once per specialisation and process. ``robust`` (robust_code.py) runs a branch-free,
vectorised first pass (float64 for float32 inputs; compensated pairs for float64) that also returns a per-lane
verdict from an a-priori error bound; the flagged lanes are gathered and passed on to the next program (float32:
compensated float64, then precise; float64: precise, with exact f and c as one exact sum). The closest-hit loop
is closest_code.py's.
"""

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

from ..sheet import formulations as fm
from . import closest_hit as closest_code
from . import robust as rc

NEEDS = ("hit", "t_near", "t_far")
BACKENDS = ("numpy", "numba")
ARGS = fm.INPUTS
BLOCK = 8192  # rows per NumPy block: the temporaries of one block stay in cache
LANES = 2048  # rows per block of a Numba first pass: its verdicts stay in L1, the scan of them is short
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
            return self.module.loop(*self._inputs(o, d, c, r))

    def _inputs(self, o, d, c, r):
        return rows(o, d, c, r) if self.backend == "numba" else (o, d, c, r)

    def closest(self, o, d, centers, radii, t_min, t_max, hit_only):
        """Closest hit of each ray over all spheres (Numba, need t_near and t_far): (t, index)."""
        run = closest_code.loop(self.module, o.shape[0], centers.shape[0], hit_only)
        return run(o, d, centers, radii, t_min, t_max, hit_only)

    def first_pass(self, o, d, c, r):
        """robust only: the fast pass alone, (*outputs, verdict); lanes with verdict False are what loop redoes."""
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            return self.module.first_pass(*self._inputs(o, d, c, r))


def _loads(index="i"):
    return ", ".join([f"W({x}[3 * {index} + {k}])" for x in "odc" for k in range(3)] + [f"W(r[{index}])"])


def rows(o, d, c, r):
    """The Numba loops' inputs: (N, 3) arrays as flat C-contiguous rows, so element k of row i sits at 3i + k.

    A constant stride lets LLVM vectorise the loop (interleaved loads); with the arrays' runtime strides it
    only vectorised a version for stride 1, which (N, 3) rows never take."""
    return (*(np.ascontiguousarray(x).reshape(-1) for x in (o, d, c)), np.ascontiguousarray(r))


def _block_source(name, scalar, need, fastmath=""):
    """A vectorised pass of ``scalar`` over views of flat rows: outputs and the bound's verdict per lane."""
    return "\n".join([
        f"@numba.njit(cache=True, error_model='numpy'{fastmath})",
        f"def {name}(o, d, c, r, {', '.join(f'out{i}' for i in range(len(need)))}, verdict):",
        "    prefer_512()",
        "    for i in range(r.shape[0]):  # from 0 on views: indices known non-negative, so the loop vectorises",
        f"        res = {scalar}({_loads()})",
        *[f"        out{i}[i] = res[{i}]" for i in range(len(need))],
        f"        verdict[i] = res[{len(need)}]",
    ])


def _loop_source(need, robust, float32):
    """The fused Numba loop over flat rows (``rows``), vectorised with 512-bit registers where the CPU has them
    (simd.py): scalar code per row, results stored in place.

    robust, per block of LANES rows: a branch-free first pass (results and the bound's verdict per lane; float32:
    plain float64 with FMA contraction), then the flagged lanes gathered and passed to the next program, vectorised
    too: float32's compensated float64 program (judged against float32's tolerance), float64's precise program;
    then precise lane by lane for the lanes still flagged (float64: rays out of range, or Δ's sign uncertain)."""
    outs = ", ".join(f"out{i}" for i in range(len(need)))
    kinds = ["np.bool_" if n == "hit" else "T" for n in need]
    allocs = ["    n = r.shape[0]"] + [f"    out{i} = np.empty(n, {kind})" for i, kind in enumerate(kinds)]
    if not robust:
        stores = [f"        out{i}[i] = res[{i}]" for i in range(len(need))]
        return "\n".join(["@numba.njit(cache=True, error_model='numpy')", "def loop(o, d, c, r):", "    prefer_512()", *allocs,
                          "    for i in range(n):", f"        res = scalar({_loads()})", *stores,
                          f"    return ({outs},)"])
    blocks = [_block_source("fast_block", "fast", need, ", fastmath={'contract'}" if float32 else "")]
    # float32: the compensated pass leaves next to no lane, so precise runs lane by lane (one compile fewer);
    # float64: whole regimes reach precise (far small spheres, secondary rays), so it runs vectorised too.
    tier = "second" if float32 else "precise"
    blocks.append(_block_source(f"{tier}_block", "second" if float32 else "precise_lane", need))
    gathered = ", ".join(f"g{i}[:m]" for i in range(len(need)))
    redo = [  # the flagged lanes, gathered so that the next program runs vectorised on them too
        "        m = 0",
        "        for i in range(start, stop):",
        "            if not verdict[i - start]:",
        "                index[m] = i",
        "                m += 1",
        "        for j in range(m):",
        "            i = index[j]",
        "            for k in range(3):",
        "                go[3 * j + k], gd[3 * j + k], gc[3 * j + k] = o[3 * i + k], d[3 * i + k], c[3 * i + k]",
        "            gr[j] = r[i]",
        f"        {tier}_block(go[:3 * m], gd[:3 * m], gc[:3 * m], gr[:m], {gathered}, verdict[:m])",
        "        for j in range(m):",
        "            i = index[j]",
    ]
    scatter = [f"out{k}[i] = g{k}[j]" for k in range(len(need))]
    # the lanes the vectorised tier still flags (float32: the compensated pass's; float64: rays out of range or
    # with Δ's sign uncertain): precise, lane by lane, rescaled
    redo += ["            if verdict[j]:", *("                " + line for line in scatter), "            else:",
             f"                res = precise({_loads()})",
             *[f"                out{k}[i] = res[{k}]" for k in range(len(need))]]
    buffers = [f"    index = np.empty({LANES}, np.int64)",
               f"    go, gd, gc, gr = np.empty(3 * {LANES}, T), np.empty(3 * {LANES}, T), np.empty(3 * {LANES}, T), "
               f"np.empty({LANES}, T)",
               *[f"    g{i} = np.empty({LANES}, {kind})" for i, kind in enumerate(kinds)]]
    return "\n".join([
        *blocks,
        "",
        "",
        "@numba.njit(cache=True, error_model='numpy')",
        "def first_pass(o, d, c, r):",
        *allocs,
        "    verdict = np.empty(n, np.bool_)",
        f"    fast_block(o, d, c, r, {outs}, verdict)",
        f"    return ({outs}, verdict)",
        "",
        "",
        "@numba.njit(cache=True, error_model='numpy')",
        "def loop(o, d, c, r):",
        *allocs,
        f"    verdict = np.empty({LANES}, np.bool_)  # one block's verdicts: they stay in cache",
        "    words = verdict.view(np.uint64)",
        *buffers,
        f"    for start in range(0, n, {LANES}):",
        f"        stop = min(start + {LANES}, n)",
        "        rows, flat = slice(start, stop), slice(3 * start, 3 * stop)",
        "        verdict[stop - start:] = True  # a short last block: lanes past its end flag nothing",
        f"        fast_block(o[flat], d[flat], c[flat], r[rows], {', '.join(f'out{i}[rows]' for i in range(len(need)))}, "
        "verdict)",
        "        every = words[0]",
        "        for w in range(1, words.shape[0]):  # eight verdicts per AND: the scan costs next to nothing",
        "            every &= words[w]",
        "        if every == np.uint64(0x0101010101010101):",
        "            continue",
        *redo,
        f"    return ({outs},)",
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
              "from derivations.kernels.eft_numba import two_sum, fast_two_sum, two_prod",
              "from derivations.kernels.exact_discriminant import settled",
              "from derivations.kernels.rescale import rescale, unscale",
              "from derivations.kernels.simd import prefer_512",
              f"T = np.{T}", "W = np.float64" if method == "robust" else f"W = np.{T}",
              "jit = numba.njit(inline='always', cache=True, error_model='numpy')",
              "rare = numba.njit(cache=True, error_model='numpy')  # called, not inlined: compiled once", ""]
    if method == "robust":
        mode = "plain" if T == "float32" else "fast"
        parts = ["@jit\n" + rc.source("fast", mode, need, unit),
                 *(["@jit\n" + rc.source("precise_lane", "precise", need, unit)]  # inlined: vectorised
                   if T == "float64" else []),
                 "@rare\n" + rc.extreme_source("precise", need, unit)]  # lane by lane, rescaled: any finite ray
        if T == "float32":  # the middle pass: compensated float64, judged against float32's tolerance
            parts.append("@jit\n" + rc.source("second", "fast", need, unit, tolerance=rc.TOLERANCE["plain"]))
        if need == ("t_near", "t_far"):
            parts += ["@rare\n" + rc.sphere_source("sphere"), "@rare\n" + rc.hoisted_source("hoisted", mode, unit),
                      "@jit\n" + rc.hoisted_source("hoisted_near", mode, unit, ("t_near",))]
    else:
        parts = ["@jit\n" + _scalar_source("scalar", specialised(method, need, unit).values())]
    loops = [_loop_source(need, method == "robust", float32=T == "float32")]
    if need == ("t_near", "t_far"):
        loops.append(closest_code.source(method == "robust", unit))
    source = "\n".join(header) + "\n\n" + "\n\n\n".join(parts + loops) + "\n"
    return source, _module(source)


@dataclass(frozen=True)
class _Loop:
    """The NumPy backend's stand-in for a generated module: ``loop`` is the whole-array function."""

    loop: object
    first_pass: object = None


def _numpy_kernel(method, need, unit, dtype):
    """sympy.lambdify with cse over arrays; robust: its fast program on blocks, the precise one on the lanes it flags."""
    from . import eft_numpy as eft

    exprs = specialised(method, need, unit)
    if method != "robust":
        function = sp.lambdify(ARGS, list(exprs.values()), modules="numpy", cse=True)

        def run(o, d, c, r):
            return tuple(np.asarray(x, np.bool_ if n == "hit" else dtype) for x, n in zip(function(*o.T, *d.T, *c.T, r), need))

        return "lambdify(cse=True)", _Loop(run)
    from .exact_discriminant import settled_arrays
    from .rescale import rescale_arrays, unscale_arrays

    namespace = {"np": np, "math": np, "abs": np.abs, "pick": np.where, "rescale": rescale_arrays,
                 "unscale": unscale_arrays, "settled": settled_arrays, **eft.NUMPY}
    sources = [rc.source(name, mode, need, unit, target="numpy") for name, mode in
               (("fast", "plain" if dtype == "float32" else "fast"), ("precise", "precise"))]
    sources.append(rc.extreme_source("extreme", need, unit, target="numpy"))
    for text in sources:
        exec(text, namespace)
    fast, precise, extreme = namespace["fast"], namespace["precise"], namespace["extreme"]
    kinds = [np.bool_ if n == "hit" else dtype for n in need]

    def first_pass(o, d, c, r):
        """The fast program on blocks of rows (temporaries stay in cache): outputs and the bound's verdict. A
        block is widened as three (B, 3) arrays, not ten columns: fewer, faster conversions."""
        results = [np.empty(len(r), kind) for kind in (*kinds, np.bool_)]
        for start in range(0, len(r), BLOCK):
            block = slice(start, start + BLOCK)
            wide = [*(x for v in (o, d, c) for x in np.asarray(v[block], np.float64).T), np.asarray(r[block], np.float64)]
            for out, value in zip(results, fast(*wide)):
                out[block] = value
        return tuple(results)

    def redo(program, results, lanes, o, d, c, r):
        """program on the given lanes, its outputs stored there; returns the lanes its verdict rejects."""
        *values, verdict = program(*(np.asarray(x[lanes], np.float64) for x in (*o.T, *d.T, *c.T, r)))
        for out, value in zip(results, values):
            out[lanes] = value
        return lanes[~np.broadcast_to(verdict, lanes.shape)]

    def run(o, d, c, r):
        *results, verdict = first_pass(o, d, c, r)
        lanes = np.flatnonzero(~verdict)
        if lanes.size:  # precise, then extreme for the rays out of its range
            lanes = redo(precise, results, lanes, o, d, c, r)
        if lanes.size:
            redo(extreme, results, lanes, o, d, c, r)
        return tuple(results)

    return "\n\n".join(sources), _Loop(run, first_pass)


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
