"""Attempts out as CSV in the grading format: ``derivations grade`` reads the export as a class's submissions.

Columns ``student, variant, quantity, answer`` first (what ``grade`` reads), then what the page said: ``verdict,
code, score, when`` (UTC, ISO 8601), ``verified`` (1 when a roster code vouched for the student) and ``working``
(the student's working as typed, empty when there was none: ``grade`` checks it line by line). Oldest first,
as ``grade`` takes a student's later answer as their latest; UTF-8 with a byte-order mark, so that a spreadsheet
shows √ as √. Every cell goes through ``safe_cell``: a student's ``=HYPERLINK(…)`` is text to a spreadsheet, and
``grade`` reads ``'-√2`` back as ``-√2``.
"""

import csv
import io
import time

from ..answers.spreadsheet import safe_cell

COLUMNS = ("student", "variant", "quantity", "answer", "verdict", "code", "score", "when", "verified", "working")


def lines(attempts):
    """The CSV text of ``attempts`` (dicts as the store gives them), one line at a time, the header first."""
    yield "\ufeff" + _line(COLUMNS)
    for row in attempts:
        score = "" if row["score"] is None else f"{row['score']:g}"
        when = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(row["at"]))
        yield _line((row["student"], row["variant"], row["quantity"], row["answer"], row["verdict"], row["code"],
                     score, when, str(row["verified"]), row["working"] or ""))


def _line(cells):
    out = io.StringIO()
    csv.writer(out, lineterminator="\r\n").writerow(safe_cell(cell) for cell in cells)
    return out.getvalue()
