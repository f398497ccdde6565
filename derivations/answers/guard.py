"""A hard wall-clock bound on SymPy work: run it in a forked child and kill the child at the deadline.

A SymPy call cannot be interrupted by a flag, so the bound is enforced from outside: the child sends each
result as it improves (length-prefixed pickles over a pipe); the parent keeps the last complete one and
sends SIGKILL when the time is up. Where fork is unavailable the work runs in-process, bounded by the
input limits alone.

The child dies with its deadline whatever happens to the parent: it closes every descriptor it inherited
but its pipe (a server's listening socket, the database, other children's pipes) before anything else, so
it can never hold a port or a file after a crash; on Linux it asks for SIGKILL when its parent dies
(``PR_SET_PDEATHSIG``: the forking thread waits in ``bounded`` until the child is gone, so the signal
comes only from a real death); and ``RLIMIT_CPU`` stops it one second past its time even if nobody is left
to send the kill.
"""

import ctypes
import functools
import math
import os
import pickle
import select
import signal
import struct
import sys
import time
import warnings

HEADER = struct.Struct("!Q")
MEMORY = 2 << 30  # bytes of address space the child may add to what the parent had
PR_SET_PDEATHSIG = 1


def bounded(results, seconds):
    """The last value of the generator function ``results()`` produced within ``seconds``, and whether it finished.

    Returns ``(value, finished)``: ``value`` is None when nothing arrived in time; ``finished`` is False
    when the child was killed at the deadline (or died). Exceptions in the child come back as values
    of the form ``("error", description)``.
    """
    if not hasattr(os, "fork"):
        return _inline(results)
    read_end, write_end = os.pipe()
    parent, on_parent_death = os.getpid(), _death_signal()
    with warnings.catch_warnings():  # 3.12+ warns on fork with threads; the child only computes and writes
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # the child: compute, send, exit without running the parent's cleanup
        _child(results, write_end, seconds, parent, on_parent_death)
    os.close(write_end)
    try:
        return _collect(read_end, time.monotonic() + seconds)
    finally:
        os.close(read_end)
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        os.waitpid(pid, 0)


def _inline(results):
    last = None
    try:
        for last in results():  # noqa: B007 - the last value yielded is the result
            pass
    except Exception as error:  # noqa: BLE001 - reported to the caller as a value, like the child does
        last = ("error", f"{type(error).__name__}: {error}")
    return last, True


def _only(write_end):
    """Close every inherited descriptor but 0, 1, 2 and the pipe, which becomes descriptor 3; returns 3."""
    if write_end != 3:
        os.dup2(write_end, 3, inheritable=False)
    os.closerange(4, _highest_descriptor() + 1)
    return 3


def _highest_descriptor():
    try:
        return max(int(fd) for fd in os.listdir("/proc/self/fd"))
    except (OSError, ValueError):
        return os.sysconf("SC_OPEN_MAX") if hasattr(os, "sysconf") else 4096


@functools.cache
def _death_signal():
    """prctl from libc on Linux (loaded once, before any fork), else None."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


def _child(results, write_end, seconds, parent, on_parent_death):
    """Runs in the forked child only; never returns."""
    status = 0
    try:
        write_end = _only(write_end)
        if on_parent_death is not None:
            on_parent_death(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        if os.getppid() != parent:  # the parent died before the signal was asked for
            os._exit(1)
        _limit_cpu(seconds)
        _limit_memory()
        for value in results():
            _send(write_end, value)
        _send(write_end, ("done",))
    except BaseException as error:  # noqa: BLE001 - anything, even MemoryError, becomes a message
        try:
            _send(write_end, ("error", f"{type(error).__name__}: {str(error)[:200]}"))
            _send(write_end, ("done",))
        except BaseException:  # noqa: BLE001
            status = 1
    finally:
        os._exit(status)


def _limit_cpu(seconds):
    """SIGXCPU one second of CPU past the deadline, SIGKILL a second later: the bound without a parent."""
    try:
        import resource

        soft = math.ceil(seconds) + 1
        resource.setrlimit(resource.RLIMIT_CPU, (soft, soft + 1))
    except (ImportError, OSError, ValueError):
        pass


def _limit_memory():
    try:
        import resource

        with open("/proc/self/statm") as statm:
            pages = int(statm.read().split()[0])
        used = pages * os.sysconf("SC_PAGE_SIZE")
        resource.setrlimit(resource.RLIMIT_AS, (used + MEMORY, used + MEMORY))
    except (ImportError, OSError, ValueError):
        pass


def _send(fd, value):
    data = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    view = memoryview(HEADER.pack(len(data)) + data)
    while view:
        view = view[os.write(fd, view):]


def _collect(fd, deadline):
    """Read messages until the child says done, the pipe closes, or the deadline passes."""
    buffer, last = b"", None
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return last, False
        ready, _, _ = select.select([fd], [], [], remaining)
        if not ready:
            return last, False
        chunk = os.read(fd, 1 << 16)
        if not chunk:
            return last, False
        buffer += chunk
        while len(buffer) >= HEADER.size:
            (size,) = HEADER.unpack_from(buffer)
            if len(buffer) < HEADER.size + size:
                break
            message = pickle.loads(buffer[HEADER.size:HEADER.size + size])
            buffer = buffer[HEADER.size + size:]
            if message == ("done",):
                return last, True
            last = message
