"""Rays shared by the tests: unit vectors, one or a batch, in float64."""

import numpy as np


def unit(v):
    """v / ‖v‖ in float64."""
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def unit_rows(rng, n):
    """n directions drawn uniformly on the unit sphere, as an (n, 3) float64 array."""
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)
