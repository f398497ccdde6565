"""Token buckets: a burst, then the rate; a refusal says how long to wait; memory stays bounded."""

from hypothesis import given
from hypothesis import strategies as st

from derivations.serve.rates import Buckets, Rate


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_a_burst_then_a_refusal_that_says_when():
    clock = Clock()
    buckets = Buckets(Rate(3, 0.5), clock=clock)
    assert [buckets.take("ada") for _ in range(4)] == [0, 0, 0, 2]
    clock.now += 2
    assert buckets.take("ada") == 0 and buckets.take("ada") == 2
    assert buckets.take("bo") == 0  # another key has its own bucket


def test_memory_is_bounded_and_a_forgotten_key_starts_full():
    buckets = Buckets(Rate(1, 0.001), keys=10, clock=Clock())
    for k in range(100):
        buckets.take(k)
    assert len(buckets.buckets) == 10 and buckets.take(0) == 0


@given(st.lists(st.floats(0, 5), max_size=200), st.integers(1, 20), st.floats(0.05, 5))
def test_never_more_than_the_burst_plus_the_rate_allows(gaps, burst, per_second):
    clock = Clock()
    buckets = Buckets(Rate(burst, per_second), clock=clock)
    allowed = 0
    for gap in gaps:
        clock.now += gap
        wait = buckets.take("k")
        allowed += wait == 0
        assert wait >= 0 and (wait == 0 or wait >= 1)
    assert allowed <= burst + clock.now * per_second + 1e-9
