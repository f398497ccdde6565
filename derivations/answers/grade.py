"""Grading a class from one CSV: every row judged (in parallel), error carried forward, scores, a summary.

Columns in: ``student, variant, quantity, answer`` (variant empty = the sheet), separated by commas,
semicolons or tabs as spreadsheets write them, a byte-order mark and CRLF line ends accepted; a quantity may be
its short name (``cos_angle``) where that names one. Out: the same rows, in order, with ``verdict, code, score,
feedback``, every cell written through ``safe_cell``. An optional ``working`` column holds a student's working,
checked line by line as ``derivations working`` checks it (in the row's quantity's names and variant, its last line
to reach the quantity's value); its per-line summary follows the answer's feedback, and the score stays the
answer's. The CSV's text is untrusted: answers go only through the package's own parser, each row within the
per-answer time limit of ``check``, each working's line within the checker's.
"""

import csv
import io
import multiprocessing
import os
from collections import Counter, defaultdict
from dataclasses import replace

from . import check, names
from .carried import carried_forward, depends_on
from .gradebook import gradebook as gradebook_of
from .limits import DEFAULT
from .printable import printable
from .spreadsheet import Unreadable, safe_cell, typed, utf8_text
from .variant import CASE
from .verdict import SCORES, Verdict
from .working import check_working, working_for

COLUMNS = ("student", "variant", "quantity", "answer")
DELIMITERS = (",", ";", "\t")
ADDED = ("verdict", "code", "score", "feedback")
WORKING = "working"  # the optional column of a student's working
MOST_FIELD = 1_000_000  # characters of one CSV field; a longer answer is one row's problem (Limits.length)


class MalformedFile(ValueError):
    """The submissions file cannot be read as the expected CSV; the message is one line naming the problem."""


def read_submissions(path, columns=COLUMNS):
    """(header, rows) of a submissions CSV (or any CSV with these ``columns``); MalformedFile when it is not UTF-8,
    not CSV or lacks a column."""
    name = os.path.basename(str(path))
    try:
        text = utf8_text(path)
    except Unreadable as error:
        raise MalformedFile(f"{name}: {error}") from None
    return parse_submissions(text, name, columns)


def parse_submissions(text, name="submissions", columns=COLUMNS):
    """(header, rows) of CSV text, its delimiter sniffed from the header; blank lines skipped, other rows as read."""
    if "\x00" in text:
        raise MalformedFile(f"{name}: not CSV text (a NUL byte at offset {text.index(chr(0))})")
    text = text.removeprefix("\ufeff")
    csv.field_size_limit(MOST_FIELD)
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter(text, columns), strict=True)
    try:
        lines = [row for row in reader if row]
    except csv.Error as error:
        raise MalformedFile(f"{name}: not CSV at line {reader.line_num}: {error}") from None
    if not lines:
        raise MalformedFile(f"{name}: empty; expected a header row {','.join(columns)}")
    header = [h.strip() for h in lines[0]]
    missing = [c for c in columns if c not in header]
    if missing:
        raise MalformedFile(f"{name}: missing column(s) {', '.join(missing)}; expected the columns "
                            f"{', '.join(columns)} separated by commas, semicolons or tabs; the header is "
                            f"{_shown(lines[0])}")
    return header, lines[1:]


def _shown(header):
    """A header row for a message: every cell, each at most 100 characters."""
    return ", ".join(repr(h if len(h) <= 100 else h[:100] + "…") for h in header)


def delimiter(text, columns=COLUMNS):
    """The delimiter (comma, semicolon or tab) whose split of the first line holds every column; else the one
    splitting it into the most cells, so the message about a missing column shows the header as split."""
    first = next((line for line in text.splitlines() if line.strip()), "")

    def cells(d):
        return [c.strip() for c in next(csv.reader([first], delimiter=d), [])]

    found = [d for d in DELIMITERS if all(c in cells(d) for c in columns)]
    return found[0] if found else max(DELIMITERS, key=lambda d: len(cells(d)))


KNOWN = tuple(names()) + (CASE,)


def full_name(quantity, known=KNOWN):
    """(the full quantity name, a reason it is not one or None): ``cos_angle`` → ``exercise1.cos_angle`` when
    exactly one known quantity has that short name; an ambiguous short name names every candidate."""
    if "." in quantity:
        return quantity, None
    found = [q for q in known if q.partition(".")[2] == quantity]
    if len(found) > 1:
        return quantity, f"the quantity {quantity!r} is ambiguous: write {' or '.join(found)}"
    return (found[0], None) if found else (quantity, None)


def _cell(header, row, column):
    index = header.index(column)
    return row[index] if index < len(row) else ""


def _fields(header, row):
    """(student, variant, quantity, answer) of a row, and a reason it cannot be judged (or None); student and
    answer as typed (a spreadsheet's guarding apostrophe off), quantity by its full name."""
    student, variant, quantity, answer = (typed(_cell(header, row, c)) for c in COLUMNS)
    if len(row) != len(header):
        return (student, variant, quantity, answer), (f"this row has {len(row)} fields and the header {len(header)} "
                                                      "(an answer with a comma must be quoted)")
    if not quantity.strip():
        return (student, variant, quantity, answer), "no quantity given"
    quantity, ambiguous = full_name(quantity.strip())
    if ambiguous:
        return (student, variant, quantity, answer), ambiguous
    if not answer.strip():
        return (student, variant, quantity, answer), "the answer is empty"
    return (student.strip(), variant.strip(), quantity, answer), None


def _judge(task):
    """One row's Verdict (runs in a worker): check against the sheet or the variant, never raising."""
    quantity, answer, variant, limits = task
    try:
        return check(quantity, answer, variant=variant or None, limits=limits)
    except ValueError as error:  # an unknown quantity of the sheet
        return Verdict.of("invalid", str(error), method="quantity")
    except Exception as error:  # noqa: BLE001 - one row must never stop a class's grading
        return Verdict.of("invalid", f"the answer could not be checked ({type(error).__name__})",
                          method=f"internal error: {type(error).__name__}: {str(error)[:200]}")


def _carry(task):
    """One row's carried-forward Verdict or None (runs in a worker)."""
    quantity, answer, earlier, variant, limits = task
    try:
        return carried_forward(quantity, answer, earlier, variant=variant or None, limits=limits)
    except Exception:  # noqa: BLE001 - no credit carried forward is the safe outcome
        return None


def _scored(verdict, quantity, scores):
    table = {**SCORES, **scores.get("*", {}), **scores.get(quantity, {})}
    return replace(verdict, score=float(table.get(verdict.code, 0.0)))


def check_scores(scores):
    """A per-quantity score table {quantity or '*': {code: score}}; ValueError names a bad entry."""
    from .verdict import CODES

    if not isinstance(scores, dict):
        raise ValueError("scores: expected {quantity or '*': {code: score in [0, 1]}}")
    for quantity, table in scores.items():
        if not isinstance(table, dict):
            raise ValueError(f"scores: {quantity!r} must map codes to scores, got {table!r}")
        for code, score in table.items():
            if code not in CODES:
                raise ValueError(f"scores: unknown code {code!r} for {quantity!r}; codes: {', '.join(CODES)}")
            if isinstance(score, bool) or not isinstance(score, (int, float)) or not 0 <= score <= 1:
                raise ValueError(f"scores: {quantity!r} {code!r} must be a number in [0, 1], got {score!r}")
    return scores


def _map(function, tasks, workers, progress):
    """function over tasks in order, on ``workers`` processes (1: in this process), ticking ``progress``."""
    if workers == 1 or len(tasks) < 2:
        for task in tasks:
            yield function(task)
            progress(1)
        return
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        for result in pool.imap(function, tasks, chunksize=max(1, min(16, len(tasks) // (4 * workers)))):
            yield result
            progress(1)


def grade(header, rows, *, workers=None, scores=None, limits=DEFAULT, progress=None):
    """A Verdict per row, in order: invalid rows with the reason, then error carried forward within each student,
    then (with a ``working`` column) each working's summary after its row's feedback.

    Each distinct (quantity, answer, variant) is judged once, on ``workers`` processes (default: every core),
    a variant's rows in the same chunk so that each worker builds only the variants it judges.
    """
    scores = check_scores(scores or {})
    workers = workers or os.cpu_count() or 1
    progress = progress or (lambda n: None)
    fields = [_fields(header, row) for row in rows]
    verdicts = [None if reason is None else Verdict.of("invalid", reason, method="row") for _, reason in fields]
    todo = [i for i, v in enumerate(verdicts) if v is None]
    distinct = list(dict.fromkeys((fields[i][0][2], fields[i][0][3], fields[i][0][1], limits) for i in todo))
    distinct.sort(key=lambda task: task[2])  # one variant's rows together: a worker builds the variants it judges
    judged = dict(zip(distinct, _map(_judge, distinct, workers, progress)))
    for i in todo:
        verdicts[i] = judged[(fields[i][0][2], fields[i][0][3], fields[i][0][1], limits)]
    progress(len(rows) - len(distinct))
    carry = _carry_tasks(fields, verdicts, limits)
    for i, found in zip(carry, _map(_carry, list(carry.values()), workers, lambda n: None)):
        if found is not None:
            verdicts[i] = found
    scored = [_scored(v, f[0][2].strip(), scores) for v, f in zip(verdicts, fields)]
    return _with_workings(header, rows, fields, scored, workers)


def _carry_tasks(fields, verdicts, limits):
    """{row: task} for every incorrect row with an earlier wrong answer, by the same student, that it can follow."""
    latest_wrong = defaultdict(dict)  # (student, variant) -> {quantity: answer text}
    tasks = {}
    for i, (((student, variant, quantity, answer), _), verdict) in enumerate(zip(fields, verdicts)):
        key = (student, variant)
        if verdict.verdict == "incorrect":
            earlier = {q: latest_wrong[key][q] for q in depends_on(quantity) if q in latest_wrong[key]}
            if earlier:
                tasks[i] = (quantity, answer, earlier, variant, limits)
        if verdict.verdict == "incorrect":
            latest_wrong[key][quantity] = answer
        elif verdict.verdict == "correct":
            latest_wrong[key].pop(quantity, None)
    return tasks


def _work(task):
    """One working's per-line summary (runs in a worker): checked in its quantity's names, never raising."""
    quantity, text, variant = task
    try:
        if quantity == CASE:  # a word, with no value for the last line to reach
            found = check_working(text, exercise="exercise2", variant=variant or None)
        else:
            found = working_for(quantity, text, variant=variant or None)
        return found.summary()
    except ValueError as error:
        return f"working: not checked ({str(error)[:200]})"
    except Exception as error:  # noqa: BLE001 - one row must never stop a class's grading
        return f"working: not checked (internal error: {type(error).__name__})"


def _with_workings(header, rows, fields, verdicts, workers):
    """The verdicts, each row's working summary after its feedback where the row has a working and a quantity."""
    if WORKING not in header:
        return verdicts
    tasks = {}
    for i, (row, ((_, variant, quantity, _), reason), verdict) in enumerate(zip(rows, fields, verdicts)):
        text = typed(_cell(header, row, WORKING))
        if reason is None and verdict.method != "quantity" and text.strip():
            tasks[i] = (quantity, text, variant)
    distinct = sorted(dict.fromkeys(tasks.values()), key=lambda task: task[2])  # a variant's workings together
    summaries = dict(zip(distinct, _map(_work, distinct, workers, lambda n: None)))
    return [replace(v, feedback=f"{v.feedback} {summaries[tasks[i]]}") if i in tasks else v
            for i, v in enumerate(verdicts)]


def results_csv(header, rows, verdicts):
    """RESULTS.csv text: each input row (padded to the header) with verdict, code, score and feedback, every cell
    as typed, through ``safe_cell`` (a typed ``=…`` or ``-√2`` is text to a spreadsheet)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([safe_cell(typed(h)) for h in header] + list(ADDED))
    for row, v in zip(rows, verdicts):
        cells = [safe_cell(typed(c)) for c in (row + [""] * len(header))[:len(header)]]
        writer.writerow(cells + [v.verdict, v.code, f"{v.score:g}", safe_cell(v.feedback)])
    return out.getvalue()


def summary(header, rows, verdicts, book):
    """Per quantity, how many rows got each code (STACK's answer notes); per student, the gradebook's total out of
    the quantities asked. Names and quantities are cut to 40 characters and shown through ``printable``, so a
    typed escape sequence cannot drive the teacher's terminal."""
    by_quantity = defaultdict(Counter)
    for (fields, _), v in zip((_fields(header, row) for row in rows), verdicts):
        by_quantity[fields[2].strip() or "(none)"][v.code] += 1
    lines = ["rows by quantity and code:"]
    for quantity, codes in by_quantity.items():
        lines.append(f"  {printable(quantity[:40])}: " + ", ".join(f"{code} {n}" for code, n in codes.most_common()))
    lines.append(f"total per student (latest answer to each of the {len(book.quantities)} quantities graded):")
    lines.extend(f"  {printable(row.student[:40]) or '(no name)'}: {row.total:g} / {row.out_of}" for row in book.rows)
    return "\n".join(lines)


def read_fields(header, rows):
    """Each row's (student, variant, full quantity, answer) and the reason it cannot be judged, or None."""
    return [_fields(header, row) for row in rows]


def gradebook(header, rows, verdicts):
    """The class's Gradebook (``answers.gradebook``) of these rows and their verdicts, a column per known quantity."""
    return gradebook_of(read_fields(header, rows), verdicts, KNOWN)
