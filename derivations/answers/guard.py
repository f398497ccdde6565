"""A hard wall-clock bound on SymPy work: run it in a forked child and kill the child at the deadline.

A SymPy call cannot be interrupted by a flag, so the bound is enforced from outside: the child sends each
result as it improves (length-prefixed pickles over a pipe); the parent keeps the last complete one and
sends SIGKILL when the time is up. Where fork is unavailable the work runs in-process, bounded by the
input limits alone.
"""

import os
import pickle
import select
import signal
import struct
import time
import warnings

HEADER = struct.Struct("!Q")
MEMORY = 2 << 30  # bytes of address space the child may add to what the parent had


def bounded(results, seconds):
    """The last value of the generator function ``results()`` produced within ``seconds``, and whether it finished.

    Returns ``(value, finished)``: ``value`` is None when nothing arrived in time; ``finished`` is False
    when the child was killed at the deadline (or died). Exceptions in the child come back as values
    of the form ``("error", description)``.
    """
    if not hasattr(os, "fork"):
        return _inline(results)
    read_end, write_end = os.pipe()
    with warnings.catch_warnings():  # 3.12+ warns on fork with threads; the child only computes and writes
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # the child: compute, send, exit without running the parent's cleanup
        os.close(read_end)
        _child(results, write_end)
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


def _child(results, write_end):
    """Runs in the forked child only; never returns."""
    status = 0
    try:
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
