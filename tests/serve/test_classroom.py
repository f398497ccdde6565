"""The app in a hostile classroom: rates, repeats, a roster against impersonation, odd input, headers, export."""

import csv
import io
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("starlette", reason="the serve extra is not installed (pip install -e '.[serve]')")

with warnings.catch_warnings():
    warnings.filterwarnings("ignore", "Using `httpx` with `starlette.testclient` is deprecated")
    from starlette.testclient import TestClient  # noqa: E402

from derivations.answers.grade import grade, parse_submissions  # noqa: E402
from derivations.serve import store  # noqa: E402
from derivations.serve.app import create_app  # noqa: E402
from derivations.serve.headers import CSP  # noqa: E402
from derivations.serve.rates import CLASSROOM  # noqa: E402
from derivations.serve.roster import Student  # noqa: E402

from .credentials import OPEN, TEACHER, TOKEN  # noqa: E402

ROSTER = {"k3x9": Student("Ada", "2026-0"), "p7q2": Student("Bo", None), "z0z0": Student("Cy", "")}
RIGHT = ("exercise1.cos_angle", "(1+√2)/3")


class Clock:
    """A clock that moves only when told: the buckets do not refill during a test."""

    now = 1000.0

    def __call__(self):
        return self.now


def _app(tmp_path, clock=None, **options):
    options.setdefault("rates", OPEN)
    app = create_app(str(tmp_path / "attempts.sqlite3"), TOKEN, clock=clock or Clock(), **options)
    return TestClient(app, base_url="http://127.0.0.1", raise_server_exceptions=False)


def _stored(client):
    return client.get("/api/attempts", params={"limit": 10_000}, headers=TEACHER).json()["attempts"]


def test_120_rapid_checks_from_one_student_get_429s_and_are_not_all_stored(tmp_path):
    with _app(tmp_path, rates=CLASSROOM) as client:
        responses = [client.post("/api/check", json={"quantity": RIGHT[0], "answer": f"{n}/{n}*(1+√2)/3",
                                                     "student": "ada"}) for n in range(1, 121)]
        statuses, burst = [r.status_code for r in responses], CLASSROOM.checks_per_student.burst
        assert statuses == [200] * burst + [429] * (120 - burst)
        refused = responses[burst]
        assert int(refused.headers["Retry-After"]) >= 1 and "too many checks from this student" in refused.text
        assert "too many checks from this address" in responses[-1].text  # every request counts for the address
        assert len(_stored(client)) == burst


def test_a_repeat_of_the_same_attempt_is_stored_once(tmp_path):
    with _app(tmp_path) as client:
        body = {"quantity": RIGHT[0], "answer": RIGHT[1], "student": "ada"}
        ids = {client.post("/api/check", json=body).json()["attempt"] for _ in range(20)}
        other = client.post("/api/check", json={**body, "student": "bo"}).json()["attempt"]
        assert len(ids) == 1 and other not in ids and len(_stored(client)) == 2


def test_the_same_attempt_after_the_window_is_stored_again(tmp_path):
    from derivations.serve.app import REPEAT_SECONDS

    clock = Clock()
    with _app(tmp_path, clock=clock) as client:
        body = {"quantity": RIGHT[0], "answer": RIGHT[1], "student": "ada"}
        first = client.post("/api/check", json=body).json()["attempt"]
        clock.now += REPEAT_SECONDS / 2
        assert client.post("/api/check", json=body).json()["attempt"] == first
        clock.now += REPEAT_SECONDS
        assert client.post("/api/check", json=body).json()["attempt"] != first and len(_stored(client)) == 2


def test_60_wrong_tokens_get_429_and_then_even_the_right_one_waits(tmp_path):
    with _app(tmp_path, rates=CLASSROOM) as client:
        statuses = [client.get("/api/attempts", headers={"Authorization": f"Bearer wrong-{n:04}"}).status_code
                    for n in range(60)]
        assert statuses[:CLASSROOM.failures_per_address.burst] == [401] * CLASSROOM.failures_per_address.burst
        assert set(statuses[CLASSROOM.failures_per_address.burst:]) == {429}
        assert client.get("/api/attempts", headers=TEACHER).status_code == 429
        assert client.get("/teacher").status_code == 429  # no token presented: still refused while locked


def test_fresh_variant_ids_cost_the_address_and_a_known_one_does_not(tmp_path):
    with _app(tmp_path, rates=CLASSROOM) as client:
        burst = CLASSROOM.variants_per_address.burst
        statuses = [client.post("/api/preview", json={"quantity": "exercise1.z", "answer": "1",
                                                      "variant": f"31-{k}"}).status_code for k in range(burst + 3)]
        assert statuses == [200] * burst + [429] * 3
        again = client.post("/api/preview", json={"quantity": "exercise1.norm_x", "answer": "1", "variant": "31-0"})
        assert again.status_code == 200


@settings(max_examples=25, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(sorted(ROSTER)), st.text(max_size=12), st.sampled_from(["", "2026-1", "2026-0", "5-5"]))
def test_with_a_roster_an_attempt_is_stored_under_its_codes_student(roster_client, code, claimed, variant):
    body = {"quantity": RIGHT[0], "answer": RIGHT[1], "code": code, "student": claimed, "variant": variant}
    response = roster_client.post("/api/check", json=body)
    if response.status_code == 422:  # a variant that is no variant ("5-5"), claimed where the roster has none
        assert ROSTER[code].variant is None and response.json()["error"].startswith("variant: ")
        return
    data = response.json()
    mine = next(a for a in _stored(roster_client) if a["id"] == data["attempt"])
    expected = ROSTER[code].variant if ROSTER[code].variant is not None else variant
    assert (mine["student"], mine["variant"], mine["verified"]) == (ROSTER[code].name, expected, 1)
    assert (data["student"], data["variant"]) == (ROSTER[code].name, expected)


@pytest.fixture(scope="module")
def roster_client(tmp_path_factory):
    with _app(tmp_path_factory.mktemp("roster"), roster=ROSTER) as client:
        yield client


@pytest.mark.parametrize("body", [{}, {"code": ""}, {"code": "nope"}, {"code": "K3X9"}, {"student": "Ada"}])
def test_with_a_roster_a_check_without_a_known_code_is_401_and_stores_nothing(roster_client, body):
    before = len(_stored(roster_client))
    response = roster_client.post("/api/check", json={"quantity": RIGHT[0], "answer": RIGHT[1], **body})
    assert response.status_code == 401 and response.json()["error"].startswith("code: ")
    assert len(_stored(roster_client)) == before


def test_the_page_asks_for_a_code_with_a_roster_and_a_name_without(roster_client, tmp_path):
    assert 'id="code"' in roster_client.get("/").text and 'id="student"' not in roster_client.get("/").text
    with _app(tmp_path) as practice:
        page = practice.get("/").text
        assert 'id="student"' in page and 'id="code"' not in page and "not verified" in page


FIELDS = ["quantity", "answer", "student", "variant", "code"]


@pytest.mark.parametrize("field", FIELDS)
@pytest.mark.parametrize("path", ["/api/check", "/api/preview"])
def test_a_lone_surrogate_in_any_field_is_422(tmp_path, path, field):
    raw = '{"quantity": "%s", "answer": "1", "%s": "a\\ud800b"}' % (RIGHT[0], field)  # JSON allows it; UTF-8 not
    with _app(tmp_path) as client:
        response = client.post(path, content=raw, headers={"Content-Type": "application/json"})
        assert response.status_code == 422 and response.json()["error"].startswith(f"{field}: not valid text")


@pytest.mark.parametrize("query", ["limit=²", "limit=0", "limit=-1", "limit=1e3", "before=x", "before=٣",
                                   "quantity=exercise9.x", "quantity=%ED%A0%80"])
def test_odd_query_parameters_are_422(tmp_path, query):
    with _app(tmp_path) as client:
        response = client.get(f"/api/attempts?{query}", headers=TEACHER)
        assert response.status_code == 422 and response.json()["error"].startswith(query.partition("=")[0] + ": ")


@pytest.mark.parametrize("field, most", [("student", 100), ("variant", 40), ("code", 100)])
def test_the_short_fields_have_short_limits(tmp_path, field, most):
    with _app(tmp_path) as client:
        body = {"quantity": RIGHT[0], "answer": RIGHT[1], field: "x" * (most + 1)}
        response = client.post("/api/check", json=body)
        assert response.status_code == 422 and f"{field}: at most {most} characters" in response.json()["error"]


@pytest.mark.parametrize("path", ["/", "/page.js", "/teacher", "/api/attempts", "/nowhere"])
def test_every_response_has_the_security_headers(tmp_path, path):
    with _app(tmp_path) as client:
        headers = client.get(path).headers
        assert headers["content-security-policy"] == CSP and "unsafe-inline" not in CSP
        assert "frame-ancestors 'none'" in CSP and "script-src 'self'" in CSP
        assert headers["x-content-type-options"] == "nosniff" and headers["referrer-policy"] == "no-referrer"


def test_the_pages_have_no_inline_script_or_style_the_policy_would_block(tmp_path):
    with _app(tmp_path) as client:
        client.post("/api/check", json={"quantity": RIGHT[0], "answer": RIGHT[1], "student": "ada"})
        for text in (client.get("/").text, client.get("/teacher").text, client.get("/teacher", headers=TEACHER).text):
            assert "<style" not in text and " style=" not in text and "javascript:" not in text
            assert text.count("<script") == text.count('<script src="/')


def test_a_trailing_slash_is_not_redirected_to_the_host_the_request_names(tmp_path):
    with _app(tmp_path) as client:
        response = client.get("/teacher/", headers={"Host": "evil.example"}, follow_redirects=False)
        assert response.status_code == 404 and "location" not in response.headers


def test_a_read_only_database_fails_at_start_with_one_line(tmp_path, monkeypatch, capsys):
    from derivations.cli import main

    path = tmp_path / "attempts.sqlite3"
    store.connect(str(path)).close()
    real = store.sqlite3.connect
    monkeypatch.setattr(store.sqlite3, "connect", lambda p, **kw: real(f"file:{p}?mode=ro", uri=True, **kw))
    assert main(["serve", "--teacher-token", "long-enough-token", "--db", str(path)]) == 2
    error = capsys.readouterr().err
    assert "--db:" in error and "cannot be written" in error and error.count("\n") == 1


def test_a_database_removed_under_the_server_is_503_not_500(tmp_path):
    with _app(tmp_path) as client:
        assert client.post("/api/check", json={"quantity": RIGHT[0], "answer": RIGHT[1]}).status_code == 200
        (tmp_path / "attempts.sqlite3").unlink()
        response = client.post("/api/check", json={"quantity": RIGHT[0], "answer": "2"})
        assert response.status_code == 503 and "could not be saved" in response.json()["error"]


def test_paging_walks_every_attempt_once(tmp_path):
    with _app(tmp_path) as client:
        for n in range(7):
            client.post("/api/check", json={"quantity": RIGHT[0], "answer": str(n), "student": "ada"})
        seen, before = [], None
        for _ in range(10):  # bounded: 7 attempts, 3 a page
            page = client.get("/api/attempts", params={"limit": 3, **({"before": before} if before else {})},
                              headers=TEACHER).json()
            seen += [a["id"] for a in page["attempts"]]
            before = page["older"]
            if before is None:
                break
        assert seen == sorted(seen, reverse=True) and len(set(seen)) == 7


ANSWERS = [("exercise1.cos_angle", "(1+√2)/3"), ("exercise1.cos_angle", "(1−√2)/3"), ("exercise1.z", "[1, 2, 3]"),
           ("exercise1.norm_x", "sqrt(2)"), ("exercise1.cos_angle", "=1+1"), ("exercise1.inner_xy", "@x")]


def test_the_export_grades_back_to_the_verdicts_the_page_gave(tmp_path):
    with _app(tmp_path) as client:
        given = []
        for k, (quantity, answer) in enumerate(ANSWERS):
            data = client.post("/api/check", json={"quantity": quantity, "answer": answer,
                                                   "student": ["=cmd|' /C calc'!A0", "bo"][k % 2]}).json()
            given.append((data["verdict"], data["code"]))
        response = client.get("/api/attempts.csv", headers=TEACHER)
        assert response.status_code == 200 and response.headers["content-type"].startswith("text/csv")
        assert client.get("/api/attempts.csv").status_code == 401
    assert response.content.startswith("\ufeff".encode())  # a spreadsheet then reads the √ as UTF-8
    text = response.content.decode("utf-8-sig")
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["student", "variant", "quantity", "answer", "verdict", "code", "score", "when", "verified",
                       "working"]
    assert all(not cell.startswith(("=", "+", "-", "@")) for row in rows for cell in row)
    assert [tuple(row[4:6]) for row in rows[1:]] == given and {row[8] for row in rows[1:]} == {"0"}
    header, submissions = parse_submissions(text)
    verdicts = grade(header, submissions, workers=1)
    assert [(v.verdict, v.code) for v in verdicts] == given


def test_the_teacher_page_shows_a_page_of_attempts_and_links_the_older(tmp_path):
    from derivations.serve import teacher

    with _app(tmp_path) as client:
        for n in range(teacher.PAGE + 5):  # the same answer: judged once, stored per student
            client.post("/api/check", json={"quantity": RIGHT[0], "answer": RIGHT[1], "student": f"s{n}\x1b[2J"})
        first = client.get("/teacher", headers=TEACHER).text
        assert first.count("<tr>") - 1 == teacher.PAGE and "Newest</a>" not in first
        older = first.split('href="/teacher?before=')[1].split('"')[0]
        second = client.get(f"/teacher?before={older}", headers=TEACHER).text
        assert second.count("<tr>") - 1 == 5 and "?before=" not in second and "Newest</a>" in second
        assert "s0\\x1b[2J" in second and "\x1b" not in first + second  # names shown, never sent raw


def test_a_preview_does_not_tell_a_known_code_from_an_unknown_one(tmp_path):
    with _app(tmp_path, roster=ROSTER, rates=CLASSROOM) as client:
        body = {"quantity": "exercise2.case", "answer": "tangent"}
        shown = [client.post("/api/preview", json={**body, "code": code}).json() for code in ("k3x9", "nope", "")]
        assert shown[0] == shown[1] == shown[2] and "depends on the numbers" in shown[0]["message"]
        for n in range(CLASSROOM.failures_per_address.burst + 2):  # unknown codes in previews are not failures
            assert client.post("/api/preview", json={**body, "code": f"guess{n}"}).status_code == 200
        assert client.post("/api/check", json={**body, "code": "k3x9"}).status_code == 200
