"""The handout, as Markdown or as a LaTeX document for lualatex: title, problems, numbered steps, results, notes.

Each step shows its claim in the sheet's notation and its reason in words; how each step was decided goes to an
appendix (or, with ``proofs=True``, under each step).
"""

import re
import unicodedata

import sympy as sp

from ..proof.printer import latex, width
from .statement import SUBTITLE, TITLE, statement

__all__ = ["SUBTITLE", "TITLE", "latex_document", "markdown", "paragraph_latex", "statement", "text_latex"]

VERDICT = {True: "verified", False: "NOT verified"}


def _result_forms(result):
    """The sheet's form of a result, then its value when the form names vectors and the value is short."""
    forms = [result.display]
    if sp.sympify(result.display).atoms(sp.MatrixSymbol) and width(result.value) <= 40:
        forms.append(result.value)
    return forms


def _result_latex(result):
    return " = ".join(latex(e) for e in _result_forms(result))


def _numbered(derivations):
    """(derivation, [(number, step, decision)]) with steps numbered through the whole handout."""
    number, out = 0, []
    for d in derivations:
        rows = []
        for step, decision in zip(d.steps, d.decisions):
            number += 1
            rows.append((number, step, decision))
        out.append((d, rows))
    return out


def _summary(derivations):
    decided = [dec.verified for d in derivations for dec in d.decisions]
    return f"{sum(decided)} of {len(decided)} steps verified."


# --- Markdown -------------------------------------------------------------------------------------------------

def _cell(tex):
    """Inline math that survives a Markdown table cell: a bare | would end the cell."""
    return "$%s$" % tex.replace("|", r"\vert ")


def markdown(derivations, proofs=False):
    """The handout in Markdown with $…$ math (Jupyter, GitHub, MyST)."""
    lines = [f"# {TITLE}", "", f"*{SUBTITLE}: {_summary(derivations)}*", ""]
    for d, rows in _numbered(derivations):
        lines += [f"## {d.title}", ""]
        problem = statement(d)
        if problem:
            lines += ["### Problem", ""] + [line for p in problem for line in (p, "")]
        lines += ["### Solution", ""]
        for number, step, decision in rows:
            mark = "" if decision.verified else " **(NOT verified)**"
            lines += [f"**{number}. {step.title}** — {step.reason}.{mark}", "", f"$${step.latex()}$$", ""]
            lines += [f"*Decided by {decision.method}.*", ""] if proofs else []
        if d.results:
            lines += ["### Results", "", "| result | value |", "| --- | --- |"]
            lines += [f"| `{name}` | {_cell(_result_latex(r))} |" for name, r in d.results.items()] + [""]
        if d.notes:
            lines += ["### Notes", ""] + [f"- {note}" for note in d.notes] + [""]
    if not proofs:
        lines += ["## Appendix: how each step was decided", "", "| step | id | decided by |", "| --- | --- | --- |"]
        lines += [f"| {number} | `{step.id}` | {VERDICT[decision.verified]}: {decision.method} |"
                  for _, rows in _numbered(derivations) for number, step, decision in rows]
    return "\n".join(lines).rstrip() + "\n"


# --- LaTeX ----------------------------------------------------------------------------------------------------

PREAMBLE = r"""%% Compile with lualatex (unicode-math and Latin Modern Math set the symbols).
\documentclass[11pt]{article}
\usepackage[a4paper,margin=2.4cm]{geometry}
\usepackage{amsmath}
\usepackage{unicode-math}
\setmathfont{Latin Modern Math}
\usepackage{graphicx}
\usepackage{array,longtable}
\usepackage[hidelinks]{hyperref}
%% A display as wide as it is, or shrunk to the line when it is wider.
\newcommand{\fitted}[1]{\resizebox{\ifdim\width>\linewidth\linewidth\else\width\fi}{!}{#1}}
\setlength{\parindent}{0pt}
\setlength{\parskip}{0.5\baselineskip}
\title{%s}
\author{%s}
\date{%s}
\begin{document}
\maketitle
"""

_SPECIALS = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "#": r"\#", "%": r"\%",
             "_": r"\_", "^": r"\^{}", "~": r"\~{}"}
# Characters the text font lacks, as math (unicode-math takes ⟨ ‖ √ ≥ θ … from Latin Modern Math).
_IN_MATH = {"₁": "_{1}", "₂": "_{2}", "₃": "_{3}", "²": "^{2}", "³": "^{3}", "ᵀ": r"^{\mathsf{T}}", "′": r"{}^{\prime}",
            "\3": r"{}^{\prime 2}",
            "·": r"\cdot", "−": "-"}
_TEXT_OK = set("–—…‘’“”éöüèàç")
_ACCENTED = re.compile("([A-Za-z])\u0302")
# √x, √⟨u, v⟩ and √(…) in text, innermost first, as \sqrt{…} (a bare √ glyph sits below the line).
_ROOT_ARGUMENTS = (re.compile(r"√(\w+|⟨[^⟨⟩√]*⟩)"), re.compile(r"√\(([^()√]*)\)"))


def text_latex(text):
    """Plain Unicode text (a step's reason, a note) as LaTeX: specials escaped, symbols set in math mode."""
    out = []
    marked = _ACCENTED.sub(lambda m: "\0%s\0" % m.group(1), unicodedata.normalize("NFD", text))
    text = unicodedata.normalize("NFC", marked)
    text = text.replace("′²", "\3")
    for pattern in _ROOT_ARGUMENTS:
        while pattern.search(text):
            text = pattern.sub(lambda m: "\1%s\2" % m.group(1), text)
    hat = False
    for char in text:
        if char == "\0":
            out.append(r"\ensuremath{\hat{" if not hat else "}}")
            hat = not hat
        elif char in "\1\2":
            out.append(r"\ensuremath{\sqrt{" if char == "\1" else "}}")
        elif char in _SPECIALS:
            out.append(_SPECIALS[char])
        elif char in _IN_MATH:
            out.append(r"\ensuremath{%s}" % _IN_MATH[char])
        elif ord(char) > 0x7E and char not in _TEXT_OK:
            out.append(r"\ensuremath{%s}" % char)
        else:
            out.append(char)
    return "".join(out)


def paragraph_latex(paragraph):
    """A statement paragraph (ASCII text, **bold**, $math$) as LaTeX."""
    parts = re.split(r"(\$[^$]*\$)", paragraph)
    out = []
    for part in parts:
        if part.startswith("$"):
            out.append(part)
        else:
            out.append(re.sub(r"\*\*(.*?)\*\*", lambda m: r"\textbf{%s}" % m.group(1), text_latex(part)))
    return "".join(out)


def _breakable(name):
    """An identifier that may break after its underscores in a narrow column."""
    return text_latex(name).replace(r"\_", r"\_\allowbreak{}")


def _display(tex):
    """Display math that never runs over the margin: shrunk to the line width only when it is wider."""
    return "\\[\n\\fitted{$\\displaystyle %s$}\n\\]" % tex


def latex_document(derivations, proofs=False):
    """The handout as a LaTeX document; it compiles with lualatex with no error, missing glyph or overfull line."""
    body = [PREAMBLE % (TITLE.replace("ray-sphere", "ray--sphere"), SUBTITLE, text_latex(_summary(derivations)))]
    for d, rows in _numbered(derivations):
        body.append(r"\section{%s}" % text_latex(d.title))
        problem = statement(d)
        if problem:
            body += [r"\subsection*{Problem}"] + [paragraph_latex(p) + "\n" for p in problem]
        body.append(r"\subsection*{Solution}")
        body.append(r"\begin{enumerate}\setcounter{enumi}{%d}" % (rows[0][0] - 1))
        for _, step, decision in rows:
            mark = "" if decision.verified else r" \textbf{(NOT verified)}"
            body.append(r"\item \textbf{%s} --- %s.%s" % (text_latex(step.title), text_latex(step.reason), mark))
            body.append(_display(step.latex()))
            if proofs:
                body.append(r"\emph{Decided by %s.}" % text_latex(decision.method))
        body.append(r"\end{enumerate}")
        if d.results:
            body.append(r"\subsection*{Results}")
            body.append(r"\begin{longtable}{@{}>{\ttfamily}l l@{}}")
            body += [r"%s & $\displaystyle %s$ \\[4pt]" % (text_latex(name), _result_latex(r))
                     for name, r in d.results.items()]
            body.append(r"\end{longtable}")
        if d.notes:
            body.append(r"\subsection*{Notes}")
            body.append(r"\begin{itemize}" + "\n".join(r"\item %s" % text_latex(n) for n in d.notes) + r"\end{itemize}")
    if not proofs:
        body.append(r"\appendix")
        body.append(r"\section{How each step was decided}")
        body.append(r"\begin{longtable}{@{}r >{\ttfamily\raggedright}p{0.36\linewidth} >{\raggedright\arraybackslash}"
                    r"p{0.5\linewidth}@{}}")
        body.append(r"\hline step & id & decided by \\ \hline \endhead")
        body += [r"%d & %s & %s: %s \\" % (number, _breakable(step.id), VERDICT[decision.verified],
                                           text_latex(decision.method))
                 for _, rows in _numbered(derivations) for number, step, decision in rows]
        body.append(r"\hline")
        body.append(r"\end{longtable}")
    return "\n".join(body) + "\n\\end{document}\n"
