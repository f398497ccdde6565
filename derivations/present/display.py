"""Notebook displays: a few steps with their verdicts, and results exact beside their floating-point values."""

import sympy as sp

from ..proof.notation import latex, text
from ..proof.steps import MARK


class Shown:
    """Markdown for Jupyter (LaTeX inside $$…$$) with a plain-text twin for terminals and nbval's text/plain."""

    def __init__(self, markdown, plain):
        self.markdown = markdown
        self.plain = plain

    def _repr_markdown_(self):
        return self.markdown

    def __repr__(self):
        return self.plain


def _find(derivation, step_id):
    for number, (step, decision) in enumerate(zip(derivation.steps, derivation.decisions), 1):
        if step.id == step_id:
            return number, step, decision
    raise ValueError(f"step_id: {derivation.name} has no step {step_id!r}; it has "
                     f"{', '.join(s.id for s in derivation.steps)}")


def steps(derivation, *step_ids):
    """The named steps in the sheet's notation, each with its number, reason, verdict and decider."""
    if not step_ids:
        raise ValueError("step_ids: name at least one step, e.g. steps(ex1, 'norm_x')")
    markdown, plain = [], []
    for number, step, decision in (_find(derivation, i) for i in step_ids):
        link = " > " if step.relation == ">" else " = "
        markdown += [f"**{number}. {step.title}** — {step.reason} {MARK[decision.verified]} *({decision.method})*",
                     "", f"$${step.latex()}$$", ""]
        plain += [f"{MARK[decision.verified]} {number}. {step.id}: {link.join(text(e) for e in step.chain)}",
                  f"    because {step.reason}; decided by {decision.method}"]
    return Shown("\n".join(markdown), "\n".join(plain))


def _floats(value):
    """A SymPy number or vector as Python floats, correctly rounded from 30 digits."""
    if isinstance(value, sp.MatrixBase):
        return [float(sp.N(e, 30)) for e in value]
    return float(sp.N(value, 30))


def _cell(tex):
    """LaTeX that survives a Markdown table: a bare | would end the cell."""
    return "$%s$" % tex.replace(r"\|", r"\Vert ").replace("|", r"\vert ")


def results(derivation, numeric=None):
    """The named results as a table: the sheet's form; for numbers the exact value, its float, ``numeric[name]``."""
    numbers = all(not sp.sympify(r.value).free_symbols for r in derivation.results.values())
    columns = ["result", "as the sheet writes it"] + (["exact", "float"] if numbers else [])
    columns += ["lambdified"] if numeric is not None else []
    markdown = ["| " + " | ".join(columns) + " |", "|" + " --- |" * len(columns)]
    plain = []
    for name, result in derivation.results.items():
        row, line = [f"`{name}`", _cell(result.latex())], [f"{name}: {text(result.display)}"]
        if numbers:
            row += [_cell(latex(result.value)), f"`{_floats(result.value)}`"]
            line += [f"= {text(result.value)} ≈ {_floats(result.value)}"]
        if numeric is not None:
            row.append(f"`{numeric[name]}`" if name in numeric else "")
            line += [f"(lambdified: {numeric[name]})"] if name in numeric else []
        markdown.append("| " + " | ".join(row) + " |")
        plain.append(" ".join(line))
    return Shown("\n".join(markdown), "\n".join(plain))


def notes(derivation):
    """Where the sheet is loose, as a bulleted list."""
    return Shown("\n".join(f"- {note}" for note in derivation.notes),
                 "\n".join(f"- {note}" for note in derivation.notes))


NEEDS = (("t_near", "t_far"), ("t_near",), ("hit",))


def kernel_costs(methods=("textbook", "stable", "robust"), needs=NEEDS):
    """Operations in each generated kernel after cse, for what a scene needs: both roots, the near one, hit only;
    any direction or a unit one (‖d‖ = 1 makes a = d·d = 1)."""
    from ..kernels.generate import count_ops

    columns = ["method", "needs", "any d", "unit d"]
    markdown = ["| " + " | ".join(columns) + " |", "|" + " --- |" * len(columns)]
    plain = ["  ".join(columns)]
    for method in methods:
        for need in needs:
            counts = [count_ops(method, need, unit) for unit in (False, True)]
            row = [method, " + ".join(need), *map(str, counts)]
            markdown.append("| " + " | ".join(row) + " |")
            plain.append("  ".join(row))
    return Shown("\n".join(markdown), "\n".join(plain))


def exercise1_numeric():
    """Exercise 1's results by name from the lambdified functions (``numeric``) at the sheet's inputs, in float64.

    The angle is left out: it would only add the platform's arccos, not a lambdified function.
    """
    import numpy as np

    from ..kernels import vectors as numeric
    from ..sheet import exercise1 as e1

    x, y = (np.array([float(v) for v in value]) for value in (e1.x_value, e1.y_value))
    A = np.array(e1.A_value.tolist(), dtype=np.float64)
    z = numeric.cross(x, y)
    z_hat = numeric.normalize(z)
    values = {"norm_x": numeric.norm(x), "norm_y": numeric.norm(y), "inner_xy": numeric.inner(x, y),
              "cos_angle": numeric.cos_angle(x, y), "z": z, "norm_z": numeric.norm(z), "z_hat": z_hat,
              "u": numeric.matvec(A, z_hat)}
    return {name: np.asarray(v, dtype=np.float64).tolist() for name, v in values.items()}


def _table(columns, rows):
    """A Markdown table and its plain-text twin from a header and rows of strings."""
    markdown = ["| " + " | ".join(columns) + " |", "|" + " --- |" * len(columns)]
    markdown += ["| " + " | ".join(row) + " |" for row in rows]
    widths = [max(len(str(x)) for x in column) for column in zip(columns, *rows)]
    plain = ["  ".join(str(x).ljust(w) for x, w in zip(line, widths)).rstrip() for line in (columns, *rows)]
    return Shown("\n".join(markdown), "\n".join(plain))


def stress_summary(rows, dtype="float32", methods=("textbook", "stable", "robust")):
    """The stress table in short: one row per regime, one column per method, the max ULP over both roots and
    h/s/n flags (hit/miss, sign, NaN/inf errors), for one dtype."""
    from ..measure.stress_table import cell

    chosen = {(row["regime"], row["method"]): cell(row) for row in rows if row["dtype"] == dtype}
    regimes = list(dict.fromkeys(regime for regime, _ in chosen))
    if not regimes:
        raise ValueError(f"dtype: no rows of {dtype!r}; the rows have {sorted({row['dtype'] for row in rows})}")
    return _table(["regime", *methods], [[regime, *(chosen.get((regime, m), "") for m in methods)]
                                         for regime in regimes])


def speed_summary(result, dtype="float32", backend="numba"):
    """A few rows of a benchmark run: our methods on one backend and the hand-written baselines, for one dtype,
    with ns per ray, speed against NumPy's textbook, and the max ULP over every stress regime."""
    rows = [row for row in result["throughput"] if row["dtype"] == dtype and row["backend"] in (backend, "baseline")
            and "mitsuba" not in row["method"]]
    return _table(["method", "backend", "ns/ray", "× NumPy textbook", "max ULP"],
                  [[row["method"], row["backend"], f"{row['ns_per_ray']:.1f}", f"{row['vs_numpy_textbook']:.1f}",
                    f"{row['max_ulp']:.3g}"] for row in rows])


def ratios(result):
    """The ratios a run measured (``result['ratios']``), two digits each."""
    return _table(["comparison", "ratio"], [[name, f"{value:.2f}"] for name, value in result["ratios"].items()])
