"""Text a terminal shows as written: control, format and surrogate characters made visible as escapes.

A student's name or answer printed raw can move the cursor, recolour or clear the teacher's terminal (ANSI
escape sequences), reverse the line (U+202E) or hide text (zero-width characters). ``printable`` writes every
character Python does not call printable as its escape (``\\x1b``, ``\\u202e``), leaving the rest as typed.
"""


def printable(text):
    """``text`` with every non-printable character but the space written as its Python escape (``\\x1b``)."""
    return "".join(c if c.isprintable() or c == " " else _escape(c) for c in str(text))


def _escape(character):
    code = ord(character)
    if code < 0x100:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"
