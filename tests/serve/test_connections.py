"""Connections to a real server on loopback: a silent one and a slow one are closed; headers on every answer.

The server runs with its time bounds at a tenth of a classroom's (BOUNDS), so each test waits a second, not ten.
"""

import socket
import time

import pytest

pytest.importorskip("uvicorn", reason="the serve extra is not installed (pip install -e '.[serve]')")

import httpx  # noqa: E402

from derivations.serve import app, connections  # noqa: E402
from derivations.serve.headers import CSP  # noqa: E402

from .server import ROOT, Server  # noqa: E402

WITHIN = 30  # seconds the tests wait at most for the server to close a connection or answer
BOUNDS = {"connections.REQUEST_SECONDS": 1.0, "connections.KEEP_ALIVE_SECONDS": 0.5, "app.BODY_SECONDS": 1.0}
EVERY = 0.1  # seconds between a test's reads (and a trickle's bytes)


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    running = Server(tmp_path_factory.mktemp("connections") / "attempts.sqlite3", bounds=BOUNDS).start()
    yield running
    running.stop()


def test_a_classroom_server_keeps_the_bounds_the_readme_states():
    assert (connections.REQUEST_SECONDS, connections.KEEP_ALIVE_SECONDS, app.BODY_SECONDS) == (10, 5, 10)
    config = connections.config(None, "127.0.0.1", 8000)
    assert config.http is connections.Deadline and config.timeout_keep_alive == connections.KEEP_ALIVE_SECONDS
    readme = (ROOT / "README.md").read_text()
    assert f"64 KiB of JSON within {app.BODY_SECONDS} s; headers within {connections.REQUEST_SECONDS} s" in readme
    assert f"idle keep-alive closed after {connections.KEEP_ALIVE_SECONDS} s" in readme


def _closed_by_server(connection, trickle=b""):
    """True when the server closes ``connection`` within WITHIN seconds (bounded: one recv per EVERY at most)."""
    connection.settimeout(EVERY)
    deadline = time.monotonic() + WITHIN
    while time.monotonic() < deadline:
        try:
            if trickle:
                connection.sendall(trickle)
            if connection.recv(1024) == b"":
                return True
        except TimeoutError:
            continue
        except (ConnectionResetError, BrokenPipeError):
            return True
    return False


def test_a_connection_that_never_sends_a_request_is_closed(server):
    with socket.create_connection(("127.0.0.1", server.port)) as connection:
        assert _closed_by_server(connection)


def test_headers_sent_a_byte_at_a_time_are_cut_off(server):
    with socket.create_connection(("127.0.0.1", server.port)) as connection:
        connection.sendall(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n")
        assert _closed_by_server(connection, trickle=b"X")  # a header that never ends: ten bytes a second


def test_a_keep_alive_connection_idle_after_its_answer_is_closed(server):
    with socket.create_connection(("127.0.0.1", server.port)) as connection:
        connection.sendall(b"GET /page.css HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
        connection.settimeout(10)
        assert connection.recv(65536).startswith(b"HTTP/1.1 200")
        assert _closed_by_server(connection)


def test_a_body_that_never_arrives_is_408(server):
    with socket.create_connection(("127.0.0.1", server.port)) as connection:
        connection.sendall(b"POST /api/check HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                           b"Content-Length: 100\r\n\r\n{")
        connection.settimeout(WITHIN)
        assert connection.recv(65536).startswith(b"HTTP/1.1 408")


def test_the_real_server_sends_the_security_headers(server):
    response = httpx.get(server.url + "/", timeout=10)
    assert response.headers["content-security-policy"] == CSP
    assert response.headers["x-content-type-options"] == "nosniff" and "server" not in response.headers
