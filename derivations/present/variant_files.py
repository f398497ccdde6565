"""Files for a set of variants: per variant a question sheet and a worked handout (Markdown, LaTeX); an answer key;
with a roster, a question sheet per student and ``roster.csv``; every sheet of the class in one LaTeX file."""

import csv
import json
from pathlib import Path

from ..answers.spreadsheet import safe_cell
from ..proof.printer import latex
from ..sheet import catalog
from . import handout as handouts
from . import questions as sheets
from .roster import roster_csv


def _derivations(variant):
    """The variant's worked derivation: exercise 1 at its numbers, exercise 2 in general, then at its numbers."""
    exercises = variant.exercises()
    return [exercises["exercise1"], catalog.derivation("exercise2"), exercises["exercise2"]]


def _preface(variant):
    """The variant's numbers and what exercise 2 asks with them, as statement paragraphs (ASCII text, $math$)."""
    v = {name: latex(getattr(variant, name)) for name in ("o", "d", "c", "r")}
    return [
        f"**Variant {variant.id}.** Exercise 1 is asked with your " + r"$\mathbf{x}$, $\mathbf{y}$ and "
        r"$\mathbf{A}$, given below. In exercise 2, after the general derivation, take the ray "
        r"$\gamma(t) = \mathbf{o} + t \mathbf{d}$ and the sphere with centre $\mathbf{c}$ and radius $r$, "
        "with your numbers",
        r"$\mathbf{o} = %s,\quad \mathbf{d} = %s,\quad \mathbf{c} = %s,\quad r = %s$"
        % (v["o"], v["d"], v["c"], v["r"]),
        r"and find the quadratic in $t$, its discriminant, $D^{2}$, the roots $t_{\mathrm{near}}$ and "
        r"$t_{\mathrm{far}}$ if the ray meets the sphere, and whether the ray is a secant, a tangent or misses it.",
    ]


def _subtitle(variant):
    return f"Variant {variant.id}: worked solutions with your numbers, every step decided exactly"


def handout(variant, proofs=False):
    """The worked derivation with the variant's numbers, as Markdown."""
    return handouts.markdown(_derivations(variant), proofs, subtitle=_subtitle(variant), preface=_preface(variant))


def handout_latex(variant, proofs=False):
    """The worked derivation with the variant's numbers, as a LaTeX document for lualatex."""
    return handouts.latex_document(_derivations(variant), proofs, subtitle=_subtitle(variant),
                                   preface=_preface(variant))


def write_variants(found, seed, directory, roster=None):
    """Write ``ID.md`` and ``ID.tex`` (the worked handout) per variant, ``answer_key.json`` / ``.csv`` and
    ``questions.tex`` (every sheet, one a page). Without a roster: ``ID-questions.md`` / ``.tex`` per variant.
    With ``roster`` (Entries): ``student-NNN-questions.md`` / ``.tex`` per student, with their name and code,
    and ``roster.csv``."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    for v in found:
        (out / f"{v.id}.md").write_text(handout(v), encoding="utf-8")
        (out / f"{v.id}.tex").write_text(handout_latex(v), encoding="utf-8")
    if roster is None:
        named = [(f"{v.id}-questions", sheets.Sheet(v)) for v in found]
    else:
        named = [(f"student-{k:03d}-{e.variant.id}-questions", sheets.Sheet(e.variant, e.student, e.code))
                 for k, e in enumerate(roster, 1)]
        (out / "roster.csv").write_text(roster_csv(roster), encoding="utf-8")
    for name, sheet in named:
        (out / f"{name}.md").write_text(sheets.markdown(sheet), encoding="utf-8")
        (out / f"{name}.tex").write_text(sheets.latex_document([sheet]), encoding="utf-8")
    (out / "questions.tex").write_text(sheets.latex_document([sheet for _, sheet in named]), encoding="utf-8")
    key = {"seed": seed, "variants": [v.to_json() for v in found]}
    (out / "answer_key.json").write_text(json.dumps(key, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    with open(out / "answer_key.csv", "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(["variant", "quantity", "answer"])
        writer.writerows([v.id, q, safe_cell(a)] for v in found for q, a in v.answers.items())
    return out
