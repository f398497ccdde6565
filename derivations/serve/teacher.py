"""The teacher's page: counts by quantity and feedback code (as a bar plot in SVG), the attempts a page at a time,
and the download of every attempt.

The sign-in form keeps the token for the browser session (sessionStorage), so that a link to an older page
and the download, which need the Bearer header, work without asking again. Script and style are served files
(``/teacher.js``, ``/teacher.css``), as the Content-Security-Policy asks.
"""

import html
import time

from ..answers.printable import printable

COLOURS = {"correct": "#17803d", "correct_unsimplified": "#5cb176", "approximate": "#d4a017",
           "not_normalized": "#e07b39", "wrong_sign": "#c2410c", "conjugate": "#a855f7",
           "wrong_dimension": "#64748b", "incorrect": "#b42318", "undecided": "#0ea5e9", "invalid": "#9ca3af"}
STYLE = """body { font: 15px/1.45 system-ui, sans-serif; margin: 0; color: #1d2330; background: #f4f5f7; }
main { max-width: 72rem; margin: 0 auto; padding: 1.5rem 1rem; } h1 { font-size: 1.35rem; }
table { border-collapse: collapse; width: 100%; background: #fff; font-size: .9rem; }
th, td { border-bottom: 1px solid #e3e6eb; padding: .35rem .5rem; text-align: left; vertical-align: top; }
td.answer, td.working { font-family: ui-monospace, monospace; word-break: break-all; }
td.working { white-space: pre-wrap; min-width: 12rem; } .legend span { margin-right: 1rem; }
.scroll { overflow-x: auto; }
svg[role=img] { background: #fff; border: 1px solid #e3e6eb; border-radius: 8px; max-width: 100%; height: auto; }"""
STYLE += """
.pages a { margin-right: 1rem; } .actions { margin: .5rem 0 1rem; }
.signin { font: 16px system-ui, sans-serif; max-width: 28rem; margin: 3rem auto; padding: 0 1rem; }
.signin input, .signin button { font: inherit; padding: .5rem; } .signin input { width: 100%; margin: .5rem 0; }"""
SCRIPT = """(() => {  // run again by the page it writes: everything stays inside this function
const KEPT = "derivations-teacher";
async function open(token) {
  const response = await fetch(location.pathname + location.search, {headers: {Authorization: "Bearer " + token}});
  if (!response.ok) return false;
  const page = await response.text();
  document.open(); document.write(page); document.close();
  return true;
}
const form = document.getElementById("f");
if (form) {
  const kept = sessionStorage.getItem(KEPT);
  if (kept) open(kept).then((ok) => { if (!ok) sessionStorage.removeItem(KEPT); });
  form.addEventListener("submit", async (event) => {
    event.preventDefault();
    const token = document.getElementById("token").value;
    sessionStorage.setItem(KEPT, token);
    if (!(await open(token))) {
      sessionStorage.removeItem(KEPT);
      document.getElementById("e").textContent = "That token is not right.";
    }
  });
}
const download = document.getElementById("download");
if (download) download.addEventListener("click", async (event) => {
  event.preventDefault();
  const token = sessionStorage.getItem(KEPT);
  const response = await fetch("/api/attempts.csv", {headers: {Authorization: "Bearer " + token}});
  if (!response.ok) { download.textContent = "Download failed: sign in again"; return; }
  const link = document.createElement("a");
  link.href = URL.createObjectURL(await response.blob());
  link.download = "attempts.csv";
  document.body.append(link); link.click(); link.remove();
});
})();
"""
SIGN_IN = """<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>Teacher: sign in</title>
<link rel="stylesheet" href="/teacher.css"></head><body class="signin">
<h1>Teacher's view</h1><p>This page needs the teacher token (printed when the server started).</p>
<form id="f"><label for="token">Token</label><input id="token" type="password" autocomplete="current-password">
<button>Open</button></form><p id="e" role="alert"></p>
<script src="/teacher.js"></script></body></html>"""
PAGE = 100  # attempts on one page of the teacher's view


def sign_in():
    """The body of a 401 from /teacher: a form that fetches the page again with the token as a Bearer header."""
    return SIGN_IN


def page(rows, counts, total, *, older=None, paged=False):
    """The page: a stacked bar per quantity (codes in colour), then a page of attempts, newest first; ``older`` is
    the id to page on from (None on the last page), ``paged`` whether this is a page past the newest."""
    codes = [code for code in COLOURS if any(code in by_code for by_code in counts.values())]
    legend = "".join(f'<span>{_swatch(COLOURS[c])}{html_escape(c)}</span>' for c in codes)
    lines = "".join(_row(row) for row in rows)
    pages = ('<a href="/teacher">Newest</a>' if paged else "") + (
        f'<a href="/teacher?before={older}">Older</a>' if older else "")
    return f"""<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>Teacher: attempts</title>
<link rel="stylesheet" href="/teacher.css"></head><body><main>
<h1>Attempts ({total})</h1>
<p class="actions"><a id="download" href="/api/attempts.csv" download="attempts.csv">Download every attempt (CSV,
for derivations grade)</a></p>
<h2>By quantity and feedback code</h2>
{_plot(counts)}
<p class="legend">{legend}</p>
<h2>{len(rows)} attempts, newest first</h2>
<p class="pages">{pages}</p>
<div class="scroll"><table><thead>
<tr><th>#</th><th>when (UTC)</th><th>student</th><th>variant</th><th>quantity</th><th>answer</th><th>working</th>
<th>code</th><th>score</th><th>feedback</th><th>verified</th></tr></thead><tbody>{lines}</tbody></table></div>
<p class="pages">{pages}</p>
</main><script src="/teacher.js"></script></body></html>"""


def _plot(counts, width=720, bar=22, gap=8, label=190):
    """Horizontal stacked bars, one per quantity, each segment a feedback code's count."""
    if not counts:
        return "<p>No attempts yet.</p>"
    most = max(sum(by_code.values()) for by_code in counts.values())
    scale = (width - label - 60) / most
    parts = []
    for i, (quantity, by_code) in enumerate(sorted(counts.items())):
        y, x = 10 + i * (bar + gap), label
        parts.append(f'<text x="{label - 8}" y="{y + bar * 0.7:.1f}" text-anchor="end" font-size="13">'
                     f"{html_escape(quantity)}</text>")
        for code in COLOURS:
            n = by_code.get(code, 0)
            if n:
                parts.append(f'<rect x="{x:.1f}" y="{y}" width="{n * scale:.1f}" height="{bar}" fill="{COLOURS[code]}">'
                             f"<title>{html_escape(quantity)}: {n} {html_escape(code)}</title></rect>")
                x += n * scale
        parts.append(f'<text x="{x + 6:.1f}" y="{y + bar * 0.7:.1f}" font-size="12">{sum(by_code.values())}</text>')
    height = 20 + len(counts) * (bar + gap)
    return (f'<svg role="img" aria-label="attempts by quantity and code" viewBox="0 0 {width} {height}" '
            f'width="{width}" height="{height}" xmlns="http://www.w3.org/2000/svg">{"".join(parts)}</svg>')


def _row(row):
    when = time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(row["at"]))
    score = "" if row["score"] is None else f"{row['score']:g}"
    cells = [str(row["id"]), when, printable(row["student"]), printable(row["variant"]), row["quantity"],
             printable(row["answer"][:200]), _working(row["working"]), row["code"],
             score, row["feedback"][:600], "✓" if row["verified"] else ""]
    classes = ["", "", "", "", "", ' class="answer"', ' class="working"', "", "", "", ""]
    return "<tr>" + "".join(f"<td{c}>{html_escape(v)}</td>" for c, v in zip(classes, cells)) + "</tr>"


def _working(text, lines=12, length=200):
    """A working for its cell: its first ``lines`` non-blank lines, each printable and cut at ``length``."""
    if not text:
        return ""
    rows = [row for row in text.splitlines() if row.strip()]
    shown = [printable(row[:length]) + ("…" if len(row) > length else "") for row in rows[:lines]]
    return "\n".join(shown + ([f"… ({len(rows)} lines)"] if len(rows) > lines else []))


def _swatch(colour):
    return (f'<svg width="12" height="12" aria-hidden="true"><rect width="12" height="12" rx="2" fill="{colour}"/>'
            "</svg> ")


def html_escape(text):
    return html.escape(str(text), quote=True)
