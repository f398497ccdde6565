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
