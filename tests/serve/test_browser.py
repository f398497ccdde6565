"""The practice page in real Chromium (Debian's chromium, driven by Playwright): live MathML preview, Enter checks,
a working judged line by line, the teacher's download, a roster's code remembered, and no Content-Security-Policy
violation anywhere."""

import shutil
from pathlib import Path

import pytest

pytest.importorskip("uvicorn", reason="the serve extra is not installed (pip install -e '.[serve]')")
sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed (pip install playwright)")

from .server import TOKEN, Server  # noqa: E402

CHROMIUM = next((path for path in ("/usr/bin/chromium", "/usr/bin/chromium-browser", shutil.which("chromium") or "")
                 if path and Path(path).exists()), None)
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium at /usr/bin/chromium (apt-get install chromium)")
WAIT = 20_000  # ms: each wait is bounded; predicates are functions, which the page's CSP (no eval) allows


VIOLATIONS = []  # console messages about the Content-Security-Policy, from every page of this module


def _new_page(browser):
    page = browser.new_page(viewport={"width": 1000, "height": 900})
    page.on("console", lambda message: VIOLATIONS.append(message.text)
            if "Content Security Policy" in message.text else None)
    return page


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--disable-gpu"])
        try:
            yield launched
        finally:
            launched.close()


@pytest.fixture(scope="module")
def page(tmp_path_factory, browser):
    server = Server(tmp_path_factory.mktemp("browser") / "attempts.sqlite3").start()
    try:
        page = _new_page(browser)
        page.goto(server.url + "/", timeout=WAIT)
        yield page
        page.close()
    finally:
        server.stop()


def _answer(page, text):
    page.fill("#answer", "")
    page.type("#answer", text, delay=15)


def test_typing_shows_the_mathml_preview_and_enter_says_correct(page):
    page.select_option("#quantity", "exercise1.cos_angle")
    _answer(page, "(1+√2)/3")
    page.wait_for_selector("#preview math mfrac msqrt", timeout=WAIT)
    assert page.locator("#preview math").count() == 1
    page.press("#answer", "Enter")
    page.wait_for_selector("#verdict.correct", timeout=WAIT)
    assert "correct" in page.inner_text("#verdict") and "Correct." in page.inner_text("#verdict")


def test_the_conjugate_gets_its_feedback(page):
    _answer(page, "(1−√2)/3")
    page.wait_for_function("() => document.querySelector('#preview math mo') && "
                           "document.querySelector('#preview').textContent.includes('−')", timeout=WAIT)
    page.click("button[type=submit]")
    page.wait_for_selector("#verdict.incorrect", timeout=WAIT)
    text = page.inner_text("#verdict")
    assert "conjugate" in text and "sign in front of a square root" in text


def test_the_verdict_names_its_code_only_when_it_says_more(page):
    _answer(page, "2")
    page.press("#answer", "Enter")
    page.wait_for_function("() => document.querySelector('#verdict').textContent.includes('Not correct')", timeout=WAIT)
    head = page.inner_text("#verdict .mark") + page.inner_text("#verdict code")
    assert head.split() == ["✗", "incorrect", "·", "score", "0"], head


def test_an_unreadable_answer_shows_the_parsers_message_live(page):
    _answer(page, "1/3(1+√2)")
    page.wait_for_selector("#preview .message", timeout=WAIT)
    assert "write (1/3)*(1 + sqrt(2)) or 1/(3*(1 + sqrt(2)))" in page.inner_text("#preview")


def test_the_teacher_signs_in_with_the_token_and_sees_the_attempts(page):
    root = page.url.rsplit("/", 1)[0]
    posted = page.request.post(root + "/api/check", data={"quantity": "exercise1.cos_angle", "answer": "(1+√2)/3"})
    assert posted.ok
    page.goto(root + "/teacher", timeout=WAIT)
    page.fill("#token", TOKEN)
    page.press("#token", "Enter")
    page.wait_for_selector("svg", timeout=WAIT)
    assert "Attempts (" in page.inner_text("h1") and "exercise1.cos_angle" in page.inner_text("table")
    with page.expect_download(timeout=WAIT) as download:
        page.click("#download")
    assert download.value.suggested_filename == "attempts.csv"
    with open(download.value.path(), encoding="utf-8-sig") as exported:
        assert exported.readline().startswith("student,variant,quantity,answer,verdict,code,score,when")
    page.goto(root + "/teacher", timeout=WAIT)  # signed in for the session: a link opens the page again
    page.wait_for_selector("svg[role=img]", timeout=WAIT)
    page.goto(root + "/", timeout=WAIT)


def test_the_page_is_keyboard_usable(page):
    page.focus("#quantity")
    order = []
    for _ in range(5):  # bounded: the controls after the select, in order
        page.keyboard.press("Tab")
        order.append(page.evaluate("document.activeElement.id || document.activeElement.tagName"))
    assert order == ["student", "variant", "answer", "working", "BUTTON"]


def test_the_case_needs_a_variant(page):
    assert page.locator('#quantity option[value="exercise2.case"]').is_disabled()
    page.fill("#variant", "2026-0")
    page.dispatch_event("#variant", "input")
    page.select_option("#quantity", "exercise2.case")
    _answer(page, "tangent")
    page.wait_for_selector("#preview math mtext", timeout=WAIT)
    page.press("#answer", "Enter")
    page.wait_for_selector("#verdict.correct", timeout=WAIT)
    page.fill("#variant", "")
    page.dispatch_event("#variant", "input")
    assert page.locator('#quantity option[value="exercise2.case"]').is_disabled()
    assert page.eval_on_selector("#quantity", "q => q.value") != "exercise2.case"
    page.select_option("#quantity", "exercise1.cos_angle")


def test_with_a_roster_the_code_is_asked_once_and_remembered(tmp_path, browser):
    roster = tmp_path / "roster.csv"
    roster.write_text("student,code,variant\nAda Lovelace,k3x9-7q,2026-0\n", encoding="utf-8")
    server = Server(tmp_path / "attempts.sqlite3", options=["--roster", str(roster)]).start()
    try:
        page = _new_page(browser)
        page.goto(server.url + "/", timeout=WAIT)
        page.fill("#code", "k3x9-7q")
        page.dispatch_event("#code", "change")
        page.select_option("#quantity", "exercise1.cos_angle")
        _answer(page, "1")
        page.press("#answer", "Enter")
        page.wait_for_function("() => document.querySelector('#verdict').textContent.includes('Ada Lovelace')",
                               timeout=WAIT)
        assert page.input_value("#variant") == "2026-0"
        page.reload(timeout=WAIT)
        assert page.input_value("#code") == "k3x9-7q" and page.input_value("#variant") == "2026-0"
        page.close()
    finally:
        server.stop()


def test_a_working_is_read_line_by_line_and_each_line_gets_its_verdict(page):
    page.select_option("#quantity", "exercise1.norm_z")
    _answer(page, "√(6 − 2√2)")
    page.fill("#working", "")
    page.type("#working", "‖z‖\n= √(⟨z, z⟩)\n\n= √(3 + 2√2)\n= 1/2x", delay=5)
    page.wait_for_function("() => document.querySelectorAll('#working-lines li').length === 4 && "
                           "document.querySelectorAll('#working-lines li math').length === 3", timeout=WAIT)
    assert "write (1/2)*x or 1/(2*x)" in page.inner_text("#working-lines li:nth-child(4)")
    page.press("#working", "Control+Enter")  # Enter is a new line in the working; Ctrl+Enter checks
    page.wait_for_selector("#working-lines li.incorrect", timeout=WAIT)
    assert page.locator("#verdict.correct").count() == 1  # the answer's verdict is the answer's
    marks = [m.strip() for m in page.locator("#working-lines li .mark").all_inner_texts()]
    assert marks == ["✓", "✓", "✗ incorrect", "? not read"]
    assert "Not correct" in page.inner_text("#working-lines li:nth-child(3)")
    assert "Line 3 is the first" in page.inner_text("#working-summary")
    page.fill("#working", "‖z‖\n= √(⟨z, z⟩)\n= √(6 − 2√2)")  # an edited line loses its verdict, the rest keep theirs
    page.wait_for_function("() => document.querySelectorAll('#working-lines li').length === 3 && "
                           "document.querySelector('#working-lines li:nth-child(3) math') && "
                           "document.querySelector('#working-lines li:nth-child(3) .mark').textContent === ''",
                           timeout=WAIT)
    assert page.inner_text("#working-lines li:nth-child(1) .mark").strip() == "✓"
    page.click("button[type=submit]")
    page.wait_for_selector("#working-summary.correct", timeout=WAIT)
    assert "Every line follows from the one before, to the result." in page.inner_text("#working-summary")
    assert page.locator("#working-lines li.correct").count() == 3
    page.fill("#working", "")
    page.wait_for_function("() => document.querySelectorAll('#working-lines li').length === 0", timeout=WAIT)


def test_no_page_broke_the_content_security_policy():
    assert VIOLATIONS == []
