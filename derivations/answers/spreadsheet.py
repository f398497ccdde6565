"""CSV cells a spreadsheet opens safely: typed text that would run as a formula is quoted, and read back as typed.

A cell starting with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return is a formula to Excel, LibreOffice and
Google Sheets (CSV injection). Such a cell is written with a leading apostrophe, which spreadsheets show as text and
hide; so is a cell that starts with an apostrophe itself. ``typed`` takes one off again, so ``-√2`` written and read
back is ``-√2``.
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
