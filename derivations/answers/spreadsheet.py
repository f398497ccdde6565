"""CSV cells a spreadsheet opens safely: typed text that would run as a formula is quoted, and read back as typed.

A cell starting with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return is a formula to Excel, LibreOffice and
Google Sheets (CSV injection). Such a cell is written with a leading apostrophe, which spreadsheets show as text and
hide; so is a cell that starts with an apostrophe itself. ``typed`` takes one off again, so ``-√2`` written and read
back is ``-√2``. ``utf8_text`` reads a CSV file as spreadsheets save it (UTF-8, perhaps with a byte-order mark).
"""

FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
QUOTE = "'"


def safe_cell(text):
    """The cell to write for ``text``: an apostrophe before a formula (or an apostrophe) a spreadsheet would take."""
    text = str(text)
    return QUOTE + text if text.startswith(FORMULA_STARTS + (QUOTE,)) else text


def typed(cell):
    """What was typed, from a cell ``safe_cell`` wrote (or a spreadsheet saved): the guarding apostrophe taken off."""
    if cell.startswith(QUOTE) and cell[1:].startswith(FORMULA_STARTS + (QUOTE,)):
        return cell[1:]
    return cell


class Unreadable(ValueError):
    """A file that cannot be read as UTF-8 text; the message says why, without naming the file."""


def utf8_text(path):
    """The text of the file at ``path``, UTF-8 with or without a byte-order mark (spreadsheets write one)."""
    try:
        with open(path, "rb") as stream:
            data = stream.read()
    except OSError as error:
        raise Unreadable(f"cannot be read ({error.strerror or error})") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise Unreadable(f"not UTF-8 text (byte 0x{data[error.start]:02x} at offset {error.start})") from None
