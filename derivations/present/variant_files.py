"""Files for a set of variants: per variant a question sheet and a worked handout (Markdown, LaTeX); an answer key."""

import csv
import json
from pathlib import Path

from ..proof.printer import latex
from ..sheet import catalog
from . import handout as handouts


def _derivations(variant):
    """The variant's worked derivation: exercise 1 at its numbers, exercise 2 in general, then at its numbers."""
    exercises = variant.exercises()
    return [exercises["exercise1"], catalog.derivation("exercise2"), exercises["exercise2"]]


def _numbers(variant):
    return "\n".join(f"- ${name}$ = `{text}`" for name, text in variant.parameters.items())


def questions(variant):
    """The student's question sheet: their numbers and the quantities to answer, no answers."""
    asked = "\n".join(f"- `{q}`" for q in variant.quantities())
    return (f"# Assignment 1, variant {variant.id}\n\nYour numbers:\n\n{_numbers(variant)}\n\n"
            f"Answer each of these (check one with `derivations check --variant {variant.id} QUANTITY ANSWER`):"
            f"\n\n{asked}\n")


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
        r"$t_{\mathrm{far}}$, and whether the ray is a secant, a tangent or misses the sphere.",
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


def write_variants(found, seed, directory):
    """Write ``ID-questions.md``, ``ID.md`` and ``ID.tex`` per variant, and ``answer_key.json`` / ``.csv``."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    for v in found:
        (out / f"{v.id}-questions.md").write_text(questions(v), encoding="utf-8")
        (out / f"{v.id}.md").write_text(handout(v), encoding="utf-8")
        (out / f"{v.id}.tex").write_text(handout_latex(v), encoding="utf-8")
    key = {"seed": seed, "variants": [v.to_json() for v in found]}
    (out / "answer_key.json").write_text(json.dumps(key, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    with open(out / "answer_key.csv", "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(["variant", "quantity", "answer"])
        writer.writerows([v.id, q, a] for v in found for q, a in v.answers.items())
    return out
