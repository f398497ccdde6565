"""Rate limits sized for a classroom: token buckets per student and per client address, bounded in memory.

A bucket holds ``burst`` requests and refills at ``per_second``; a request finding it empty is refused with
the seconds until the next one (the 429's Retry-After). Keys are forgotten least recently used first, beyond
``keys`` of them: a forgotten key starts full again, so many invented names still meet the address's bucket.
"""

import math
import time
from collections import OrderedDict
from dataclasses import dataclass


@dataclass(frozen=True)
class Rate:
    """``burst`` requests at once, then ``per_second`` on average."""

    burst: int
    per_second: float


@dataclass(frozen=True)
class Rates:
    """The server's limits: a student checks every couple of seconds and previews as they type."""

    checks_per_student: Rate = Rate(10, 0.5)
    checks_per_address: Rate = Rate(40, 2.0)        # a few students behind one address (a shared machine)
    previews_per_student: Rate = Rate(60, 5.0)      # the page previews 120 ms after each keystroke
    previews_per_address: Rate = Rate(120, 10.0)
    variants_per_address: Rate = Rate(3, 1 / 30)    # variant ids not built before: each is a sheet's worth of SymPy
    failures_per_address: Rate = Rate(10, 1 / 6)    # wrong teacher tokens and unknown roster codes


CLASSROOM = Rates()


class Buckets:
    """One token bucket per key, at ``rate``; ``take(key)`` is 0 when allowed, else the seconds to wait."""

    def __init__(self, rate, *, keys=10_000, clock=time.monotonic):
        self.rate, self.keys, self.clock = rate, keys, clock
        self.buckets = OrderedDict()  # key -> (tokens, when)

    def take(self, key, cost=1):
        """Spend ``cost`` requests (at most the burst) of ``key``'s bucket: 0 when it had them, else whole seconds
        until it has."""
        cost = min(cost, self.rate.burst)
        wait = self.wait(key, cost)
        tokens = self._level(key)
        self._set(key, tokens if wait else tokens - cost)
        return wait

    def wait(self, key, cost=1):
        """0 when ``key`` has ``cost`` requests left now, else the whole seconds until it has (spending nothing)."""
        tokens = self._level(key)
        return 0 if tokens >= cost else max(1, math.ceil((cost - tokens) / self.rate.per_second))

    def _level(self, key):
        """The requests ``key`` has left now (a fractional count)."""
        now = self.clock()
        tokens, when = self.buckets.get(key, (self.rate.burst, now))
        return min(self.rate.burst, tokens + (now - when) * self.rate.per_second)

    def _set(self, key, tokens):
        self.buckets[key] = (tokens, self.clock())
        self.buckets.move_to_end(key)
        while len(self.buckets) > self.keys:
            self.buckets.popitem(last=False)
