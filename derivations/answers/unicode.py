"""Unicode maths as students type it, spelled in the plain answer language: − × · ÷ π, superscripts, cos⁻¹.

Pure text rewriting, before tokenizing; nothing is evaluated. Each rewrite that is a reading (not a mere
spelling, as − for -) is returned as a note for the feedback.
"""

import re

SPELLING = str.maketrans({"−": "-", "–": "-", "—": "-", "·": "*", "⋅": "*", "×": "*", "∗": "*", "÷": "/",
                          "∕": "/", "π": " pi ", "ᵀ": "^T", "\u00a0": " ", "\u2009": " ", "\u202f": " "})
SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺", "0123456789-+")
POWER = re.compile(r"[⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+")
INVERSE = re.compile(r"\b(sin|cos|tan)⁻¹")


def spell(text):
    """The text in the plain language, and notes on the readings made (``cos⁻¹`` read as ``acos``)."""
    notes = [f"'{m.group(1)}⁻¹' read as 'a{m.group(1)}' (the inverse function)" for m in INVERSE.finditer(text)]
    text = INVERSE.sub(r"a\1", text)
    text = POWER.sub(lambda m: f"^({m.group().translate(SUPERSCRIPT)})", text)
    return text.translate(SPELLING), notes
