"""Unicode maths as students type it, spelled in the plain answer language: − × · ÷ π, superscripts, cos⁻¹.

Pure text rewriting, before tokenizing; nothing is evaluated. Each rewrite that is a reading (not a mere
spelling, as − for -) is returned as a note for the feedback, and every character of the result keeps the
position it came from, so that messages point into what the student typed.
"""

import re

SPELLING = {"−": "-", "–": "-", "—": "-", "·": "*", "⋅": "*", "×": "*", "∗": "*", "÷": "/", "∕": "/", "π": " pi ",
            "ᵀ": "^T", "\u00a0": " ", "\u2009": " ", "\u202f": " "}
SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺", "0123456789-+")
POWER = re.compile(r"[⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+")
INVERSE = re.compile(r"(sin|cos|tan)⁻¹")


def spell(text):
    """``(plain, notes, origin)``: the text in the plain language, notes on the readings made (``cos⁻¹`` read
    as ``acos``), and for each character of ``plain`` the position in ``text`` it came from."""
    out, origin, notes, i = [], [], [], 0
    while i < len(text):
        inverse = INVERSE.match(text, i) if i == 0 or not text[i - 1].isalpha() else None
        power = POWER.match(text, i)
        if inverse:
            notes.append(f"'{inverse.group()}' read as 'a{inverse.group(1)}' (the inverse function)")
            piece, end = "a" + inverse.group(1), inverse.end()
        elif power:
            piece, end = f"^({power.group().translate(SUPERSCRIPT)})", power.end()
        else:
            piece, end = SPELLING.get(text[i], text[i]), i + 1
        out.append(piece)
        origin.extend([i] * len(piece))
        i = end
    return "".join(out), notes, origin
