"""The roster as spreadsheets write it: comma, semicolon or tab, a BOM, CRLF; every problem a one-line error."""

import pytest

from derivations.answers.spreadsheet import safe_cell
from derivations.serve.roster import RosterError, Student, parse_roster, read_roster


@pytest.mark.parametrize("delimiter", [",", ";", "\t"])
def test_each_delimiter_with_a_bom_and_crlf(tmp_path, delimiter):
    rows = [("student", "code", "variant"), ("Ada", "k3x9-7q", "2026-0"), (safe_cell("=Bo"), safe_cell("-c0de"), "")]
    path = tmp_path / "roster.csv"
    path.write_bytes(("\ufeff" + "\r\n".join(delimiter.join(r) for r in rows) + "\r\n").encode())
    assert read_roster(path) == {"k3x9-7q": Student("Ada", "2026-0"), "-c0de": Student("=Bo", "")}


def test_without_a_variant_column_the_variant_is_left_to_the_page():
    assert parse_roster("student,code\nAda,abc\n") == {"abc": Student("Ada", None)}


@pytest.mark.parametrize("text, message", [
    ("name,code\nAda,abc\n", "expected a header with the columns student, code"),
    ("student,code\n", "no students"),
    ("student,code\nAda,\n", "row 2: needs a student and a code"),
    ("student,code\nAda,abc\nBo,abc\n", "row 3: the code of 'Bo' is also row 2's"),
    ("student,code,variant\nAda,abc,7-x\n", "row 2: variant: expected an id"),
    ("student,code\n" + "A" * 101 + ",abc\n", "longer than 100 characters"),
    ("student\x1b[2J,code\n", "'student\\x1b[2J,code'"),
])
def test_a_bad_roster_is_one_line_naming_the_problem(text, message):
    with pytest.raises(RosterError) as error:
        parse_roster(text)
    assert message in str(error.value) and "\n" not in str(error.value)
