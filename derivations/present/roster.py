"""A class's roster: each student named in a CSV gets a variant, in order, and a fresh code nobody can guess.

``roster.csv`` has the columns ``student, code, variant`` (every cell through ``safe_cell``): the file
``derivations serve --roster`` reads to know who is answering. Codes are 8 characters from an alphabet with no
look-alikes (no 0/O, 1/I/L), drawn by ``secrets``: 31⁸ ≈ 8.5 · 10¹¹ of them.
"""

import csv
import io
import os
import secrets
from dataclasses import dataclass

from ..answers.grade import MalformedFile, read_submissions
from ..answers.printable import printable
from ..answers.spreadsheet import safe_cell, typed

ALPHABET = "ABCDEFGHJKMNPQRSTUVWXYZ23456789"
MOST_NAME = 100  # characters: what the page's roster reader takes
LENGTH = 8


@dataclass(frozen=True)
class Entry:
    """One student of the roster: name, code and variant."""

    student: str
    code: str
    variant: object


def read_names(path):
    """The non-blank names in the ``student`` column of a CSV (comma, semicolon or tab; BOM and CRLF accepted), each
    at most MOST_NAME characters."""
    header, rows = read_submissions(path, columns=("student",))
    column, file = header.index("student"), os.path.basename(str(path))
    names = [typed(row[column]).strip() for row in rows if column < len(row)]
    names = [name for name in names if name]
    if not names:
        raise MalformedFile(f"{file}: no names in its student column")
    long = next((name for name in names if len(name) > MOST_NAME), None)
    if long is not None:
        raise MalformedFile(f"{file}: a name longer than {MOST_NAME} characters: {printable(long[:40])}…")
    return names


def new_code():
    """A fresh code: LENGTH characters of ALPHABET from the operating system's secure random source."""
    return "".join(secrets.choice(ALPHABET) for _ in range(LENGTH))


def assign(names, found):
    """An Entry per name, in order: the k-th student gets the k-th variant (round again when there are fewer)."""
    codes = []
    while len(codes) < len(names):
        code = new_code()
        codes += [] if code in codes else [code]
    return [Entry(name, code, found[k % len(found)]) for k, (name, code) in enumerate(zip(names, codes))]


def roster_csv(entries):
    """roster.csv text: ``student, code, variant``, one row per student, every cell through ``safe_cell``."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["student", "code", "variant"])
    writer.writerows([safe_cell(e.student), e.code, e.variant.id] for e in entries)
    return out.getvalue()
