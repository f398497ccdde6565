"""The sorting networks sort every list up to their length: by the 0-1 principle, every list of 0s and 1s."""

import itertools

import numpy as np
import pytest

from derivations.scene.grid import network


@pytest.mark.parametrize("n", range(network.UPTO + 1))
def test_a_network_sorts_every_list_of_zeros_and_ones(n):
    keys = np.array(list(itertools.product([0, 1], repeat=n)), np.int8).reshape(2**n, n)
    for q in range(network.FIRST[n], network.FIRST[n + 1]):
        i, j = network.LOW[q], network.HIGH[q]
        assert 0 <= i < j < n
        keys[:, i], keys[:, j] = np.minimum(keys[:, i], keys[:, j]), np.maximum(keys[:, i], keys[:, j])
    assert (np.diff(keys, axis=1) >= 0).all()
