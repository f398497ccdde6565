"""The gradebook: a row per student, a column per known quantity answered, totals out of the quantities asked."""

import csv
import io
import subprocess
import sys

from derivations.answers.grade import KNOWN, grade, parse_submissions, read_fields, summary
from derivations.answers.gradebook import gradebook
from derivations.sheet.variants import variants

ROWS = [
    ("ann", "", "exercise1.norm_x", "sqrt(3)"),
    ("ann", "", "exercise1.norm_y", "sqrt(2)"),
    ("ann", "", "exercise1.norm_y", "sqrt(3)"),       # the latest answer counts
    ("ann", "", "exercise1.no_such", "1"),            # invalid, and no column
    ("bob", "", "exercise1.inner_xy", "1+sqrt(2)"),   # one of the three quantities
    ("bob", "", "exercise1.norm_x", "2"),
]


def _book(rows):
    text = io.StringIO()
    csv.writer(text, lineterminator="\n").writerows([("student", "variant", "quantity", "answer"), *rows])
    header, parsed = parse_submissions(text.getvalue())
    verdicts = grade(header, parsed, workers=1)
    return header, parsed, verdicts, gradebook(read_fields(header, parsed), verdicts, KNOWN)


def test_columns_are_the_known_quantities_answered_in_the_sheet_s_order():
    *_, book = _book(ROWS)
    assert book.quantities == ("exercise1.norm_x", "exercise1.norm_y", "exercise1.inner_xy")


def test_totals_are_out_of_the_quantities_asked_not_the_rows_sent():
    *_, book = _book(ROWS)
    ann, bob = book.rows
    assert (ann.student, ann.total, ann.out_of) == ("ann", 2, 3)
    assert ann.scores["exercise1.inner_xy"] == 0
    assert (bob.student, bob.total, bob.out_of) == ("bob", 1, 3)


def test_the_summary_prints_the_gradebook_s_totals():
    header, rows, verdicts, book = _book(ROWS)
    lines = summary(header, rows, verdicts, book).splitlines()
    assert "  ann: 2 / 3" in lines and "  bob: 1 / 3" in lines


def test_the_roots_are_not_asked_where_the_variant_s_ray_misses():
    miss = variants(1, 3, cases=["miss"])[0]
    secant = variants(1, 3, cases=["secant"])[0]
    rows = [("cy", miss.id, "exercise2.case", "miss"),
            ("di", secant.id, "exercise2.t_near", secant.answers["exercise2.t_near"])]
    *_, book = _book(rows)
    cy, di = book.rows
    assert cy.scores["exercise2.t_near"] is None and (cy.total, cy.out_of) == (1, 1)
    assert di.scores["exercise2.case"] == 0 and (di.total, di.out_of) == (1, 2)


def test_the_book_csv_has_a_row_per_student(tmp_path):
    *_, book = _book(ROWS + [("=evil()", "", "exercise1.norm_x", "sqrt(3)")])
    table = list(csv.reader(io.StringIO(book.csv())))
    assert table[0] == ["student", *book.quantities, "total", "out_of"]
    assert [row[0] for row in table[1:]] == ["ann", "bob", "'=evil()"]
    assert table[1][-2:] == ["2", "3"]


def test_the_grade_command_writes_the_gradebook(tmp_path):
    subs = tmp_path / "subs.csv"
    subs.write_text("student;variant;quantity;answer\r\nann;;cos_angle;(1+sqrt(2))/3\r\nann;;z;[1, 1, 1]\r\n",
                    encoding="utf-8-sig")
    done = subprocess.run([sys.executable, "-m", "derivations", "grade", str(subs), "--out", str(tmp_path / "r.csv"),
                           "--gradebook", str(tmp_path / "g.csv"), "--workers", "1"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    book = list(csv.reader(io.StringIO((tmp_path / "g.csv").read_text(encoding="utf-8"))))
    assert book == [["student", "exercise1.cos_angle", "exercise1.z", "total", "out_of"], ["ann", "1", "0", "1", "2"]]
    assert "ann: 1 / 2" in done.stdout


def test_the_summary_shows_a_name_s_control_characters_as_escapes():
    header, rows, verdicts, book = _book([("\x1b[2Jeve\u202e", "", "exercise1.norm_x", "sqrt(3)")])
    text = summary(header, rows, verdicts, book)
    assert "\x1b" not in text and "\u202e" not in text and "  \\x1b[2Jeve\\u202e: 1 / 1" in text
