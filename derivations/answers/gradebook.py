"""A class's gradebook: one row per student, one column per quantity graded, the total out of the quantities asked.

A quantity is a column when some row answers it and it is known (an unknown one stays an invalid row of the
results, not a column). A cell is the score of the student's latest answer to it, 0 where there is none; a
quantity the student's sheet does not ask is blank and not counted: the case on the sheet's own ray (it has no
numbers), the roots where the variant's ray misses the sphere.
"""

import csv
import io
from dataclasses import dataclass

from ..sheet.variants import variant as find_variant
from .spreadsheet import safe_cell
from .variant import CASE

ROOTS = ("exercise2.t_near", "exercise2.t_far")


@dataclass(frozen=True)
class Row:
    """One student's line: the score per quantity (None where not asked), the total and what it is out of."""

    student: str
    scores: dict
    total: float
    out_of: int


@dataclass(frozen=True)
class Gradebook:
    """The quantities graded, in the sheet's order, and a Row per student, in the order they first appear."""

    quantities: tuple
    rows: tuple

    def csv(self):
        """BOOK.csv text: ``student``, a column per quantity, ``total``, ``out_of``; names through ``safe_cell``."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["student", *self.quantities, "total", "out_of"])
        for row in self.rows:
            cells = ["" if row.scores[q] is None else f"{row.scores[q]:g}" for q in self.quantities]
            writer.writerow([safe_cell(row.student), *cells, f"{row.total:g}", row.out_of])
        return out.getvalue()


def not_asked(variant_id):
    """The quantities a sheet does not ask: the case for the sheet's own ray, the roots when a variant's ray misses."""
    if not variant_id:
        return {CASE}
    try:
        found = find_variant(variant_id)
    except ValueError:  # an unknown id: its rows are invalid, and every quantity counts
        return set()
    return set(ROOTS) if found.case == "miss" else set()


def gradebook(fields, verdicts, known):
    """The Gradebook of graded rows: ``fields`` as ``grade.read_fields`` gives them, a Verdict per row, ``known`` the
    quantities that can be columns, in the order they are shown."""
    latest, variant_of = {}, {}
    for ((student, variant, quantity, _), _), verdict in zip(fields, verdicts):
        student = student.strip()
        variant_of[student] = variant.strip()
        if quantity in known:
            latest[(student, quantity)] = verdict.score
    answered = {q for _, q in latest}
    quantities = tuple(q for q in known if q in answered)
    rows = []
    for student, variant in variant_of.items():
        skipped = not_asked(variant)
        scores = {q: None if q in skipped else latest.get((student, q), 0.0) for q in quantities}
        asked = [s for s in scores.values() if s is not None]
        rows.append(Row(student, scores, sum(asked), len(asked)))
    return Gradebook(quantities, tuple(rows))
