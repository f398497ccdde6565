"""A verdict as an HTML card for Jupyter: an SVG icon (no emoji font needed), the feedback, the answer.

Everything the student typed is HTML-escaped; the card uses inline styles only, so it looks the same in
JupyterLab, classic Notebook, VS Code and a static HTML export. The answer is shown as read, in the student's own
structure (``Verdict.interpreted``), as Unicode text: JupyterLab's sanitizer for untrusted notebooks removes
``<math>`` elements (and keeps their bare text), so MathML would print (1 + √2)/3 as "1+√23" there.
"""

import html
from urllib.parse import quote

COLOURS = {"correct": "#1a7f37", "incorrect": "#cf222e", "invalid": "#9a6700"}
BACKGROUNDS = {"correct": "#dafbe1", "incorrect": "#ffebe9", "invalid": "#fff8c5"}
# 16×16 icons drawn with strokes: a tick, a cross, a question mark in a circle.
PATHS = {"correct": "M3.5 8.5l3 3 6-7", "incorrect": "M4 4l8 8M12 4l-8 8",
         "invalid": "M6 6.2a2 2 0 1 1 2.8 1.8c-.6.3-.8.7-.8 1.3M8 11.6v.4"}


def icon(verdict):
    """The verdict's icon: an SVG in a data URI, which Jupyter shows even in an untrusted notebook (its sanitizer
    drops inline <svg> elements and CSS transforms)."""
    colour = COLOURS[verdict]
    ring = f'<circle cx="8" cy="8" r="7" fill="none" stroke="{colour}" stroke-width="1.4"/>' if verdict == "invalid" \
        else ""
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 16 16">{ring}<path d="{PATHS[verdict]}" '
           f'fill="none" stroke="{colour}" stroke-width="2" stroke-linecap="round" stroke-linejoin="round"/></svg>')
    return (f'<img alt="{verdict}" width="18" height="18" style="vertical-align:-4px" '
            f'src="data:image/svg+xml,{quote(svg)}">')


def card(verdict):
    """The HTML card of a Verdict: icon and verdict (with the code when it says more), feedback, the answer as read
    (or as typed, when it could not be read), and how it was decided."""
    v = verdict.verdict
    head = f"<strong>{v}</strong>"
    if verdict.code != v:
        head += f' · <code>{html.escape(verdict.code)}</code>'
    parts = [f'<div style="margin-bottom:4px">{icon(v)} {head}</div>', f"<div>{html.escape(verdict.feedback)}</div>"]
    if verdict.interpreted is not None:
        parts.append(f'<div style="margin-top:4px">Your answer, as read: <span class="derivations-read">'
                     f"{html.escape(verdict.interpreted.text)}</span></div>")
    elif verdict.answer:
        parts.append(f'<div style="margin-top:4px">Your answer: <code>{html.escape(verdict.answer)}</code></div>')
    if verdict.method:
        parts.append(f'<div style="margin-top:4px;font-size:85%;opacity:.8">decided by: '
                     f"{html.escape(verdict.method)}</div>")
    return (f'<div class="derivations-verdict" style="border-left:4px solid {COLOURS[v]};'
            f'background:{BACKGROUNDS[v]};color:#1f2328;padding:6px 10px;border-radius:4px">'
            + "".join(parts) + "</div>")


STATUS = {"undecided": "invalid"}  # an undecided line is drawn like an unreadable one: amber, a question mark


def working_card(working):
    """The HTML card of a Working: one row per line (icon, the line as read or as typed, the feedback), then the
    first wrong line; everything the student typed is escaped."""
    rows = []
    for line in working.lines:
        v = line.verdict
        shown = v.interpreted.text if v.interpreted is not None else line.text.strip()
        colour = "#1f2328" if line.status == "correct" else COLOURS[STATUS.get(line.status, line.status)]
        detail = html.escape(v.feedback)
        if v.method and line.status == "correct":
            detail += f' <span style="opacity:.7">({html.escape(v.method)})</span>'
        rows.append(f'<tr><td style="padding:2px 6px;color:#57606a;text-align:right">{line.line}</td>'
                    f'<td style="padding:2px 6px">{icon(STATUS.get(line.status, line.status))}</td>'
                    f'<td style="padding:2px 6px;white-space:nowrap"><span class="derivations-read">'
                    f"{html.escape(shown)}</span></td>"
                    f'<td style="padding:2px 6px;font-size:85%;color:{colour}">'
                    f"{detail}</td></tr>")
    if working.all_correct:
        summary = "every line is correct"
    elif working.first_wrong is not None:
        summary = f"the first line not proved correct: line {working.first_wrong}"
    else:
        summary = "every line is correct, but the last line is not the value asked for"
    if working.reaches is not None:
        state = "is" if working.reaches else "is not"
        summary += f"; the last line {state} the value of {html.escape(working.quantity)}"
    verdict = "correct" if working.all_correct else "incorrect"
    return (f'<div class="derivations-working" style="border-left:4px solid {COLOURS[verdict]};'
            f'background:{BACKGROUNDS[verdict]};color:#1f2328;padding:6px 10px;border-radius:4px">'
            f'<table style="border-collapse:collapse;background:transparent">{"".join(rows)}</table>'
            f'<div style="margin-top:4px">{icon(verdict)} <strong>{summary}</strong></div></div>')
