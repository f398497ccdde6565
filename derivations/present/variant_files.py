"""Files for a set of variants: per variant a question sheet and a worked handout (Markdown, LaTeX); an answer key."""

import csv
import json
from pathlib import Path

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


def handout(variant):
    """The worked derivation with the variant's numbers, as Markdown."""
    return (f"**Variant {variant.id}**: worked solution with these numbers\n\n{_numbers(variant)}\n\n"
            + handouts.markdown(_derivations(variant)))


def write_variants(found, seed, directory):
    """Write ``ID-questions.md``, ``ID.md`` and ``ID.tex`` per variant, and ``answer_key.json`` / ``.csv``."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    for v in found:
        (out / f"{v.id}-questions.md").write_text(questions(v), encoding="utf-8")
        (out / f"{v.id}.md").write_text(handout(v), encoding="utf-8")
        (out / f"{v.id}.tex").write_text(handouts.latex_document(_derivations(v)), encoding="utf-8")
    key = {"seed": seed, "variants": [v.to_json() for v in found]}
    (out / "answer_key.json").write_text(json.dumps(key, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    with open(out / "answer_key.csv", "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(["variant", "quantity", "answer"])
        writer.writerows([v.id, q, a] for v in found for q, a in v.answers.items())
    return out
