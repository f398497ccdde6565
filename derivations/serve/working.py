"""The practice page's working box: a student's lines read as they type, and checked line by line with the answer.

The field is bounded as the checker bounds it: at most LINES non-blank lines of at most LENGTH characters each
(``bad`` says which line is over, for a 422). A working is checked in its exercise's names, its last line to reach
the quantity's value (``exercise2.case``, a word, has no value to reach: its working is checked alone). A check
with a working costs the checks' rate limits one more request per started 10 lines (``cost``): each line is a
guarded worker's job of up to ``LIMITS.seconds``.
"""

import hashlib
import math

from ..answers.variant import CASE
from ..answers.working import LIMITS, LINES, check_working, preview, working_for

LENGTH = LIMITS.length
LINES_A_CHECK = 10  # lines of a working that cost one more check


def rows(text):
    """The non-blank lines of a working, as the checker numbers them."""
    return [row for row in text.splitlines() if row.strip()]


def bad(text):
    """Why ``text`` is beyond the working's bounds (a message naming the field and the line), or None."""
    found = rows(text)
    if len(found) > LINES:
        return f"working: at most {LINES} lines (blank lines aside), got {len(found)}"
    for number, row in enumerate(found, 1):
        if len(row) > LENGTH:
            return f"working: line {number} has {len(row)} characters, at most {LENGTH} a line"
    return None


def cost(text):
    """The checks a working adds to its answer's: one per started LINES_A_CHECK non-blank lines, 0 without one."""
    return math.ceil(len(rows(text)) / LINES_A_CHECK)


def digest(text):
    """A short key for a working (up to 64 KiB of text) in the server's bounded memories; "" without one."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest() if text else ""


def exercise(quantity):
    """The exercise whose names a working for ``quantity`` uses."""
    return quantity.partition(".")[0]


def read(quantity, text, variant):
    """Each non-blank line as read (``working.preview``'s entries); ValueError for a variant it cannot use."""
    return preview(text, exercise=exercise(quantity), variant=variant)


def checked(quantity, text, variant):
    """(the check's JSON of the working, its one-line summary for the stored feedback); ValueError for a bad variant
    or a quantity the variant lacks."""
    if quantity == CASE:
        working = check_working(text, exercise=exercise(quantity), variant=variant)
    else:
        working = working_for(quantity, text, variant=variant)
    return working.to_json(), working.summary()


def settled(worked):
    """Whether a rerun would give the same lines: none was cut short by the time limit."""
    return not any("time limit" in line["method"] or "limit: seconds" in line["method"] for line in worked[0]["lines"])
