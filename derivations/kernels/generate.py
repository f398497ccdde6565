"""Kernels generated from the formulations: specialise by what is needed, cse, then NumPy or Numba code.

``kernel(method, backend, dtype, need, unit)`` returns a compiled callable for (o, d, c, r) arrays of shape
(N, 3), (N, 3), (N, 3), (N,) (any strides) that returns the needed outputs. Specialisations: ``need`` picks
outputs among hit (the sign of the discriminant: no square root), t_near and t_far (closest hit: no far root);
``unit=True`` declares ‖d‖ = 1 (a = d·d becomes 1). A Numba kernel is a generated module of straight-line
programs printed from the cse'd expressions (robust's from robust/programs.py) and the loop templates of the
modules it is given (row_loops.py by default; the scene passes its own) bound to them (template.py), specialised
by the compile-time constants the module sets; the module is written to an on-disk cache and compiled with
Numba's cache, once per specialisation.
"""

import hashlib
import importlib.util
import os
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numba
import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from ..sheet import formulations as fm
from . import compile_flags, compile_gc, compile_notice, row_loops, template
from .robust import programs as rc

NEEDS = ("hit", "t_near", "t_far")
BACKENDS = ("numpy", "numba")
ARGS = fm.INPUTS
NUMPY_BLOCK = 8192  # rows per NumPy block: the temporaries of one block stay in cache
LANES = row_loops.LANES
PARALLEL_FROM = 16_384  # rays from which the Numba loops run on all threads
ROW_LOOPS = ("derivations.kernels.row_loops",)  # the loop modules a roots kernel binds
IMPORTS = {  # what a generated module imports from the package besides its loops, by module
    "derivations.kernels.robust.eft_numba": "fast_two_sum, two_prod, two_sum",
    "derivations.kernels.robust.exact_discriminant": "settled",
    "derivations.kernels.robust.rescale": "rescale, unscale",
    "derivations.kernels.template": "bind, loop_modules",
}
SHARED = ("o", "c", "r")  # inputs a kernel may take as one row for every ray
CACHE = Path(os.environ.get("DERIVATIONS_CACHE", Path.home() / ".cache" / "derivations"))
compile_notice.install(CACHE)
compile_gc.install()
compile_flags.install()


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
    source: str
    module: object
    shared: tuple = ()

    @property
    def ops(self):
        """Operations of the specialised kernel after cse (``count_ops``): SymPy work done when asked, not per
        process that loads the kernel."""
        return count_ops(self.method, self.need, self.unit)

    def __call__(self, o, d, c, r):
        if self.backend == "numpy":
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                return self.module.loop(o, d, c, r)
        outputs, _ = self.checked(o, d, c, r)
        return outputs

    def checked(self, o, d, c, r):
        """Numba only: (the needed outputs, valid), checked in the same pass: valid is True when every row is
        finite, with a nonzero direction and a radius > 0; False when some row may not be (an exact check decides:
        a sum of huge inputs overflowing, or a direction whose 1-norm underflows, also gives False)."""
        inputs = rows(o, d, c, r)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            *outputs, valid, flagged, counts = self._loop(inputs[1].shape[0] // 3)(*inputs)
            flagged_rows = int(counts.sum())
            if flagged_rows:  # robust's later tiers: compiled on the first call that needs them
                settle = self.module.settle_parallel if self._parallel(flagged_rows) else self.module.settle
                settle(*inputs, *outputs, flagged, counts)
        return self._needed(outputs), bool(valid)

    @staticmethod
    def _parallel(n):
        """Whether n rows are worth all of Numba's threads (from PARALLEL_FROM, with more than one thread)."""
        return n >= PARALLEL_FROM and numba.get_num_threads() > 1

    def _loop(self, n):
        """The Numba loop for n rays: on all of Numba's threads from PARALLEL_FROM rays, else on this one."""
        return self.module.loop_parallel if self._parallel(n) else self.module.loop

    def _needed(self, outputs):
        """The needed outputs among the Numba loops' (hit, t_near, t_far)."""
        return tuple(outputs[NEEDS.index(n)] for n in self.need)

    def first_pass(self, o, d, c, r):
        """robust only: the fast pass alone, (*outputs, verdict); lanes with verdict False are what loop redoes."""
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            if self.backend == "numpy":
                return self.module.first_pass(o, d, c, r)
            *outputs, verdict = self.module.first_pass(*rows(o, d, c, r))
            return (*self._needed(outputs), verdict)


def rows(o, d, c, r):
    """The Numba loops' inputs: (N, 3) arrays as flat C-contiguous rows, so element k of row i sits at 3i + k.

    A constant stride lets LLVM vectorise the loop (interleaved loads); with the arrays' runtime strides it
    only vectorised a version for stride 1, which (N, 3) rows never take. A shared input stays one row."""
    return tuple(np.ascontiguousarray(x).reshape(-1) for x in (o, d, c, r))


def _module(source):
    """Import generated source from the on-disk cache (a file per source text, so Numba can cache it)."""
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    CACHE.mkdir(parents=True, exist_ok=True)
    path = CACHE / f"kernel_{digest}.py"
    if not path.exists() or path.read_text() != source:
        temporary = path.with_suffix(f".{os.getpid()}.tmp")
        temporary.write_text(source)
        os.replace(temporary, path)
    name = f"{compile_notice.GENERATED}{digest}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def constants(method, need, unit, dtype, shared=()):
    """The loops' compile-time constants for one specialisation."""
    at = {n: need.index(n) if n in need else 0 for n in NEEDS}
    hoisted = method == "robust" and need == ("t_near", "t_far") and set(shared) == set(SHARED)
    return {"ROBUST": method == "robust", "FLOAT32": dtype == "float32", "UNIT": unit, "HOISTED": hoisted,

            "NEED_HIT": "hit" in need, "NEED_NEAR": "t_near" in need, "NEED_FAR": "t_far" in need,
            "HIT_AT": at["hit"], "NEAR_AT": at["t_near"], "FAR_AT": at["t_far"], "VERDICT_AT": len(need),
            "OS": 0 if "o" in shared else 3, "CS": 0 if "c" in shared else 3, "RS": 0 if "r" in shared else 1}


def programs(method, need, unit, dtype):
    """The straight-line programs a kernel's loops call, as (decorator, source) pairs: ``scalar`` for the plain
    methods; robust's ``fast``, ``middle`` and ``precise`` (and, for the closest hit, ``sphere``, ``sphere_lanes``
    (the same, inlined into the sphere table's loop), ``hoisted``, ``hoisted_near``). ``jit`` programs are inlined
    into the loops (vectorised), ``rare`` ones called."""
    if method != "robust":
        return [("jit", _scalar_source("scalar", specialised(method, need, unit).values()))]
    mode = "plain" if dtype == "float32" else "fast"
    if dtype == "float32":  # compensated float64, judged against float32's tolerance
        middle = rc.source("middle", "fast", need, unit, tolerance=rc.TOLERANCE["plain"])
    else:  # float64: whole regimes reach precise (far small spheres, secondary rays), so it runs vectorised too
        middle = rc.source("middle", "precise", need, unit)
    out = [("jit", rc.source("fast", mode, need, unit)), ("jit", middle),
           ("rare", rc.extreme_source("precise", need, unit))]  # lane by lane, rescaled: any finite ray
    if need == ("t_near", "t_far"):
        out += [("rare", rc.sphere_source("sphere")), ("jit", rc.sphere_source("sphere_lanes")),
                ("rare", rc.hoisted_source("hoisted", mode, unit)),
                ("jit", rc.hoisted_source("hoisted_near", mode, unit, ("t_near",)))]
    return out


def module_source(method, need, unit, dtype, shared=(), loops=ROW_LOOPS, programs_from=None):
    """The generated module of one specialisation: imports, types, the loops' constants, the straight-line
    programs (or, ``programs_from``, imported from that generated module: compiled once for both), then the loop
    templates of the modules named in ``loops`` bound to them."""
    T = np.dtype(dtype).name
    what = f'{method} {T} need={"+".join(need)}{" unit" if unit else ""}{" shared=" * bool(shared)}{"".join(shared)}'
    header = [f'"""Kernel {what}: generated by '
              'derivations.kernels.generate."""',
              "import math  # noqa: F401", "", "import numba", "import numpy as np", "",
              *(f"from {module} import {names}  # noqa: F401" for module, names in IMPORTS.items()), "",
              f"LOOPS = loop_modules({loops!r})",
              f"T = np.{T}", "W = np.float64" if method == "robust" else f"W = np.{T}",
              *(f"{name} = {value!r}" for name, value in constants(method, need, unit, T, shared).items()),
              f"SOURCES = {template.fingerprint((*IMPORTS, *loops))!r}  # what it runs: a change recompiles",
              "jit = numba.njit(inline='always', cache=True, error_model='numpy')",
              "rare = numba.njit(cache=True, error_model='numpy')  # called, not inlined: compiled once"]
    printed = programs(method, need, unit, T)
    if programs_from is None:
        parts = [f"@{decorator}\n{text}" for decorator, text in printed]
    else:
        names = ", ".join(text.split("(", 1)[0].removeprefix("def ") for _, text in printed)
        parts = [f"from {programs_from} import {names}  # noqa: E402"]
    footer = "bind(globals(), LOOPS)"
    return "\n".join(header) + "\n\n\n" + "\n\n\n".join(parts) + "\n\n\n" + footer + "\n"


def _numba_kernel(method, need, unit, dtype, shared, loops):
    """The generated module of one specialisation, compiled via the cache; with loops other than the row loops,
    its programs are the row loops' kernel's (one compiled copy for roots() and the loops)."""
    base = None if loops == ROW_LOOPS else kernel(method, "numba", dtype, need, unit, shared).module.__name__
    source = module_source(method, need, unit, dtype, shared, loops, base)
    return source, _module(source)


@dataclass(frozen=True)
class _Loop:
    """The NumPy backend's stand-in for a generated module: ``loop`` is the whole-array function."""

    loop: object
    first_pass: object = None


def _numpy_kernel(method, need, unit, dtype, shared, loops):
    """sympy.lambdify with cse over arrays; robust: its fast program on blocks, the precise one on the lanes it
    flags."""
    from .robust import eft_numpy as eft

    exprs = specialised(method, need, unit)
    if method != "robust":
        function = sp.lambdify(ARGS, list(exprs.values()), modules="numpy", cse=True)

        def run(o, d, c, r):
            outputs = function(*o.T, *d.T, *c.T, r)
            return tuple(np.asarray(x, np.bool_ if n == "hit" else dtype) for x, n in zip(outputs, need))

        return "lambdify(cse=True)", _Loop(run)
    from .robust.exact_discriminant import settled_arrays
    from .robust.rescale import rescale_arrays, unscale_arrays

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
        for start in range(0, len(r), NUMPY_BLOCK):
            block = slice(start, start + NUMPY_BLOCK)
            wide = [*(x for v in (o, d, c) for x in np.asarray(v[block], np.float64).T),
                    np.asarray(r[block], np.float64)]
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


def _shared(shared, backend):
    """The inputs shared by every row, as a tuple in SHARED order; a clear error for anything else."""
    shared = tuple(shared)
    if any(s not in SHARED for s in shared) or (shared and backend != "numba"):
        raise ValueError(f"shared: expected a subset of {', '.join(SHARED)} (Numba backend only), got {shared!r}")
    return tuple(s for s in SHARED if s in shared)


@cache
def kernel(method="robust", backend="numba", dtype="float64", need=("t_near", "t_far"), unit=False, shared=(),
           loops=ROW_LOOPS):
    """The compiled kernel for one specialisation (cached per process; Numba's cache keeps it across processes).

    ``shared`` names the inputs among o, c, r that are one row for every ray (o of shape (3,), c (3,), r ()):
    read once, never broadcast; with all three, robust computes f = o − c and c = ‖f‖² − r² once. ``loops``
    names the modules whose loop templates a Numba kernel binds (template.py): the row loops by default."""
    fm.formulation(method)
    if backend not in BACKENDS:
        raise ValueError(f"backend: expected one of {', '.join(BACKENDS)}, got {backend!r}")
    shared = _shared(shared, backend)
    dtype = np.dtype(dtype).name
    if dtype not in ("float32", "float64"):
        raise TypeError(f"dtype: expected float32 or float64, got {dtype}")
    need = _need(need)
    build = _numba_kernel if backend == "numba" else _numpy_kernel
    source, module = build(method, need, bool(unit), dtype, shared, tuple(loops))
    return Kernel(method, backend, dtype, need, bool(unit), source, module, shared)
