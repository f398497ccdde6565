"""The sorting networks sort every list up to their length: by the 0-1 principle, every list of 0s and 1s; past
them the grid's heapsort sorts a cell's list in place as NumPy does."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.scene.grid import list_sort, network


@pytest.mark.parametrize("n", range(network.UPTO + 1))
def test_a_network_sorts_every_list_of_zeros_and_ones(n):
    keys = np.array(list(itertools.product([0, 1], repeat=n)), np.int8).reshape(2**n, n)
    for q in range(network.FIRST[n], network.FIRST[n + 1]):
        i, j = network.LOW[q], network.HIGH[q]
        assert 0 <= i < j < n
        keys[:, i], keys[:, j] = np.minimum(keys[:, i], keys[:, j]), np.maximum(keys[:, i], keys[:, j])
    assert (np.diff(keys, axis=1) >= 0).all()


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(-(2**63), 2**63 - 1), min_size=network.UPTO + 1, max_size=300, unique=True),
       st.integers(0, 5), st.integers(0, 5))
def test_a_list_past_the_networks_is_heapsorted_in_place_and_nothing_beside_it_moves(keys, before, after):
    rng = np.random.default_rng(len(keys))
    outside = rng.integers(-(2**62), 2**62, before + after)
    row = np.concatenate([outside[:before], np.array(keys, np.int64), outside[before:]]).astype(np.int64)
    expected = row.copy()
    expected[before:before + len(keys)].sort()
    list_sort.sort_list(row, before, len(keys))
    assert np.array_equal(row, expected)
