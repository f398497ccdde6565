"""The guarded worker: it holds nothing of its parent's, and it dies with its deadline even when the parent dies."""

import math
import os
import signal
import socket
import subprocess
import sys
import time

import pytest

from derivations.answers import guard

linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc and uses PR_SET_PDEATHSIG")


def _alive(pid):
    """True while ``pid`` runs (a zombie counts as dead)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rpartition(")")[2].split()[0] != "Z"
    except FileNotFoundError:
        return False


def _descriptors():
    yield sorted(int(fd) for fd in os.listdir("/proc/self/fd"))


@linux
def test_the_child_closes_every_inherited_descriptor_the_listening_socket_first():
    with socket.socket() as listening, open(os.devnull) as other:
        listening.bind(("127.0.0.1", 0))
        listening.listen()
        held = {listening.fileno(), other.fileno()}
        found, finished = guard.bounded(_descriptors, 10)
    assert finished and not held & set(found)
    assert [fd for fd in found if fd > 3] in ([], [max(found)])  # 0-3, and the descriptor listdir itself opened


def _cpu_limit():
    import resource

    yield resource.getrlimit(resource.RLIMIT_CPU)


def test_the_child_has_a_cpu_limit_just_past_its_deadline():
    (soft, hard), finished = guard.bounded(_cpu_limit, 2.5)
    assert finished and (soft, hard) == (math.ceil(2.5) + 1, math.ceil(2.5) + 2)


def _pid_then_sleep():
    yield os.getpid()
    time.sleep(60)
    yield "never"


def test_the_guard_kills_and_reaps_work_that_outlasts_the_wall_clock():
    pid, finished = guard.bounded(_pid_then_sleep, 0.3)
    assert isinstance(pid, int) and pid != os.getpid() and not finished
    assert not _alive(pid)  # killed at the deadline and reaped, not left sleeping


ORPHAN = """
import os, sys, time
from derivations.answers import guard

def work():
    with open(sys.argv[1] + ".tmp", "w") as out:
        out.write(str(os.getpid()))
    os.rename(sys.argv[1] + ".tmp", sys.argv[1])
    time.sleep(60)
    yield "never"

guard.bounded(work, 60)
"""


@linux
def test_a_worker_dies_with_its_parent_killed_mid_check(tmp_path):
    marker = tmp_path / "child.pid"
    environment = {**os.environ, "PYTHONPATH": os.getcwd()}
    parent = subprocess.Popen([sys.executable, "-c", ORPHAN, str(marker)], env=environment)
    try:
        for _ in range(600):  # bounded: the child writes its pid within 60 s
            if marker.exists() or parent.poll() is not None:
                break
            time.sleep(0.1)
        child = int(marker.read_text())
        assert _alive(child)
    finally:
        parent.send_signal(signal.SIGKILL)
        parent.wait(timeout=30)
    for _ in range(100):  # bounded: the parent-death signal is immediate; allow the kernel 10 s
        if not _alive(child):
            break
        time.sleep(0.1)
    assert not _alive(child)
