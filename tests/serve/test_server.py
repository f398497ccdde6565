"""A real server on loopback under 16 concurrent clients, then killed with SIGKILL: nothing acknowledged is lost,
no worker outlives it, and a restart on the same port binds at once."""

import statistics
import threading
import time

import pytest

pytest.importorskip("uvicorn", reason="the serve extra is not installed (pip install -e '.[serve]')")

import httpx  # noqa: E402

from .server import TOKEN, Server, alive, client  # noqa: E402

CLIENTS = 16
ANSWERS = [  # (quantity, answer): right, wrong, hostile, oversized
    ("exercise1.cos_angle", "(1+√2)/3"),
    ("exercise1.cos_angle", "(1−√2)/3"),
    ("exercise1.z", "(1, −√2, √2−1)"),
    ("exercise1.z", "[1, sqrt(2), sqrt(2)-1]"),
    ("exercise2.t_near", "a - b"),
    ("exercise1.norm_z", "sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)"),
    ("exercise1.cos_angle", "__import__('os').system('true')"),
    ("exercise1.cos_angle", "9^9^9^9"),
    ("exercise1.cos_angle", "(" * 300 + ")" * 300),
    ("exercise1.cos_angle", "1" * 70_000),  # a body beyond 64 KiB: 413
]


def _client(url, rounds, offset, results, acknowledged, stop):
    with client(url, offset, timeout=30.0) as session:
        for i in range(rounds):  # bounded
            if stop.is_set():
                return
            quantity, answer = ANSWERS[(offset + i) % len(ANSWERS)]
            started = time.monotonic()
            try:
                response = session.post("/api/check", json={"quantity": quantity, "answer": answer,
                                                           "student": f"s{offset}"})
            except httpx.HTTPError:  # the server was killed under us: this answer was never acknowledged
                return
            results.append((response.status_code, time.monotonic() - started))
            if response.status_code == 200:
                acknowledged.append(response.json()["attempt"])


def _load(url, rounds, stop=None):
    results, acknowledged, stop = [], [], stop or threading.Event()
    threads = [threading.Thread(target=_client, args=(url, rounds, k, results, acknowledged, stop))
               for k in range(CLIENTS)]
    for thread in threads:
        thread.start()
    return threads, results, acknowledged


def _stored(url):
    response = httpx.get(url + "/api/attempts", params={"limit": 10_000},
                         headers={"Authorization": f"Bearer {TOKEN}"}, timeout=30)
    assert response.status_code == 200
    return {row["id"] for row in response.json()["attempts"]}


def test_sixteen_clients_get_no_5xx_and_every_attempt_is_stored(tmp_path):
    server = Server(tmp_path / "attempts.sqlite3").start()
    try:
        threads, results, acknowledged = _load(server.url, rounds=3)
        for thread in threads:
            thread.join(timeout=120)
        assert not any(thread.is_alive() for thread in threads)
        statuses = [status for status, _ in results]
        assert len(results) == CLIENTS * 3 and all(status < 500 for status in statuses), statuses
        assert statuses.count(413) >= 1 and statuses.count(200) >= CLIENTS
        times = sorted(seconds for status, seconds in results if status == 200)
        p95 = times[int(0.95 * (len(times) - 1))]
        print(f"\n{len(times)} checks by {CLIENTS} clients: median {statistics.median(times):.3f} s, p95 {p95:.3f} s")
        assert server.workers() == []  # every guarded worker was reaped with its check
        assert set(acknowledged) <= _stored(server.url)
        assert len(set(acknowledged)) == len(acknowledged)
        assert httpx.get(server.url + "/api/attempts", timeout=10).status_code == 401
        assert httpx.get(server.url + "/api/attempts", headers={"Authorization": "Bearer nope-nope"},
                         timeout=10).status_code == 401
    finally:
        server.stop()


def test_kill_9_during_load_loses_no_acknowledged_attempt(tmp_path):
    db = tmp_path / "attempts.sqlite3"
    server = Server(db).start()
    stop = threading.Event()
    try:
        threads, results, acknowledged = _load(server.url, rounds=40, stop=stop)
        deadline = time.monotonic() + 60
        while len(acknowledged) < 2 * CLIENTS and time.monotonic() < deadline:  # bounded wait for load to build
            time.sleep(0.05)
        server.kill()
        stop.set()
        for thread in threads:
            thread.join(timeout=60)
        assert not any(thread.is_alive() for thread in threads)
        assert len(acknowledged) >= 2 * CLIENTS
    finally:
        server.stop()
    restarted = Server(db, port=server.port).start()
    try:
        stored = _stored(restarted.url)
        missing = set(acknowledged) - stored
        assert not missing, f"{len(missing)} acknowledged attempts lost"
    finally:
        restarted.stop()


SLOW = "sqrt(6-2*sqrt(2))*cos(pi/17)^2 + sqrt(6-2*sqrt(2))*sin(pi/17)^2"  # unbounded, a proof of over 25 s


def test_a_restart_right_after_kill_9_mid_check_binds_at_once(tmp_path):
    db = tmp_path / "attempts.sqlite3"
    server = Server(db).start()
    stop, workers = threading.Event(), []

    def slow(k):
        with client(server.url, k, timeout=30.0) as session:
            for n in range(20):  # bounded
                if stop.is_set():
                    return
                try:
                    session.post("/api/check", json={"quantity": "exercise1.norm_z", "student": f"slow{k}",
                                                     "answer": f"{n + 2}/{n + 2}*({SLOW})"})
                except httpx.HTTPError:
                    return

    threads = [threading.Thread(target=slow, args=(k,)) for k in range(3)]
    try:
        for thread in threads:
            thread.start()
        for _ in range(600):  # bounded: wait until a check's worker is running
            workers = server.workers()
            if workers:
                break
            time.sleep(0.05)
        assert workers, "no guarded worker was seen"
        server.kill()
    finally:
        stop.set()
        for thread in threads:
            thread.join(timeout=60)
        server.stop()
    started = time.monotonic()
    restarted = Server(db, port=server.port).start()  # raises if the port were still held
    try:
        print(f"\nrestart after kill -9 mid-check: up in {time.monotonic() - started:.2f} s")
        assert httpx.get(restarted.url + "/", timeout=10).status_code == 200
        for _ in range(100):  # bounded: the orphaned workers got their parent-death signal
            if not any(alive(pid) for pid in workers):
                break
            time.sleep(0.1)
        assert not any(alive(pid) for pid in workers)
    finally:
        restarted.stop()


WORKINGS = [("exercise1.norm_z", "√(6 − 2√2)", "‖z‖\n= √(⟨z, z⟩)\n= √(1 + 2 + (√2 − 1)²)\n= √(6 − 2√2)"),
            ("exercise1.norm_z", "√(6 + 2√2)", "‖z‖\n= √(⟨z, z⟩)\n= √(3 + 2√2)"),
            ("exercise2.t_far", "a + √(r² − D²)", "(t − a)² = r² − D²\n⇔ t = a ± √(r² − D²)\n⇒ t = a + √(r² − D²)"),
            ("exercise1.z", "x × y", "__import__('os').system('true')\n= x × y")]


def test_workings_on_a_real_server_over_an_old_database_survive_kill_9(tmp_path):
    import sqlite3

    db = tmp_path / "old.sqlite3"
    with sqlite3.connect(db) as old:  # a file written before the working column
        old.execute("CREATE TABLE attempts (id INTEGER PRIMARY KEY, at REAL NOT NULL, student TEXT NOT NULL, "
                    "variant TEXT NOT NULL, quantity TEXT NOT NULL, answer TEXT NOT NULL, verdict TEXT NOT NULL, "
                    "code TEXT NOT NULL, score REAL, feedback TEXT NOT NULL, verified INTEGER NOT NULL DEFAULT 0)")
        old.execute("INSERT INTO attempts (at, student, variant, quantity, answer, verdict, code, score, feedback) "
                    "VALUES (1.0, 'old', '', 'exercise1.norm_x', '2', 'incorrect', 'incorrect', 0, 'Not correct.')")
    old.close()
    server = Server(db).start()
    results = []

    def student(k):
        with client(server.url, k, timeout=60.0) as session:
            for quantity, answer, working in WORKINGS:  # bounded: four checks, each after its preview
                shown = session.post("/api/preview-working", json={"quantity": quantity, "working": working})
                checked = session.post("/api/check", json={"quantity": quantity, "answer": answer,
                                                           "working": working, "student": f"w{k}"})
                results.append((shown.status_code, checked.status_code, working, checked.json()))

    threads = [threading.Thread(target=student, args=(k,)) for k in range(4)]
    try:
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(timeout=240)
        assert not any(thread.is_alive() for thread in threads)
        assert {(shown, checked) for shown, checked, _, _ in results} == {(200, 200)}
        firsts = {(working.partition("\n")[0], data["working"]["first_wrong"]) for _, _, working, data in results}
        assert firsts == {("(t − a)² = r² − D²", None), ("__import__('os').system('true')", 1), ("‖z‖", None),
                          ("‖z‖", 3)}
        assert server.workers() == []
        server.kill()
    finally:
        server.stop()
    restarted = Server(db, port=server.port).start()
    try:
        rows = httpx.get(restarted.url + "/api/attempts", params={"limit": 100},
                         headers={"Authorization": f"Bearer {TOKEN}"}, timeout=30).json()["attempts"]
        by_id = {row["id"]: row for row in rows}
        assert all(by_id[data["attempt"]]["working"] == working for _, _, working, data in results)
        assert by_id[1]["student"] == "old" and by_id[1]["working"] is None
    finally:
        restarted.stop()
