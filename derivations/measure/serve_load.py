"""Latency of ``derivations serve`` under a class: N concurrent clients checking a mix of answers over loopback.

Run ``python -m derivations.measure.serve_load [--clients 16] [--rounds 20]``: it starts a server on a free
loopback port with a temporary database, runs the mix twice (every client repeating the class's common answers,
then every answer distinct so that none is remembered) and prints the median and p95 of each, in seconds.
Standard library only; the server is a separate process, as in a classroom.
"""

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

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


def _post(url, payload, timeout=60):
    request = urllib.request.Request(url, data=json.dumps(payload).encode(), method="POST",
                                     headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response:
            return response.status
    except urllib.error.HTTPError as error:
        return error.code


def run(url, clients, rounds, distinct):
    """(status, seconds) of every request: ``clients`` threads, ``rounds`` requests each."""
    results, lock = [], threading.Lock()

    def client(k):
        for i in range(rounds):
            quantity, answer = MIX[(k + i) % len(MIX)]
            if distinct:
                n = 1000 * k + i + 2
                answer = f"{n}/{n}*({answer})"
            started = time.monotonic()
            status = _post(url + "/api/check", {"quantity": quantity, "answer": answer, "student": f"s{k}"})
            with lock:
                results.append((status, time.monotonic() - started))

    threads = [threading.Thread(target=client, args=(k,)) for k in range(clients)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return results


def summary(results):
    """Counts by status; median and p95 of the checked (200) requests."""
    times = sorted(seconds for status, seconds in results if status == 200)
    statuses = {}
    for status, _ in results:
        statuses[status] = statuses.get(status, 0) + 1
    return {"statuses": statuses, "median": statistics.median(times), "p95": times[int(0.95 * (len(times) - 1))]}


def _free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clients", type=int, default=16)
    parser.add_argument("--rounds", type=int, default=20)
    parser.add_argument("--workers", type=int, help="the server's --workers (its default when absent)")
    args = parser.parse_args(argv)
    port = _free_port()
    with tempfile.TemporaryDirectory() as directory:
        command = [sys.executable, "-m", "derivations", "serve", "--port", str(port), "--db",
                   os.path.join(directory, "attempts.sqlite3"), "--teacher-token", "load-test-token",
                   *(["--workers", str(args.workers)] if args.workers else [])]
        server = subprocess.Popen(command, stdout=subprocess.DEVNULL)
        try:
            url = f"http://127.0.0.1:{port}"
            for _ in range(300):
                try:
                    urllib.request.urlopen(url + "/", timeout=1).close()
                    break
                except OSError:
                    time.sleep(0.2)
            for distinct in (False, True):
                found = summary(run(url, args.clients, args.rounds, distinct))
                kind = "every answer distinct" if distinct else "the class's common answers"
                print(f"{args.clients} clients × {args.rounds}, {kind}: median {found['median']:.3f} s, "
                      f"p95 {found['p95']:.3f} s, statuses {found['statuses']}")
        finally:
            server.terminate()
            server.wait(timeout=30)


if __name__ == "__main__":
    main()
