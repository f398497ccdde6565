"""CSV cells: formulas neutralised on the way out, read back as typed."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations.answers.spreadsheet import FORMULA_STARTS, Unreadable, safe_cell, typed, utf8_text


def test_formula_cells_are_quoted():
    assert safe_cell("=HYPERLINK(\"x\")") == "'=HYPERLINK(\"x\")"
    assert safe_cell("-√2") == "'-√2"
    assert safe_cell("+1") == "'+1"
    assert safe_cell("@SUM(A1)") == "'@SUM(A1)"
    assert safe_cell("\t=1") == "'\t=1"


def test_plain_cells_are_unchanged():
    assert safe_cell("sqrt(2)") == "sqrt(2)"
    assert safe_cell("") == ""
    assert typed("'quoted") == "'quoted"


def test_a_typed_apostrophe_survives():
    assert safe_cell("'=x") == "''=x"
    assert typed("''=x") == "'=x"


@given(st.text())
def test_typed_undoes_safe_cell(text):
    cell = safe_cell(text)
    assert typed(cell) == text
    assert not cell.startswith(FORMULA_STARTS)


def test_a_file_is_read_as_spreadsheets_save_it(tmp_path):
    path = tmp_path / "class.csv"
    path.write_bytes("\ufeffstudent,answer\r\nann,−√2\r\n".encode())
    assert utf8_text(path) == "student,answer\r\nann,−√2\r\n"
    path.write_bytes(b"student\n\xff\n")
    with pytest.raises(Unreadable, match="not UTF-8 text \\(byte 0xff at offset 8\\)"):
        utf8_text(path)
    with pytest.raises(Unreadable, match="cannot be read"):
        utf8_text(tmp_path / "missing.csv")
