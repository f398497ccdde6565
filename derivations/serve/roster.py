"""The class roster: each student's code, the name attempts are stored under and, where given, their variant.

``derivations variants --roster NAMES.csv --out DIR`` writes ``DIR/roster.csv`` (``student, code, variant``, cells
through ``safe_cell``); a teacher's own file may leave out the variant. Comma, semicolon or tab, a byte-order mark
and CRLF line ends are read alike. Every problem is a one-line RosterError naming the row.
"""

import csv
import io
from dataclasses import dataclass

from ..answers.printable import printable
from ..answers.spreadsheet import Unreadable, typed, utf8_text
from ..sheet.variants import variant as variant_of

DELIMITERS = (",", ";", "\t")
REQUIRED = ("student", "code")
MOST = 100  # characters of a name or a code


class RosterError(ValueError):
    """A roster that cannot be used; the message is one line."""


@dataclass(frozen=True)
class Student:
    """Who a code belongs to; ``variant`` is None when the roster has no variant column (the page's is used)."""

    name: str
    variant: str | None


def read_roster(path):
    """{code: Student} from the roster file at ``path``; RosterError names what is wrong."""
    try:
        text = utf8_text(path)
    except Unreadable as error:
        raise RosterError(f"'{printable(path)}' {error}") from None
    return parse_roster(text)


def parse_roster(text):
    """{code: Student} from the roster's CSV text."""
    first = text.splitlines()[0] if text.strip() else ""
    delimiter = next((d for d in DELIMITERS if set(REQUIRED) <= set(_header(first, d))), None)
    if delimiter is None:
        raise RosterError(f"expected a header with the columns student, code (and variant); got '{printable(first)}'")
    try:
        rows = [row for row in csv.reader(io.StringIO(text, newline=""), delimiter=delimiter, strict=True) if row]
    except csv.Error as error:
        raise RosterError(f"not CSV: {error}") from None
    header = [cell.strip().lower() for cell in rows[0]]
    column = {name: header.index(name) for name in (*REQUIRED, "variant") if name in header}
    students, lines = {}, {}
    for line, row in enumerate(rows[1:], start=2):
        cells = {name: typed(row[i].strip()) if i < len(row) else "" for name, i in column.items()}
        code, name = cells["code"], cells["student"]
        if not code or not name:
            raise RosterError(f"row {line}: needs a student and a code")
        if len(code) > MOST or len(name) > MOST:
            raise RosterError(f"row {line}: a student or code longer than {MOST} characters")
        if code in students:
            raise RosterError(f"row {line}: the code of '{printable(name)}' is also row {lines[code]}'s")
        variant = cells.get("variant")
        if variant:
            try:
                variant_of(variant)
            except ValueError as error:
                raise RosterError(f"row {line}: {printable(error)}") from None
        students[code], lines[code] = Student(name, variant if "variant" in column else None), line
    if not students:
        raise RosterError("no students: the roster has a header and no rows")
    return students


def _header(line, delimiter):
    return [cell.strip().lower() for cell in next(csv.reader([line], delimiter=delimiter), [])]
