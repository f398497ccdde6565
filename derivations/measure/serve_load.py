"""Latency of ``derivations serve`` under a class: concurrent clients checking a mix of answers, then a flood.

Run ``python -m derivations.measure.serve_load [--clients 16] [--rounds 10] [--flood 6] [--seconds 20]``: it
starts a server on a free loopback port with a temporary database and, each client from a loopback address of its
own (127.0.0.k, as students on a network), runs the mix twice (every client repeating the class's common answers,
then every answer distinct so that none is remembered); then ``--flood`` clients post previews with variant ids
never seen before as fast as they are answered, while one normal student loads the page every second and checks
a new answer every two; its page loads and checks are reported with the flood and without. Prints medians and
p95s in seconds. Standard library only; the server is a separate process, as in a classroom.
"""

import argparse
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

MIX = [  # (quantity, answer): right, wrong, hostile, slow to refute, oversized
    ("exercise1.cos_angle", "(1+√2)/3"),
    ("exercise1.cos_angle", "(1−√2)/3"),
    ("exercise1.z", "(1, −√2, √2−1)"),
    ("exercise1.z", "[1, sqrt(2), sqrt(2)-1]"),
    ("exercise2.t_near", "a - b"),
    ("exercise1.norm_z", "sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)"),
    ("exercise1.cos_angle", "__import__('os').system('true')"),
    ("exercise1.cos_angle", "9^9^9^9"),
    ("exercise1.angle", "cos⁻¹((1+√2)/3)"),
    ("exercise1.cos_angle", "1" * 70_000),
]


class Client:
    """HTTP/1.1 to the server from the loopback address 127.0.0.(k + 2), reconnecting when the server closes."""

    def __init__(self, port, k, timeout=60):
        self.port, self.source, self.timeout, self.connection = port, (f"127.0.0.{k + 2}", 0), timeout, None

    def request(self, method, path, payload=None):
        """(status, seconds) of one request; status 0 when the connection failed."""
        body = None if payload is None else json.dumps(payload).encode()
        headers = {"Content-Type": "application/json"} if body is not None else {}
        started = time.monotonic()
        for _ in range(2):  # bounded: one retry on a connection the server closed while idle
            try:
                if self.connection is None:
                    self.connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=self.timeout,
                                                                 source_address=self.source)
                self.connection.request(method, path, body=body, headers=headers)
                response = self.connection.getresponse()
                response.read()
                return response.status, time.monotonic() - started
            except (OSError, http.client.HTTPException):
                self.close()
        return 0, time.monotonic() - started

    def close(self):
        if self.connection is not None:
            self.connection.close()
        self.connection = None


def run(port, clients, rounds, distinct):
    """(status, seconds) of every check: ``clients`` threads, ``rounds`` checks each (students and addresses of
    their own in each run, so that one run's checks do not spend the next one's rate)."""
    results, lock, first = [], threading.Lock(), clients if distinct else 0

    def client(k):
        session, k = Client(port, first + k), first + k
        for i in range(rounds):
            quantity, answer = MIX[(k + i) % len(MIX)]
            if distinct:
                n = 1000 * k + i + 2
                answer = f"{n}/{n}*({answer})"
            found = session.request("POST", "/api/check", {"quantity": quantity, "answer": answer,
                                                           "student": f"s{k}"})
            with lock:
                results.append(found)
        session.close()

    _together([threading.Thread(target=client, args=(k,)) for k in range(clients)])
    return results


def flood(port, flooders, seconds, new):
    """A normal student's page loads and checks, with ``flooders`` posting previews of fresh variant ids meanwhile
    (none when 0): ({"page": [(status, s)], "check": [...]}, statuses of the flood). The student's answers are
    new to the server (``new`` tells runs apart), so every check is judged."""
    stop, lock, flooded, student = threading.Event(), threading.Lock(), {}, {"page": [], "check": []}

    def flooder(k):
        session, n = Client(port, 100 + k, timeout=30), 0
        while not stop.is_set():
            n += 1
            status, _ = session.request("POST", "/api/preview", {"quantity": "exercise1.z", "answer": "[1, 2, 3]",
                                                                 "variant": f"{7000 + k}-{n}"})
            with lock:
                flooded[status] = flooded.get(status, 0) + 1
        session.close()

    def normal():
        session, started = Client(port, 200 + new), time.monotonic()
        for second in range(int(seconds)):
            time.sleep(max(0.0, started + second - time.monotonic()))
            student["page"].append(session.request("GET", "/"))
            if second % 2 == 0:
                n = 1000 * new + second + 2
                student["check"].append(session.request("POST", "/api/check", {
                    "quantity": "exercise1.cos_angle", "answer": f"{n}/{n}*(1+√2)/3", "student": f"normal{new}"}))
        session.close()
        stop.set()

    _together([threading.Thread(target=normal)] + [threading.Thread(target=flooder, args=(k,))
                                                     for k in range(flooders)])
    return student, flooded


def _together(threads):
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()


def summary(results):
    """Counts by status; median and p95 of the answered (200) requests."""
    times = sorted(seconds for status, seconds in results if status == 200)
    statuses = {}
    for status, _ in results:
        statuses[status] = statuses.get(status, 0) + 1
    if not times:
        return {"statuses": statuses, "median": float("nan"), "p95": float("nan")}
    return {"statuses": statuses, "median": statistics.median(times), "p95": times[int(0.95 * (len(times) - 1))]}


def _free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _line(label, found):
    return f"{label}: median {found['median']:.3f} s, p95 {found['p95']:.3f} s, statuses {found['statuses']}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clients", type=int, default=16)
    parser.add_argument("--rounds", type=int, default=10, help="checks per client (10: a student's burst)")
    parser.add_argument("--flood", type=int, default=6, help="clients flooding previews of fresh variants (6)")
    parser.add_argument("--seconds", type=float, default=20, help="how long the normal student works (20)")
    parser.add_argument("--workers", type=int, help="the server's --workers (its default when absent)")
    args = parser.parse_args(argv)
    port = _free_port()
    with tempfile.TemporaryDirectory() as directory:
        command = [sys.executable, "-m", "derivations", "serve", "--port", str(port), "--db",
                   os.path.join(directory, "attempts.sqlite3"), "--teacher-token", "load-test-token",
                   *(["--workers", str(args.workers)] if args.workers else [])]
        server = subprocess.Popen(command, stdout=subprocess.DEVNULL)
        try:
            probe = Client(port, 0, timeout=1)
            for _ in range(300):  # bounded: the server answers within a minute
                if probe.request("GET", "/")[0] == 200:
                    break
                time.sleep(0.2)
            probe.close()
            for distinct in (False, True):
                kind = "every answer distinct" if distinct else "the class's common answers"
                print(_line(f"{args.clients} clients × {args.rounds}, {kind}",
                            summary(run(port, args.clients, args.rounds, distinct))), flush=True)
            for flooders in (0, args.flood):
                student, flooded = flood(port, flooders, args.seconds, new=flooders)
                during = f"during a flood of previews of fresh variants from {flooders} clients" if flooders else \
                    "with no flood"
                print(_line(f"a normal student's page, {during}", summary(student["page"])))
                print(_line(f"a normal student's check, {during}", summary(student["check"])))
                if flooders:
                    print(f"the flood's statuses: {dict(sorted(flooded.items()))}", flush=True)
        finally:
            server.terminate()
            server.wait(timeout=30)


if __name__ == "__main__":
    main()
