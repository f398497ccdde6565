"""The practice page: an HTML document with its script and style served beside it (no CDN, no script library;
browsers render MathML), so that a Content-Security-Policy of 'self' holds with no inline code.

Beside the answer, a working box takes the student's steps, one a line: each line is previewed as it is read,
and after a check each line shows its verdict (a line whose text has changed since loses its verdict).

Without a roster the page asks for a name and is practice only; with one it asks for the student's code
once and keeps it in the browser (localStorage), and the server stores the attempt under the roster's name.
"""

import html

from ..answers.variant import CASE

NEEDS_VARIANT = frozenset({CASE})

STYLE = """
:root { color-scheme: light dark; --ink: #1d2330; --muted: #5b6475; --line: #d5d9e0; --card: #fff; --bg: #f4f5f7;
        --accent: #2557d6; --on-accent: #fff; --right: #17803d; --wrong: #b42318; --unread: #9a6700; }
@media (prefers-color-scheme: dark) {
  :root { --ink: #e6e8ec; --muted: #a3abb9; --line: #3a4150; --card: #1c212b; --bg: #12161d; --accent: #7aa2ff;
          --on-accent: #0b1020;
          --right: #4cc27a; --wrong: #ff7b6e; --unread: #e3b341; } }
* { box-sizing: border-box; }
body { margin: 0; background: var(--bg); color: var(--ink); font: 16px/1.5 system-ui, -apple-system, "Segoe UI",
       Roboto, sans-serif; }
main { max-width: 44rem; margin: 0 auto; padding: 1.5rem 1rem 3rem; }
h1 { font-size: 1.4rem; margin: 0 0 .25rem; }
p.lead { margin: 0 0 1.25rem; color: var(--muted); }
form { background: var(--card); border: 1px solid var(--line); border-radius: 12px; padding: 1.25rem; }
label { display: block; font-weight: 600; font-size: .9rem; margin: 0 0 .3rem; }
.hint { font-weight: 400; color: var(--muted); }
select, input { width: 100%; font: inherit; color: inherit; background: transparent; border: 1px solid var(--line);
                border-radius: 8px; padding: .55rem .7rem; }
select:focus, input:focus, button:focus { outline: 3px solid color-mix(in srgb, var(--accent) 35%, transparent);
                                          outline-offset: 1px; border-color: var(--accent); }
.row { display: grid; grid-template-columns: 1fr 1fr; gap: .75rem; margin: .9rem 0; }
.field { margin: .9rem 0; }
#symbols { margin: .35rem 0 0; font-size: .85rem; color: var(--muted); }
#answer, #working { font-size: 1.15rem; font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace; }
textarea { width: 100%; color: inherit; background: transparent; border: 1px solid var(--line); border-radius: 8px;
           padding: .55rem .7rem; resize: vertical; line-height: 1.45; }
textarea:focus { outline: 3px solid color-mix(in srgb, var(--accent) 35%, transparent); outline-offset: 1px;
                 border-color: var(--accent); }
#working { font-size: 1rem; field-sizing: content; min-height: 6.5em; max-height: 24em; }
#working-lines { margin: 0; padding: 0; list-style: none; counter-reset: step; }
#working-lines li { display: grid; grid-template-columns: 1.8rem 1fr auto; gap: 0 .6rem; align-items: baseline;
                    padding: .3rem 0; border-top: 1px solid var(--line); counter-increment: step; }
#working-lines li:first-child { border-top: 0; }
#working-lines li::before { content: counter(step); color: var(--muted); font-size: .85rem; text-align: right; }
#working-lines .read { display: flex; overflow-x: auto; min-width: 0; }  /* flex: the math keeps to the left */
#working-lines .read math { font-size: 1.1rem; }
#working-lines .message { color: var(--unread); margin: 0; }
#working-lines .mark { font-weight: 700; white-space: nowrap; }
#working-lines .why { grid-column: 2 / 4; margin: .15rem 0 0; font-size: .9rem; }
#working-lines li.correct .mark { color: var(--right); }
#working-lines li.incorrect .mark { color: var(--wrong); }
#working-lines li.invalid .mark, #working-lines li.undecided .mark { color: var(--unread); }
#working-summary { margin: .3rem 0 0; font-size: .9rem; }
#working-summary.correct { color: var(--right); } #working-summary.incorrect { color: var(--wrong); }
.box { margin: .9rem 0; border: 1px dashed var(--line); border-radius: 8px; padding: .7rem .9rem; min-height: 3.2rem; }
.box h2 { margin: 0 0 .2rem; font-size: .75rem; text-transform: uppercase; letter-spacing: .06em; color: var(--muted); }
#preview math { font-size: 1.35rem; }
#preview .message { color: var(--unread); }
#preview .notes, #verdict .notes, #working-preview .notes { color: var(--muted); font-size: .85rem; margin: .3rem 0 0; }
button { font: inherit; font-weight: 600; color: var(--on-accent); background: var(--accent); border: 0;
         border-radius: 8px; padding: .6rem 1.2rem; cursor: pointer; }
#verdict { border-style: solid; }
#verdict .mark { font-weight: 700; font-size: 1.05rem; }
#verdict.correct { border-color: var(--right); } #verdict.correct .mark { color: var(--right); }
#verdict.incorrect { border-color: var(--wrong); } #verdict.incorrect .mark { color: var(--wrong); }
#verdict.invalid { border-color: var(--unread); } #verdict.invalid .mark { color: var(--unread); }
#verdict code { font-size: .85rem; color: var(--muted); }
footer { margin-top: 1rem; color: var(--muted); font-size: .85rem; }
kbd { border: 1px solid var(--line); border-bottom-width: 2px; border-radius: 4px; padding: 0 .3rem; font-size: .8rem; }
@media (max-width: 34rem) { .row { grid-template-columns: 1fr; gap: 0; } .row .field { margin: .45rem 0; }
                            main { padding: 1rem .6rem 2rem; } form { padding: 1rem; } }
"""

SCRIPT = """
const $ = (id) => document.getElementById(id);
const quantity = $("quantity"), answer = $("answer"), preview = $("preview-body"), verdict = $("verdict");
const working = $("working"), steps = $("working-lines"), stepsSummary = $("working-summary");
let pending = null, sent = 0, workingPending = null, workingSent = 0, shownLines = [], judged = new Map();
function symbols() { $("symbols").textContent = quantity.selectedOptions[0].dataset.about; }
const codeField = $("code"), KEPT = "derivations-code", KEPT_VARIANT = "derivations-variant";
function fields(more) {
  const body = {quantity: quantity.value, variant: $("variant").value, ...more};
  if (codeField) body.code = codeField.value.trim(); else body.student = $("student").value;
  return body;
}
async function post(path, fields) {
  const response = await fetch(path, {method: "POST", headers: {"Content-Type": "application/json"},
                                      body: JSON.stringify(fields)});
  const data = await response.json().catch(() => ({error: "the server's answer could not be read"}));
  if (!response.ok) throw new Error(data.error || response.statusText);
  return data;
}
function line(className, text) { const p = document.createElement("p"); p.className = className;
                                 p.textContent = text; return p; }
async function showPreview() {
  const mine = ++sent;
  if (!answer.value.trim()) { preview.replaceChildren(line("notes", "Type an answer: its reading appears here."));
                              return; }
  try {
    const data = await post("/api/preview", fields({answer: answer.value}));
    if (mine !== sent) return;
    if (data.interpreted) {
      preview.innerHTML = data.interpreted.mathml;
      if (data.notes && data.notes.length) preview.append(line("notes", data.notes.join("; ")));
    } else { preview.replaceChildren(line("message", data.message)); }
  } catch (error) { if (mine === sent) preview.replaceChildren(line("message", error.message)); }
}
const MARKS = {correct: "✓", incorrect: "✗ incorrect", invalid: "? not read", undecided: "~ undecided"};
function showSteps() {  // each line as read; a verdict beside it while its text is the text that was checked
  steps.replaceChildren(...shownLines.map((entry) => {
    const item = document.createElement("li"), read = document.createElement("div");
    read.className = "read";
    if (entry.interpreted) read.innerHTML = entry.interpreted.mathml;
    else read.append(line("message", entry.error));
    const mark = document.createElement("span"); mark.className = "mark";
    item.append(read, mark);
    const found = judged.get(entry.line);
    if (found && found.text === entry.text) {
      item.className = found.verdict;
      mark.textContent = MARKS[found.verdict] || found.verdict;
      mark.title = found.method || "";
      if (found.verdict !== "correct" && entry.interpreted) item.append(line("why", found.feedback));
    }
    return item;
  }));
}
async function showWorking() {
  const mine = ++workingSent;
  if (!working.value.trim()) {
    shownLines = []; showSteps();
    stepsSummary.className = "notes"; stepsSummary.textContent = "Optional: one step a line, read here as you type.";
    return;
  }
  try {
    const data = await post("/api/preview-working", fields({working: working.value}));
    if (mine !== workingSent) return;
    shownLines = data.lines; showSteps();
    if (data.message) { stepsSummary.className = "message"; stepsSummary.textContent = data.message; }
    else if (stepsSummary.className === "message") { stepsSummary.className = "notes"; stepsSummary.textContent = ""; }
  } catch (error) {
    if (mine === workingSent) { stepsSummary.className = "message"; stepsSummary.textContent = error.message; }
  }
}
function showJudged(result) {  // the verdicts of a checked working, and what they add up to
  judged = new Map(result.lines.map((entry) => [entry.line, entry]));
  showSteps();
  if (result.first_wrong !== null) {
    stepsSummary.className = "incorrect";
    stepsSummary.textContent = "Line " + result.first_wrong + " is the first line not shown correct.";
  } else if (result.reaches === false) {
    stepsSummary.className = "incorrect";
    stepsSummary.textContent = "Every line follows, but the last line is not this result's value.";
  } else {
    stepsSummary.className = "correct";
    stepsSummary.textContent = "✓ Every line follows from the one before" + (result.reaches ? ", to the result." : ".");
  }
}
async function submit(event) {
  event.preventDefault();
  verdict.className = "box"; verdict.replaceChildren(line("notes", "Checking…"));
  try {
    const data = await post("/api/check", fields({answer: answer.value, working: working.value}));
    verdict.className = "box " + data.verdict;
    const head = document.createElement("p");
    const mark = document.createElement("span"); mark.className = "mark";
    mark.textContent = {correct: "✓ correct", incorrect: "✗ incorrect", invalid: "? not read"}[data.verdict];
    const more = [];  // the code only when it says more than the verdict, as the notebook's card does
    if (data.code !== data.verdict) more.push(data.code);
    if (data.score !== undefined && data.score !== null) more.push("score " + data.score);
    const code = document.createElement("code"); code.textContent = more.length ? " · " + more.join(" · ") : "";
    head.append(mark, code);
    verdict.replaceChildren(head, line("feedback", data.feedback));
    if (data.working) showJudged(data.working); else { judged = new Map(); showSteps(); }
    if (data.attempt) verdict.append(line("notes", "Attempt " + data.attempt + " saved"
                                          + (codeField && data.student ? " for " + data.student + "." : ".")));
    if (codeField && data.variant !== undefined) {  // the roster's variant, kept for the previews
      localStorage.setItem(KEPT_VARIANT, data.variant);
      if (data.variant !== $("variant").value) { $("variant").value = data.variant; needsVariant(); }
    }
  } catch (error) { verdict.className = "box invalid"; verdict.replaceChildren(line("message", error.message)); }
  if (document.activeElement !== working) answer.focus();
}
function needsVariant() {  // a result that depends on a variant's numbers is offered only when one is given
  const given = $("variant").value.trim() !== "";
  for (const option of quantity.querySelectorAll("option[data-needs-variant]")) option.disabled = !given;
  if (quantity.selectedOptions[0].disabled) { quantity.selectedIndex = 0; symbols(); }
}
const later = () => { clearTimeout(pending); pending = setTimeout(showPreview, 120); };
const laterWorking = () => { clearTimeout(workingPending); workingPending = setTimeout(showWorking, 120); };
const forget = () => { judged = new Map(); laterWorking(); };  // other names or numbers: the verdicts are stale
answer.addEventListener("input", later);
working.addEventListener("input", laterWorking);
working.addEventListener("keydown", (event) => {  // Enter is a new line here; Ctrl+Enter (⌘+Enter) checks
  if (event.key === "Enter" && (event.ctrlKey || event.metaKey)) $("practice").requestSubmit();
});
$("variant").addEventListener("input", () => { needsVariant(); later(); forget(); });
quantity.addEventListener("change", () => { symbols(); showPreview(); forget(); });
if (codeField) {
  codeField.value = localStorage.getItem(KEPT) || "";
  $("variant").value = $("variant").value || localStorage.getItem(KEPT_VARIANT) || "";
  codeField.addEventListener("change", () => { localStorage.setItem(KEPT, codeField.value.trim()); later(); });
}
$("practice").addEventListener("submit", submit);
needsVariant(); symbols(); showPreview(); showWorking();
"""


def html_page(catalog, *, roster=False):
    """The page for ``catalog``: [(exercise, [(quantity, description)])]; a quantity in NEEDS_VARIANT is offered
    only while the variant field is filled in. With ``roster`` the page asks for a code instead of a name."""
    groups = []
    for exercise, quantities in catalog:
        options = "".join(
            f'<option value="{html.escape(q)}" data-about="{html.escape(about)}"'
            + (' data-needs-variant disabled' if q in NEEDS_VARIANT else "")
            + f'>{html.escape(q.partition(".")[2])}{" (with a variant)" if q in NEEDS_VARIANT else ""}</option>'
            for q, about in quantities)
        groups.append(f'<optgroup label="{html.escape(exercise)}">{options}</optgroup>')
    return f"""<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Practice: the worked sheet</title>
<link rel="stylesheet" href="/page.css">
</head>
<body>
<main>
<h1>Practice the sheet</h1>
<p class="lead">Choose a result, type your answer as you would write it — <code>(1+√2)/3</code>,
<code>(1, −√2, √2−1)</code>, <code>sqrt(6 - 2sqrt 2)</code> or LaTeX — and check it exactly.</p>
<form id="practice" autocomplete="off">
  <div class="field">
    <label for="quantity">Result</label>
    <select id="quantity" name="quantity">{"".join(groups)}</select>
    <p id="symbols" aria-live="polite"></p>
  </div>
  <div class="row">
    {_who(roster)}
    <div class="field"><label for="variant">Variant <span class="hint">(optional)</span></label>
      <input id="variant" name="variant" maxlength="40" placeholder="as given by your teacher"></div>
  </div>
  <div class="field">
    <label for="answer">Your answer</label>
    <input id="answer" name="answer" maxlength="2000" spellcheck="false" autocapitalize="off" autofocus
           aria-describedby="preview" placeholder="e.g. (1+√2)/3">
  </div>
  <section class="box" id="preview" aria-live="polite"><h2>Read as</h2><div id="preview-body"></div></section>
  <div class="field">
    <label for="working">Your working <span class="hint">(optional: one step a line, each starting = …, ⇔ … or
      ⇒ … after the first; <kbd>Ctrl</kbd>+<kbd>Enter</kbd> checks)</span></label>
    <textarea id="working" name="working" rows="4" maxlength="60000" spellcheck="false" autocapitalize="off"
              aria-describedby="working-preview" placeholder="⟨z, z⟩&#10;= 1 + 2 + (√2 − 1)²&#10;= 6 − 2√2"></textarea>
  </div>
  <section class="box" id="working-preview" aria-live="polite"><h2>Working, line by line</h2>
    <ol id="working-lines"></ol><p id="working-summary" class="notes"></p></section>
  <button type="submit">Check</button> <span class="hint">or press <kbd>Enter</kbd></span>
  <section class="box" id="verdict" aria-live="polite"><p class="notes">Your verdict appears here.</p></section>
</form>
<footer>Answers are read by a safe parser and decided exactly; each checked answer is saved for your teacher{
    "" if roster else " (practice: names are not verified)"}.</footer>
</main>
<script src="/page.js"></script>
</body>
</html>
"""


def _who(roster):
    """The field that says who is answering: a name for practice, the roster's code in class."""
    if roster:
        return ('<div class="field"><label for="code">Your code <span class="hint">(from your teacher; kept on '
                'this device)</span></label>\n      <input id="code" name="code" maxlength="100" '
                'autocomplete="off" spellcheck="false" autocapitalize="off"></div>')
    return ('<div class="field"><label for="student">Your name <span class="hint">(optional)</span></label>\n'
            '      <input id="student" name="student" maxlength="100" autocomplete="name"></div>')
