"""The practice app in-process: its page, preview and check, every refusal with its status and a JSON message."""

import asyncio
import json
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("starlette", reason="the serve extra is not installed (pip install -e '.[serve]')")

with warnings.catch_warnings():  # Starlette 1.x would rather drive its TestClient with httpx2; httpx does the same job
    warnings.filterwarnings("ignore", "Using `httpx` with `starlette.testclient` is deprecated")
    from starlette.testclient import TestClient  # noqa: E402

from derivations.serve.admission import Gate  # noqa: E402
from derivations.serve.app import MAX_BODY, Rejected, create_app  # noqa: E402

from .credentials import OPEN, TOKEN  # noqa: E402


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    app = create_app(str(tmp_path_factory.mktemp("serve") / "attempts.sqlite3"), TOKEN, rates=OPEN)
    with TestClient(app, base_url="http://127.0.0.1") as client:
        yield client


def test_the_page_has_every_control_grouped_by_exercise(client):
    page = client.get("/").text
    for element in ('id="quantity"', 'id="variant"', 'id="student"', 'id="answer"', 'id="preview"', 'id="verdict"'):
        assert element in page
    assert '<optgroup label="exercise1">' in page and '<optgroup label="exercise2">' in page
    assert 'value="exercise2.t_near" data-about="value, scalar; symbols: c1, c2, c3' in page
    assert "http://" not in page.replace("http://www.w3.org", "") and "https://" not in page  # offline: no CDN


def test_preview_shows_the_students_structure_as_mathml(client):
    data = client.post("/api/preview", json={"quantity": "exercise1.cos_angle", "answer": "(1+√2)/3"}).json()
    assert data["interpreted"]["text"] == "(1 + √2)/3"
    assert data["interpreted"]["mathml"].startswith("<math") and "<mfrac>" in data["interpreted"]["mathml"]


def test_the_case_is_offered_only_with_a_variant_and_says_why(client):
    page = client.get("/").text
    option = page.split('value="exercise2.case"')[1].split("</option>")[0]
    assert "data-needs-variant disabled" in option and "needs your variant" in option and "(with a variant)" in option


@pytest.mark.parametrize("body, field, expected", [
    ({"quantity": "exercise2.t_near", "answer": "13/3", "variant": "2026-0"}, "text", "13/3"),
    ({"quantity": "exercise2.t_near", "answer": "d1", "variant": "2026-0"}, "message", "unknown name 'd1'"),
    ({"quantity": "exercise2.t_near", "answer": "13/3", "variant": "7-x"}, "message", "variant: expected an id"),
    ({"quantity": "exercise2.case", "answer": "Tangent", "variant": "2026-0"}, "text", "tangent"),
    ({"quantity": "exercise2.case", "answer": "tangent"}, "message", "depends on the numbers"),
    ({"quantity": "exercise2.case", "answer": "touching", "variant": "2026-0"}, "message", "one of secant, tangent"),
])
def test_preview_reads_an_answer_as_check_does_for_the_variant_given(client, body, field, expected):
    response = client.post("/api/preview", json=body)
    assert response.status_code == 200
    data = response.json()
    shown = data["interpreted"]["text"] if field == "text" else data["message"]
    assert expected in shown and (data["interpreted"] is None) == (field == "message")


def test_the_case_is_checked_against_the_variant(client):
    body = {"quantity": "exercise2.case", "answer": "tangent", "variant": "2026-0"}
    assert client.post("/api/check", json=body).json()["verdict"] == "correct"
    body = {"quantity": "exercise2.case", "answer": "tangent"}
    assert "depends on the numbers" in client.post("/api/check", json=body).json()["feedback"]


def test_preview_of_an_unreadable_answer_is_the_parsers_message(client):
    response = client.post("/api/preview", json={"quantity": "exercise1.cos_angle", "answer": "1/3(1+√2)"})
    assert response.status_code == 200
    assert response.json() == {"interpreted": None, "message": response.json()["message"]}
    assert "(1/3)*(1 + sqrt(2)) or 1/(3*(1 + sqrt(2)))" in response.json()["message"]


def test_check_gives_the_cli_json_plus_interpreted_and_the_attempt(client):
    data = client.post("/api/check", json={"quantity": "exercise1.z", "answer": "[1, sqrt(2), sqrt(2)-1]",
                                           "student": "ada", "variant": ""}).json()
    assert {"verdict", "code", "feedback", "exact", "interpreted", "attempt"} <= set(data)
    assert data["code"] == "incorrect" and "entries 1 and 3 are right; entry 2 is not" in data["feedback"]
    stored = client.get("/api/attempts", headers={"Authorization": f"Bearer {TOKEN}"}).json()
    mine = next(a for a in stored["attempts"] if a["id"] == data["attempt"])
    assert (mine["student"], mine["quantity"], mine["code"]) == ("ada", "exercise1.z", "incorrect")
    assert stored["counts"]["exercise1.z"]["incorrect"] >= 1


@pytest.mark.parametrize("answer", ["__import__('os').system('true')", "⟨" * 60, "1" * 3000, "\x00", "√" * 3000,
                                    "(1, 2, 3)", "1/2x"], ids=range(7))
def test_hostile_answers_are_invalid_verdicts_not_errors(client, answer):
    response = client.post("/api/check", json={"quantity": "exercise1.cos_angle", "answer": answer})
    assert response.status_code == 200 and response.json()["verdict"] == "invalid"
    assert client.post("/api/preview", json={"quantity": "exercise1.cos_angle", "answer": answer}).status_code == 200


@pytest.mark.parametrize("body, status, message", [
    (b"x" * (MAX_BODY + 1), 413, "larger than 65536 bytes"),
    (b'{"quantity": ', 400, "not JSON"),
    (b"\xff\xfe", 400, "not JSON"),
    (b"[1, 2]", 400, "must be a JSON object"),
    (b"[" * 60_000 + b"]" * 60_000, 413, "larger than 65536 bytes"),
    (b"[" * 30_000 + b"]" * 30_000, 400, "nests too deeply"),
    (b'{"a": ' * 5_000 + b"1" + b"}" * 5_000, 400, "nests too deeply"),
    (b'{"quantity": "exercise1.cos_angle"}', 422, "answer: this field is required"),
    (b'{"answer": "1"}', 422, "quantity: this field is required"),
    (b'{"quantity": "exercise1.cos_angle", "answer": 3}', 422, "answer: expected a string, got int"),
    (b'{"quantity": "exercise9.x", "answer": "1"}', 422, "quantity: unknown quantity 'exercise9.x'"),
    (b'{"quantity": "exercise1.cos_angle", "answer": "1", "student": ["a"]}', 422, "student: expected a string"),
])
@pytest.mark.parametrize("path", ["/api/check", "/api/preview"])
def test_bad_requests_get_their_status_and_a_json_message(client, path, body, status, message):
    response = client.post(path, content=body, headers={"Content-Type": "application/json"})
    assert response.status_code == status
    assert message in response.json()["error"]


def test_a_field_beyond_its_bound_is_422(client):
    response = client.post("/api/check", json={"quantity": "exercise1.cos_angle", "answer": "1" * 5000})
    assert response.status_code == 422 and "answer: at most 4096 characters" in response.json()["error"]


def test_a_body_streamed_without_its_length_is_bounded_too(client):
    chunks = iter([b"{" + b" " * MAX_BODY, b"}"])
    response = client.post("/api/check", content=chunks, headers={"Content-Type": "application/json"})
    assert response.status_code == 413


@pytest.mark.parametrize("content_type", [None, "text/plain", "application/x-www-form-urlencoded"])
def test_a_body_not_declared_as_json_is_415(client, content_type):
    headers = {"Content-Type": content_type} if content_type else {}
    body = b'{"quantity": "exercise1.cos_angle", "answer": "1"}'
    response = client.post("/api/check", content=body, headers=headers)
    assert response.status_code == 415 and "Content-Type: application/json" in response.json()["error"]


def test_a_bug_is_a_json_500_and_the_next_request_is_served(tmp_path, monkeypatch):
    import derivations.serve.app as served

    def broken(*args, **kwargs):
        raise RuntimeError("a bug")

    monkeypatch.setattr(served, "check", broken)
    with TestClient(create_app(str(tmp_path / "a.sqlite3"), TOKEN, rates=OPEN), raise_server_exceptions=False) as fresh:
        response = fresh.post("/api/check", json={"quantity": "exercise1.cos_angle", "answer": "1"})
        assert response.status_code == 500 and response.json() == {"error": "internal error: RuntimeError"}
        assert fresh.post("/api/preview", json={"quantity": "exercise1.cos_angle", "answer": "1"}).status_code == 200


@pytest.mark.parametrize("variant, message", [("v9", "variant: expected an id SEED-NUMBER"),
                                              ("2026-0 x", "variant: expected an id SEED-NUMBER")])
def test_a_mistyped_variant_is_a_form_error_not_an_attempt(client, variant, message):
    before = client.get("/api/attempts", headers={"Authorization": f"Bearer {TOKEN}"}).json()["attempts"]
    response = client.post("/api/check", json={"quantity": "exercise1.cos_angle", "answer": "1", "variant": variant})
    assert response.status_code == 422 and message in response.json()["error"]
    after = client.get("/api/attempts", headers={"Authorization": f"Bearer {TOKEN}"}).json()["attempts"]
    assert after[:1] == before[:1]


@pytest.mark.parametrize("headers", [{}, {"Authorization": "Bearer wrong-token"}, {"Authorization": TOKEN},
                                     {"Authorization": f"Basic {TOKEN}"}, {"Authorization": f"Bearer {TOKEN}x"}])
def test_teacher_endpoints_refuse_without_the_right_token(client, headers):
    response = client.get("/api/attempts", headers=headers)
    assert response.status_code == 401 and "Bearer" in response.json()["error"]
    page = client.get("/teacher", headers=headers)
    assert page.status_code == 401 and 'id="token"' in page.text  # a sign-in form, no attempts
    assert "attempts</h1>" not in page.text


def test_the_teacher_page_counts_and_plots_with_the_token(client):
    client.post("/api/check", json={"quantity": "exercise1.cos_angle", "answer": "(1+√2)/3", "student": "<b>bo</b>"})
    page = client.get("/teacher", headers={"Authorization": f"Bearer {TOKEN}"})
    assert page.status_code == 200
    assert "<svg" in page.text and "exercise1.cos_angle" in page.text
    assert "&lt;b&gt;bo&lt;/b&gt;" in page.text and "<b>bo</b>" not in page.text  # a student's text is escaped


def test_a_short_teacher_token_is_refused(tmp_path):
    with pytest.raises(ValueError, match="token"):
        create_app(str(tmp_path / "a.sqlite3"), "short")


def test_the_gate_refuses_beyond_its_queue_with_503():
    async def scenario():
        gate, release, results = Gate(1, 1, busy=lambda n: Rejected(503, f"{n} in line")), asyncio.Event(), []

        async def hold():
            async with gate:
                await release.wait()
                results.append("done")

        holders = [asyncio.create_task(hold()) for _ in range(2)]  # one running, one waiting
        await asyncio.sleep(0)
        with pytest.raises(Rejected) as refused:
            async with gate:
                pass
        release.set()
        await asyncio.gather(*holders)
        return refused.value.status, results, gate.admitted

    status, results, admitted = asyncio.run(scenario())
    assert (status, results, admitted) == (503, ["done", "done"], 0)


def test_json_answers_round_trip_unicode(client):
    raw = json.dumps({"quantity": "exercise1.z", "answer": "(1, −√2, √2−1)"}).encode()
    data = client.post("/api/check", content=raw, headers={"Content-Type": "application/json; charset=utf-8"}).json()
    assert data["verdict"] == "correct" and "read (1, −√2, √2−1) as a vector" in data["feedback"]


JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=20),
                    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=8), inner, max_size=3),
                    max_leaves=10)
FIELDS = st.fixed_dictionaries({}, optional={"quantity": st.sampled_from(["exercise1.cos_angle", "exercise1.z", "x"])
                                             | JSON, "answer": st.text(max_size=40) | JSON, "variant": JSON,
                                             "student": JSON})


@settings(max_examples=60, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["/api/check", "/api/preview"]), FIELDS | JSON)
def test_random_json_bodies_never_get_a_5xx(client, path, body):
    response = client.post(path, content=json.dumps(body), headers={"Content-Type": "application/json"})
    assert response.status_code in (200, 400, 422), (body, response.text)
    assert isinstance(response.json(), dict)


def test_a_lane_lets_one_build_through_at_a_time_within_the_gates_bound():
    from derivations.serve.admission import Lane

    async def scenario():
        gate = Gate(3, 1, busy=lambda n: Rejected(503, f"{n} in line"))
        lane, release, running, most = Lane(gate, 1), asyncio.Event(), [], []

        async def build():
            async with lane:
                running.append(1)
                most.append(len(running))
                await release.wait()
                running.pop()

        builds = [asyncio.create_task(build()) for _ in range(3)]
        await asyncio.sleep(0)
        check_ran = False
        async with gate:  # a check still gets a worker while builds wait in their lane
            check_ran = True
        with pytest.raises(Rejected):  # 3 builds admitted + this one = the bound of 4
            async with gate:
                async with gate:
                    pass
        release.set()
        await asyncio.gather(*builds)
        return check_ran, max(most), gate.admitted

    assert asyncio.run(scenario()) == (True, 1, 0)
