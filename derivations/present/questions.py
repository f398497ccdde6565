"""A student's question sheet: the tasks with their numbers, as the sheet poses them, and the quantities to answer.

Every variant's sheet asks the same quantities, in the same words: the roots "if the ray meets the sphere", so
that the list gives no variant's case away. Markdown, and LaTeX for lualatex with one page per student; a class's
sheets go into one LaTeX file.
"""

from dataclasses import dataclass

from ..proof.printer import latex
from .handout import paragraph_latex, text_latex
from .statement import statement

ASKED = (  # (quantity, what it is), in statement form: ASCII text and $math$
    ("exercise1.norm_x", r"$\lVert \mathbf{x} \rVert$"),
    ("exercise1.norm_y", r"$\lVert \mathbf{y} \rVert$"),
    ("exercise1.inner_xy", r"$\langle \mathbf{x}, \mathbf{y} \rangle$"),
    ("exercise1.cos_angle", r"the cosine of the angle between $\mathbf{x}$ and $\mathbf{y}$"),
    ("exercise1.angle", r"the angle $\theta$ between $\mathbf{x}$ and $\mathbf{y}$"),
    ("exercise1.z", r"$\mathbf{z} = \mathbf{x} \times \mathbf{y}$"),
    ("exercise1.norm_z", r"$\lVert \mathbf{z} \rVert$"),
    ("exercise1.z_hat", r"$\hat{\mathbf{z}} = \mathbf{z} / \lVert \mathbf{z} \rVert$"),
    ("exercise1.u", r"$\mathbf{u} = \mathbf{A} \hat{\mathbf{z}}$"),
    ("exercise2.sphere_vector_form", r"$\lVert \mathbf{p} - \mathbf{c} \rVert^{2} - r^{2}$ in $x, y, z$"),
    ("exercise2.ray_substituted", r"$\lVert \mathbf{o} + t \mathbf{d} - \mathbf{c} \rVert^{2} - r^{2}$ in $t$"),
    ("exercise2.quadratic", r"the quadratic in $t$ (with $\lVert \mathbf{d} \rVert = 1$)"),
    ("exercise2.discriminant", "its discriminant"),
    ("exercise2.D_squared", r"$D^{2}$, the squared distance from $\mathbf{c}$ to the ray's line"),
    ("exercise2.t_near", r"the near root $t_{\mathrm{near}}$, if the ray meets the sphere"),
    ("exercise2.t_far", r"the far root $t_{\mathrm{far}}$, if the ray meets the sphere"),
    ("exercise2.case", "secant, tangent or miss"),
)
HOW = ("Write each answer in plain text, e.g. sqrt(2), (1 + sqrt(2))/3 or [1, -sqrt(2), 3]; check one with "
       "derivations check --variant {id} QUANTITY ANSWER.")


@dataclass(frozen=True)
class Sheet:
    """One student's sheet: their variant and, from a roster, their name and code."""

    variant: object
    student: str = ""
    code: str = ""


def _exercise2(variant):
    """Exercise 2's tasks with the variant's ray and sphere, in statement form."""
    o, d, c, r = (latex(getattr(variant, name)) for name in ("o", "d", "c", "r"))
    return [
        r"**Task 1.** Derive the intersections directly from the ray's equation and the sphere's implicit "
        r"definition, for the ray $\gamma(t) = \mathbf{o} + t \mathbf{d}$ and the sphere with centre $\mathbf{c}$ "
        r"and radius $r$, where",
        r"$\mathbf{o} = %s,\quad \mathbf{d} = %s,\quad \mathbf{c} = %s,\quad r = %s$" % (o, d, c, r),
        r"**Task 2.** Write the sphere as $\lVert \mathbf{p} - \mathbf{c} \rVert^{2} - r^{2} = 0$ with "
        r"$\mathbf{p} = [x, y, z]^{T}$.",
        r"**Task 3.** Substitute the ray: the intersections are the $t$ with "
        r"$\lVert \mathbf{o} + t \mathbf{d} - \mathbf{c} \rVert^{2} - r^{2} = 0$.",
        r"**Task 4.** Write this as a quadratic in $t$, find its discriminant and $D^{2}$, the squared distance "
        r"from $\mathbf{c}$ to the ray's line.",
        r"**Task 5.** Decide whether the ray is a secant, a tangent or misses the sphere and, if the ray meets the "
        r"sphere, find the roots $t_{\mathrm{near}} \le t_{\mathrm{far}}$.",
    ]


def _parts(sheet):
    """(title, who, [(heading, paragraphs)]) of a sheet, every paragraph in statement form."""
    v = sheet.variant
    student = "".join(c for c in sheet.student if c.isprintable())  # one line, whatever the roster's cell held
    who = f"Student: {student}. Your code: {sheet.code}." if student else ""
    exercises = v.exercises()
    return (f"Assignment 1, variant {v.id}", who,
            [(exercises["exercise1"].title, statement(exercises["exercise1"])),
             ("Exercise 2: the ray and the sphere", _exercise2(v))])


def markdown(sheet):
    """The question sheet in Markdown: the tasks with the student's numbers, then the quantities to answer."""
    title, who, sections = _parts(sheet)
    lines = [f"# {title}", ""] + ([f"**{who}**", ""] if who else [])
    for heading, paragraphs in sections:
        lines += [f"## {heading}", ""] + [line for p in paragraphs for line in (p, "")]
    lines += ["## Your answers", "", HOW.format(id=sheet.variant.id), "", "| quantity | what |", "| --- | --- |"]
    lines += [f"| `{q}` | {what} |" for q, what in ASKED]
    return "\n".join(lines) + "\n"


PREAMBLE = r"""%% Compile with lualatex (unicode-math and Latin Modern Math set the symbols).
\documentclass[10pt]{article}
\usepackage[a4paper,margin=1.8cm]{geometry}
\usepackage{amsmath}
\usepackage{unicode-math}
\setmathfont{Latin Modern Math}
\usepackage{array}
\setlength{\parindent}{0pt}
\setlength{\parskip}{0.4\baselineskip}
\pagestyle{empty}
\begin{document}
"""
_TEXT_SPECIALS = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "#": r"\#", "%": r"\%",
                  "_": r"\_", "^": r"\^{}", "~": r"\~{}", "-": "-{}"}


def name_latex(name):
    """A student's name (untrusted text) as LaTeX text: specials escaped, control characters dropped, letters kept
    in the text font (which has José's é and Ñ)."""
    return "".join(_TEXT_SPECIALS.get(c, c) for c in name if c.isprintable())


def _answers_latex(exercise):
    """The quantities of one exercise as a two-column table: the short name, what it is."""
    rows = [(q.partition(".")[2], what) for q, what in ASKED if q.startswith(exercise + ".")]
    body = [r"\begin{minipage}[t]{0.49\linewidth}\small",
            r"\begin{tabular}[t]{@{}>{\ttfamily}l >{\raggedright\arraybackslash}p{0.52\linewidth}@{}}",
            r"\multicolumn{2}{@{}l}{\texttt{%s.}\dots} \\[2pt]" % exercise]
    body += [r"%s & %s \\" % (text_latex(name), paragraph_latex(what)) for name, what in rows]
    return "\n".join(body + [r"\end{tabular}", r"\end{minipage}"])


def page_latex(sheet):
    """One sheet as a LaTeX page (no preamble): the tasks, then the quantities to answer, one exercise a column."""
    title, who, sections = _parts(sheet)
    body = [r"\section*{%s}" % text_latex(title)]
    if who:
        body.append(r"\textbf{Student: %s. Your code: \texttt{%s}.}" % (name_latex(sheet.student),
                                                                       name_latex(sheet.code)) + "\n")
    for heading, paragraphs in sections:
        body += [r"\subsection*{%s}" % text_latex(heading)] + [paragraph_latex(p) + "\n" for p in paragraphs]
    body += [r"\subsection*{Your answers}",
             r"Answer each quantity by its name (\texttt{exercise1.norm\_x}, or just \texttt{norm\_x}) in plain "
             r"text, e.g. \texttt{sqrt(2)}, \texttt{(1 + sqrt(2))/3} or \texttt{[1, -sqrt(2), 3]}; check one with "
             r"\texttt{derivations check -{}-variant %s QUANTITY ANSWER}." % sheet.variant.id + "\n",
             r"\renewcommand{\arraystretch}{1.2}",
             _answers_latex("exercise1") + "\\hfill\n" + _answers_latex("exercise2")]
    return "\n".join(body) + "\n"


def latex_document(sheets):
    """Sheets as one LaTeX document for lualatex, one page each (a student's own, or a whole class's)."""
    return PREAMBLE + "\n\\clearpage\n".join(page_latex(s) for s in sheets) + "\\end{document}\n"
