"""What the server lets in and remembers: the gate of checks and builds, built questions, verdicts, repeats.

Each is bounded: the gate by ``workers`` running and ``queue`` waiting; the memories by a number of entries,
the least recently used forgotten first. Work already under way for a key is waited for, never started twice.
"""

import asyncio
from collections import OrderedDict

from starlette.concurrency import run_in_threadpool


class Gate:
    """At most ``workers`` jobs at once and ``queue`` waiting; beyond both, ``busy(n)`` is raised at once."""

    def __init__(self, workers, queue, busy):
        self.workers, self.bound, self.busy = workers, workers + queue, busy
        self.semaphore, self.admitted = None, 0

    async def __aenter__(self):
        await self.enter()

    async def __aexit__(self, *exc):
        self.leave()

    async def enter(self, lane=None):
        """Admit a job or raise ``busy``; wait for the ``lane`` semaphore first, then for a worker."""
        if self.admitted >= self.bound:
            raise self.busy(self.admitted)
        self.semaphore = self.semaphore or asyncio.Semaphore(self.workers)
        self.admitted += 1
        try:
            if lane is not None:
                await lane.acquire()
            try:
                await self.semaphore.acquire()
            except BaseException:
                if lane is not None:
                    lane.release()
                raise
        except BaseException:
            self.admitted -= 1
            raise

    def leave(self, lane=None):
        self.semaphore.release()
        if lane is not None:
            lane.release()
        self.admitted -= 1


class Lane:
    """A narrower way through ``gate``: at most ``width`` of its jobs at once, each counted in the gate's bound,
    so that (say) variant builds never hold more than one of the checks' workers."""

    def __init__(self, gate, width):
        self.gate, self.width, self.semaphore = gate, width, None

    async def __aenter__(self):
        self.semaphore = self.semaphore or asyncio.Semaphore(self.width)
        await self.gate.enter(self.semaphore)

    async def __aexit__(self, *exc):
        self.gate.leave(self.semaphore)


class _Memory:
    """Values by key, at most ``size`` of them; ``get`` computes a missing one once, however many ask."""

    def __init__(self, size):
        self.size, self.values, self.running = size, OrderedDict(), {}

    async def get(self, key, compute):
        if key in self.values:
            self.values.move_to_end(key)
            return self.values[key]
        if key not in self.running:
            task = self.running[key] = asyncio.ensure_future(compute())
            task.add_done_callback(lambda done: self._settled(key, done))
        return await asyncio.shield(self.running[key])

    def _settled(self, key, task):
        self.running.pop(key, None)
        if task.cancelled() or task.exception() is not None or not self.keeps(task.result()):
            return
        self.put(key, task.result())

    def put(self, key, value):
        if self.size:
            self.values[key] = value
            self.values.move_to_end(key)
            while len(self.values) > self.size:
                self.values.popitem(last=False)

    def keeps(self, value):
        return True


class Remembered(_Memory):
    """Settled verdicts by (quantity, answer, variant): those a rerun would give again (not time-limited), or what
    ``settled(value)`` says is settled."""

    def __init__(self, size, settled=None):
        super().__init__(size)
        self.settled = settled

    def keeps(self, verdict):
        if self.settled is not None:
            return self.settled(verdict)
        return "time limit" not in verdict.method and "limit: seconds" not in verdict.method


class Repeats(_Memory):
    """The attempt id stored for an attempt (student, variant, quantity, answer, verified) in the last ``window``
    seconds: a repeat within it is answered with that id and not stored again."""

    def __init__(self, window, size, clock):
        super().__init__(size)
        self.window, self.clock = window, clock

    async def get(self, key, compute):
        now = self.clock()
        found = self.values.get(key)
        if found is not None and now - found[1] > self.window:
            del self.values[key]

        async def stamped():
            return await compute(), now

        return (await super().get(key, stamped))[0]


class Questions(_Memory):
    """Whether each (quantity, variant) question exists, by key: None, or the reason there is none. A question not
    built yet is built off the loop through ``gate``, as a check is, one build at a time (a build holds the GIL
    for a sheet's worth of SymPy); a variant id not seen before first calls ``fresh(address)``, which raises when
    the address has asked for too many."""

    def __init__(self, gate, build, size, fresh):
        super().__init__(size)
        self.gate, self.build, self.fresh, self.seen = Lane(gate, 1), build, fresh, OrderedDict()

    async def ready(self, quantity, variant, address):
        if variant is None:
            return None
        key = (quantity, variant)
        if key not in self.values and key not in self.running:
            if variant not in self.seen:
                self.fresh(address)
            self.seen[variant] = True
            self.seen.move_to_end(variant)
            while len(self.seen) > self.size:
                self.seen.popitem(last=False)
        return await self.get(key, lambda: self._built(key))

    async def _built(self, key):
        async with self.gate:
            return await run_in_threadpool(self.build, *key)
