"""A real ``derivations serve`` on loopback for the tests: started as a process, waited for, stopped by its pid."""

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx

from .credentials import TOKEN

ROOT = Path(__file__).resolve().parents[2]
# The command line, once the serve modules' bounds in argv[1] are set (JSON: {"connections.REQUEST_SECONDS": 1}).
BOUNDED = """import json, sys
from derivations.cli import main
from derivations.serve import app, connections
modules = {"app": app, "connections": connections}
for name, value in json.loads(sys.argv[1]).items():
    module, bound = name.split(".")
    getattr(modules[module], bound)  # a bound the server has: a misspelt one stops the start
    setattr(modules[module], bound, value)
sys.exit(main(sys.argv[2:]))
"""


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class Server:
    """``derivations serve`` on 127.0.0.1 with the SQLite file ``db``, its ``bounds`` ({"module.NAME": value} of
    derivations.serve's app and connections) set first; ``url`` once it answers."""

    def __init__(self, db, port=None, options=(), bounds=None):
        self.db, self.port, self.options, self.bounds = str(db), port or free_port(), list(options), bounds
        self.url = f"http://127.0.0.1:{self.port}"
        self.process = None

    def start(self, wait=60.0):
        launch = ["-m", "derivations"] if self.bounds is None else ["-c", BOUNDED, json.dumps(self.bounds)]
        command = [sys.executable, *launch, "serve", "--port", str(self.port), "--db", self.db,
                   "--teacher-token", TOKEN, *self.options]
        self.process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                        env={**os.environ, "PYTHONPATH": str(ROOT)})
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline:  # bounded: the server answers within ``wait`` or the test fails
            if self.process.poll() is not None:
                raise RuntimeError(f"the server exited: {self.process.stderr.read().decode()[-2000:]}")
            try:
                if httpx.get(self.url + "/", timeout=1.0).status_code == 200:
                    return self
            except httpx.HTTPError:
                time.sleep(0.2)
        self.stop()
        raise RuntimeError(f"the server did not answer within {wait} s")

    def workers(self):
        """The pids of the server's child processes (its guarded workers) now."""
        found = []
        for task in os.listdir(f"/proc/{self.process.pid}/task"):
            with open(f"/proc/{self.process.pid}/task/{task}/children") as children:
                found += [int(pid) for pid in children.read().split()]
        return found

    def kill(self):
        """SIGKILL: no shutdown handler runs."""
        os.kill(self.process.pid, signal.SIGKILL)
        self.process.wait(timeout=30)

    def stop(self):
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.kill()
        if self.process is not None and self.process.stderr:
            self.process.stderr.close()


def client(url, k, **options):
    """An httpx client from the loopback address 127.0.0.(k + 2): each simulated student has an address of its own."""
    transport = httpx.HTTPTransport(local_address=f"127.0.0.{k + 2}")
    return httpx.Client(base_url=url, transport=transport, **options)


def alive(pid):
    """True while ``pid`` runs (a zombie counts as dead)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rpartition(")")[2].split()[0] != "Z"
    except FileNotFoundError:
        return False
