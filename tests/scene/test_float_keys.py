"""Integer keys that order as floats do, and float64 → float32 rounded outwards through them: what keeps a BVH's
float32 boxes around its spheres and a packet's nearest entry the nearest."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations.scene.bvh.build import _outwards
from derivations.scene.float_keys import (
    FLOAT32_MAX,
    LARGEST,
    LARGEST32,
    SMALLEST,
    down32,
    key,
    key32,
    up32,
    value,
    value32,
)

pytestmark = pytest.mark.numba

doubles = st.floats(allow_nan=False)
singles = st.floats(allow_nan=False, width=32)
in_range = st.floats(-FLOAT32_MAX, FLOAT32_MAX)


@given(a=doubles, b=doubles)
def test_float64_keys_order_as_the_floats_and_give_them_back(a, b):
    assert (key(a) < key(b)) == (a < b or (a == b == 0 and np.signbit(a) and not np.signbit(b)))
    assert SMALLEST < key(a) < LARGEST
    assert value(key(a)) == a and np.signbit(value(key(a))) == np.signbit(a)


@given(a=singles, b=singles)
def test_float32_keys_order_as_the_floats_and_give_them_back(a, b):
    a, b = np.float32(a), np.float32(b)
    assert (key32(a) < key32(b)) == (a < b or (a == b == 0 and np.signbit(a) and not np.signbit(b)))
    assert key32(a) < LARGEST32
    assert value32(key32(a)) == a


@given(x=in_range)
def test_down32_and_up32_are_the_float32_neighbours_of_a_float64(x):
    low, high = down32(x), up32(x)  # float32s, returned to Python as floats
    assert np.float32(low) == low and np.float32(high) == high
    low, high = np.float32(low), np.float32(high)
    assert np.float64(low) <= x <= np.float64(high)
    if np.float64(low) != x:  # nothing between: the next float32 up from low is above x, and high is it
        assert np.float64(np.nextafter(low, np.float32(np.inf))) > x
        assert high == np.nextafter(low, np.float32(np.inf))
    else:
        assert low == high


@given(boxes=st.lists(st.tuples(*[st.floats(-1e30, 1e30)] * 6), min_size=1, max_size=30))
def test_a_float32_box_holds_its_float64_box_by_the_nearest_float32s(boxes):
    box = np.array(boxes)
    box[:, 3:] = np.maximum(box[:, :3], box[:, 3:])  # lo ≤ hi
    single = _outwards(box)
    assert single.dtype == np.float32
    assert np.all(single[:, :3] <= box[:, :3]) and np.all(single[:, 3:] >= box[:, 3:])
    up = np.nextafter(single[:, :3], np.float32(np.inf)).astype(np.float64)
    down = np.nextafter(single[:, 3:], np.float32(-np.inf)).astype(np.float64)
    assert np.all(up > box[:, :3]) and np.all(down < box[:, 3:])  # no float32 nearer inside
