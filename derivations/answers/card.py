"""A verdict as an HTML card for Jupyter: an SVG icon (no emoji font needed), the feedback, the answer.

Everything the student typed is HTML-escaped; the card uses inline styles only, so it looks the same in
JupyterLab, classic Notebook, VS Code and a static HTML export.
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
    """The HTML card of a Verdict: icon and verdict (with the code when it says more), feedback, the answer typed,
    and how it was decided."""
    v = verdict.verdict
    head = f"<strong>{v}</strong>"
    if verdict.code != v:
        head += f' · <code>{html.escape(verdict.code)}</code>'
    parts = [f'<div style="margin-bottom:4px">{icon(v)} {head}</div>', f"<div>{html.escape(verdict.feedback)}</div>"]
    if verdict.answer:
        parts.append(f'<div style="margin-top:4px">Your answer: <code>{html.escape(verdict.answer)}</code></div>')
    if verdict.method:
        parts.append(f'<div style="margin-top:4px;font-size:85%;opacity:.8">decided by: '
                     f"{html.escape(verdict.method)}</div>")
    return (f'<div class="derivations-verdict" style="border-left:4px solid {COLOURS[v]};'
            f'background:{BACKGROUNDS[v]};color:#1f2328;padding:6px 10px;border-radius:4px">'
            + "".join(parts) + "</div>")
