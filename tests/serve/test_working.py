"""The practice app's working box in-process: each line previewed, judged with the answer, stored, shown, exported."""

import csv
import io
import json
import sqlite3
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("starlette", reason="the serve extra is not installed (pip install -e '.[serve]')")

with warnings.catch_warnings():
    warnings.filterwarnings("ignore", "Using `httpx` with `starlette.testclient` is deprecated")
    from starlette.testclient import TestClient  # noqa: E402

from derivations.serve.app import MAX_BODY, create_app  # noqa: E402
from derivations.serve.headers import CSP  # noqa: E402
from derivations.serve.rates import CLASSROOM  # noqa: E402

from .credentials import OPEN, TEACHER, TOKEN  # noqa: E402

NORM_Z = "‖z‖\n= √(⟨z, z⟩)\n\n= √(1 + 2 + (√2 − 1)²)\n= √(3 + 2 + 2√2 + 1)\n= √(6 + 2√2)"  # line 4 is the slip
ROOTS = "(t − a)² = r² − D²\n⇔ t = a ± √(r² − D²)\n⇒ t = a + √(r² − D²)"


class Clock:
    """A clock that moves only when told: the buckets do not refill during a test."""

    now = 1000.0

    def __call__(self):
        return self.now


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    app = create_app(str(tmp_path_factory.mktemp("working") / "attempts.sqlite3"), TOKEN, rates=OPEN)
    with TestClient(app, base_url="http://127.0.0.1") as client:
        yield client


def _attempt(client, number):
    rows = client.get("/api/attempts", params={"limit": 10_000}, headers=TEACHER).json()["attempts"]
    return next(row for row in rows if row["id"] == number)


def test_the_page_has_the_working_box_beside_the_answer(client):
    page = client.get("/").text
    assert '<textarea id="working"' in page and 'id="working-lines"' in page and 'id="working-summary"' in page
    assert page.index('id="answer"') < page.index('id="working"') < page.index('type="submit"')
    assert "<script>" not in page and " style=" not in page  # the CSP allows no inline code
    script = client.get("/page.js").text
    assert "/api/preview-working" in script and "innerHTML = entry.interpreted.mathml" in script


def test_each_non_blank_line_is_previewed_as_mathml_or_the_parsers_message(client):
    response = client.post("/api/preview-working", json={"quantity": "exercise1.norm_z",
                                                         "working": NORM_Z + "\n= 1/2x"})
    assert response.status_code == 200 and response.headers["content-security-policy"] == CSP
    lines = response.json()["lines"]
    assert [line["line"] for line in lines] == [1, 2, 3, 4, 5, 6]
    assert all(line["interpreted"]["mathml"].startswith("<math") for line in lines[:5])
    assert lines[2]["text"] == "= √(1 + 2 + (√2 − 1)²)" and "<msqrt>" in lines[2]["interpreted"]["mathml"]
    assert lines[5]["interpreted"] is None and "write (1/2)*x or 1/(2*x)" in lines[5]["error"]


@pytest.mark.parametrize("body, message", [
    ({"quantity": "exercise2.t_far", "working": "t = a", "variant": "7-x"}, "variant: expected an id"),
    ({"quantity": "exercise2.case", "working": "D² − r²"}, None),
])
def test_a_working_preview_takes_the_variant_as_the_answer_preview_does(client, body, message):
    data = client.post("/api/preview-working", json=body).json()
    if message is None:
        assert data["lines"][0]["interpreted"]["text"] == "D² − r²"
    else:
        assert data["lines"] == [] and message in data["message"]


def test_a_variants_numbers_are_the_workings_names(client):
    key = client.post("/api/preview-working", json={"quantity": "exercise1.z", "working": "x", "variant": "2026-0"})
    sheet = client.post("/api/preview-working", json={"quantity": "exercise1.z", "working": "x"})
    assert key.status_code == sheet.status_code == 200 and key.json()["lines"][0]["error"] is None


def test_a_check_judges_each_line_and_names_the_first_wrong_one(client):
    data = client.post("/api/check", json={"quantity": "exercise1.norm_z", "answer": "√(6 + 2√2)",
                                           "working": NORM_Z, "student": "ada"}).json()
    assert data["code"] == "conjugate"  # the answer's verdict and score are the answer's alone
    working = data["working"]
    assert [line["verdict"] for line in working["lines"]] == ["correct", "correct", "correct", "incorrect", "correct"]
    assert working["first_wrong"] == 4 and working["all_correct"] is False and working["reaches"] is False
    assert set(working["lines"][0]) == {"line", "text", "verdict", "code", "feedback", "method"}  # the CLI's JSON
    stored = _attempt(client, data["attempt"])
    assert stored["working"] == NORM_Z and stored["score"] == 0
    assert stored["feedback"].startswith(data["feedback"]) and "working: 1–3 correct; 4 incorrect" in stored["feedback"]


def test_a_working_that_reaches_the_result_is_all_correct(client):
    data = client.post("/api/check", json={"quantity": "exercise2.t_far", "answer": "a + √(r² − D²)",
                                           "working": ROOTS}).json()
    assert data["verdict"] == "correct" and data["working"]["all_correct"] is True
    assert data["working"]["reaches"] is True and data["working"]["first_wrong"] is None


def test_the_case_has_a_working_but_no_value_to_reach(client):
    data = client.post("/api/check", json={"quantity": "exercise2.case", "answer": "tangent", "variant": "2026-0",
                                           "working": "1\n= 1"}).json()
    assert data["working"]["reaches"] is None and data["working"]["all_correct"] is True


def test_without_a_working_the_attempt_has_none(client):
    for blank in (None, "", "  \n\t\n"):
        body = {"quantity": "exercise1.cos_angle", "answer": "(1+√2)/3", "student": f"b{blank!r}"}
        data = client.post("/api/check", json=body if blank is None else {**body, "working": blank}).json()
        assert "working" not in data and _attempt(client, data["attempt"])["working"] is None
        assert _attempt(client, data["attempt"])["feedback"] == data["feedback"]


@pytest.mark.parametrize("working", ["__import__('os').system('true')", "⟨" * 60, "1\n= " + "9^" * 30 + "9",
                                     "1\n= \x00", "x\n= x × y ×" + " y" * 300, "assume 1 = 2"], ids=range(6))
def test_hostile_lines_are_invalid_at_their_line_not_errors(client, working):
    response = client.post("/api/check", json={"quantity": "exercise1.z", "answer": "1", "working": working})
    assert response.status_code == 200
    lines = response.json()["working"]["lines"]
    assert any(line["verdict"] in ("invalid", "undecided", "incorrect") for line in lines)
    assert client.post("/api/preview-working", json={"quantity": "exercise1.z", "working": working}).status_code == 200


@pytest.mark.parametrize("working, status, message", [
    ("1\n" * 41, 422, "working: at most 40 lines (blank lines aside), got 41"),
    ("1\n\n" * 40, 200, None),
    ("1\n= " + "1" * 1999, 422, "working: line 2 has 2001 characters, at most 2000 a line"),
    ("1\n= " + "1" * 1998, 200, None),
    (7, 422, "working: expected a string, got int"),
    (["1"], 422, "working: expected a string, got list"),
    ("1\n= 1" + "\ud800", 422, "working: not valid text"),
    ("1\n" + " " * MAX_BODY, 413, "larger than 65536 bytes"),
])
@pytest.mark.parametrize("path", ["/api/check", "/api/preview-working"])
def test_a_working_beyond_the_checkers_bounds_is_a_4xx(client, path, working, status, message):
    body = {"quantity": "exercise1.cos_angle", "answer": "1", "working": working}
    response = client.post(path, content=json.dumps(body).encode(), headers={"Content-Type": "application/json"})
    assert response.status_code == status, response.text
    if message is not None:
        assert message in response.json()["error"]


def test_a_working_preview_needs_the_working(client):
    response = client.post("/api/preview-working", json={"quantity": "exercise1.z"})
    assert response.status_code == 422 and "working: this field is required" in response.json()["error"]


def test_another_working_is_another_attempt_and_a_repeat_is_stored_once(client):
    body = {"quantity": "exercise2.t_far", "answer": "a + √(r² − D²)", "student": "cy", "working": ROOTS}
    first, again = (client.post("/api/check", json=body).json()["attempt"] for _ in range(2))
    other = client.post("/api/check", json={**body, "working": ROOTS + "\n= a + √(r² − D²)"}).json()["attempt"]
    assert first == again and other != first


def test_the_teacher_page_shows_the_working_escaped(client):
    working = "<script>alert(1)</script>\n= \x1b[2J" + "\n= 1" * 14
    client.post("/api/check", json={"quantity": "exercise1.norm_x", "answer": "√2", "working": working})
    page = client.get("/teacher", headers=TEACHER).text
    cell = page.split('<td class="working">')[1].split("</td>")[0]
    assert cell.startswith("&lt;script&gt;alert(1)&lt;/script&gt;\n= \\x1b[2J\n= 1") and "… (16 lines)" in cell
    assert "<script>alert" not in page and "\x1b" not in page
    assert "working: 1 invalid" in page  # the summary ends the feedback


def test_the_export_has_the_working_and_the_teachers_page_the_newest_row(client):
    client.post("/api/check", json={"quantity": "exercise1.norm_z", "answer": "√(6 − 2√2)", "working": "-‖z‖\n= 1"})
    text = client.get("/api/attempts.csv", headers=TEACHER).content.decode("utf-8-sig")
    rows = list(csv.DictReader(io.StringIO(text)))
    assert list(rows[0])[-1] == "working"
    assert rows[-1]["working"] == "'-‖z‖\n= 1"  # a formula to a spreadsheet is quoted; grade reads it as typed
    assert any(row["working"] == NORM_Z for row in rows) and any(row["working"] == "" for row in rows)


def test_a_working_costs_one_more_check_per_ten_lines(tmp_path):
    app = create_app(str(tmp_path / "a.sqlite3"), TOKEN, rates=CLASSROOM, clock=Clock())
    long = "1\n" + "= 1\n" * 39  # 40 lines: the answer and 4 more checks
    with TestClient(app, base_url="http://127.0.0.1") as client:
        body = {"quantity": "exercise1.cos_angle", "answer": "1", "student": "dee", "working": long}
        statuses = [client.post("/api/check", json=body).status_code for _ in range(3)]
        assert statuses == [200, 200, 429]  # a burst of 10 is two such checks
        other = {"quantity": "exercise1.cos_angle", "answer": "1", "student": "eve", "working": "1\n= 1"}
        assert [client.post("/api/check", json=other).status_code for _ in range(6)] == [200] * 5 + [429]


def test_a_database_from_before_the_working_gains_the_column_and_keeps_its_rows(tmp_path):
    path = tmp_path / "old.sqlite3"
    with sqlite3.connect(path) as old:  # the schema before the roster's verified and the working
        old.execute("CREATE TABLE attempts (id INTEGER PRIMARY KEY, at REAL NOT NULL, student TEXT NOT NULL, "
                    "variant TEXT NOT NULL, quantity TEXT NOT NULL, answer TEXT NOT NULL, verdict TEXT NOT NULL, "
                    "code TEXT NOT NULL, score REAL, feedback TEXT NOT NULL)")
        old.execute("INSERT INTO attempts (at, student, variant, quantity, answer, verdict, code, score, feedback) "
                    "VALUES (1.0, 'old', '', 'exercise1.norm_x', '2', 'incorrect', 'incorrect', 0, 'Not correct.')")
    old.close()
    for _ in range(2):  # a second start finds the columns there
        with TestClient(create_app(str(path), TOKEN, rates=OPEN), base_url="http://127.0.0.1") as client:
            client.post("/api/check", json={"quantity": "exercise1.norm_x", "answer": "√2", "working": "‖x‖\n= √2"})
            rows = client.get("/api/attempts", headers=TEACHER).json()["attempts"]
    assert [(row["student"], row["working"], row["verified"]) for row in rows] == [
        ("", "‖x‖\n= √2", 0), ("", "‖x‖\n= √2", 0), ("old", None, 0)]


FIELDS = st.fixed_dictionaries({"quantity": st.sampled_from(["exercise1.z", "exercise2.t_far", "exercise2.case"])},
                               optional={"working": st.text(max_size=60) | st.integers() | st.none(),
                                         "variant": st.sampled_from(["", "2026-0", "x"]),
                                         "answer": st.text(max_size=8)})


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["/api/preview-working", "/api/check"]), FIELDS)
def test_random_workings_never_get_a_5xx(client, path, body):
    response = client.post(path, content=json.dumps(body), headers={"Content-Type": "application/json"})
    assert response.status_code in (200, 422), (body, response.text)
    assert isinstance(response.json(), dict)


def test_grade_reads_the_exports_working_back_to_the_feedback_the_page_stored(tmp_path):
    from derivations.answers.grade import grade, parse_submissions

    app = create_app(str(tmp_path / "a.sqlite3"), TOKEN, rates=OPEN)
    bodies = [{"quantity": "exercise1.norm_z", "answer": "sqrt(6 - 2*sqrt(2))", "working": NORM_Z, "student": "a"},
              {"quantity": "exercise2.t_far", "answer": "a + √(r² − D²)", "working": ROOTS, "student": "b"},
              {"quantity": "exercise1.z", "answer": "x × y", "working": "-x × y\n= y × x", "student": "c",
               "variant": "2026-0"},
              {"quantity": "exercise1.cos_angle", "answer": "(1+√2)/3", "student": "d"}]
    with TestClient(app, base_url="http://127.0.0.1") as client:
        for body in bodies:
            assert client.post("/api/check", json=body).status_code == 200
        stored = client.get("/api/attempts", headers=TEACHER).json()["attempts"][::-1]
        text = client.get("/api/attempts.csv", headers=TEACHER).content.decode("utf-8-sig")
    header, rows = parse_submissions(text)
    verdicts = grade(header, rows, workers=1)
    assert [v.feedback for v in verdicts] == [row["feedback"] for row in stored]
    assert "working: 1–3 correct; 4 incorrect; 5 correct" in verdicts[0].feedback and verdicts[3].feedback == "Correct."
