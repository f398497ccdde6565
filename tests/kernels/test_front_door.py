"""roots() through the front door: one-row inputs are read once (never broadcast), the answers are those of the
broadcast arrays, bad values raise their named errors from the kernel's own pass, any thread count agrees."""

import tracemalloc

import numba
import numpy as np
import pytest

from derivations import roots
from derivations.kernels.generate import PARALLEL_FROM
from derivations.measure.exact import exact_roots

pytestmark = pytest.mark.numba


def _camera(n, dtype, seed=0):
    """n unit directions from one origin towards one sphere, about half of them hitting it."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3)) * [0.3, 0.3, 1.0] + [0.0, 0.0, 1.0]
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o, c, r = np.array([0.1, -0.2, -5.0]), np.array([0.3, 0.2, 0.1]), 1.5
    return o.astype(dtype), d.astype(dtype), c.astype(dtype), dtype(r)


def _full(x, n):
    return np.ascontiguousarray(np.broadcast_to(x, (n, *np.shape(x))))


@pytest.mark.parametrize("method, dtype, shared", [
    ("robust", np.float32, "ocr"), ("robust", np.float32, "o"), ("robust", np.float64, "ocr"),
    ("stable", np.float64, "cr")])
def test_one_row_inputs_give_the_broadcast_answers(method, dtype, shared):
    n = 3000
    o, d, c, r = _camera(n, dtype)
    jitter = np.random.default_rng(1).uniform(0.95, 1.05, (n, 3)).astype(dtype)
    inputs = {"o": o if "o" in shared else o * jitter, "c": c if "c" in shared else c * jitter,
              "r": r if "r" in shared else r * jitter[:, 0]}
    near, far = roots(inputs["o"], d, inputs["c"], inputs["r"], method=method)
    full = [x if x.ndim == 1 + (k != "r") else _full(x, n) for k, x in inputs.items()]
    full_near, full_far = roots(full[0], d, full[1], full[2], method=method)
    exact = exact_roots(full[0], d, full[1], full[2])
    assert near.dtype == dtype and near.shape == (n,)
    assert np.array_equal(np.isnan(near), ~exact.hit) and exact.hit.mean() > 0.2
    if method == "robust":  # all shared: the hoisted program (f and c once), within the same bound
        assert max(np.nanmax(e) for e in exact.ulp_error(near, far)) <= 2
    if method != "robust" or shared != "ocr":  # the same program on the same values: the same bits
        assert np.array_equal(near, full_near, equal_nan=True) and np.array_equal(far, full_far, equal_nan=True)


def test_a_shared_origin_and_sphere_are_never_broadcast():
    n = 200_000
    o, d, c, r = _camera(n, np.float64)
    roots(o, d, c, r)  # compiled (the loop for this many rays) before measuring
    tracemalloc.start()
    roots(o, d, c, r)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    outputs = 2 * n * d.itemsize  # t_near and t_far
    assert peak < outputs + d.nbytes / 2  # an (N, 3) copy of o or c would be d.nbytes more


@pytest.mark.parametrize("change, message", [
    (lambda o, d, c, r: (o, _with(d, 777, [np.nan, 0, 1]), c, r), "directions: expected finite"),
    (lambda o, d, c, r: (o, _with(d, 5, [0, 0, 0]), c, r), "directions: expected nonzero"),
    (lambda o, d, c, r: (np.array([np.inf, 0, 0]), d, c, r), "origins: expected finite"),
    (lambda o, d, c, r: (o, d, c, 0.0), "radii: expected radii > 0, got 0.0"),
    (lambda o, d, c, r: (o, d, _with(_full(c, len(d)), 9, [0, np.nan, 0]), r), "centers: expected finite"),
    (lambda o, d, c, r: (o, d, c, _with(np.full(len(d), r), 3, -1.0)), "radii: expected radii > 0, got -1.0"),
])
def test_bad_values_raise_their_named_errors(change, message):
    with pytest.raises(ValueError, match=message):
        roots(*change(*_camera(2000, np.float64)))


def _with(array, row, value):
    array = np.array(array)
    array[row] = value
    return array


def test_huge_finite_inputs_are_not_errors():
    # the kernel's cheap check says "maybe bad" when a sum of inputs overflows; the exact check clears them
    near, far = roots([0.0, 0.0, 0.0], [[1e308, 1e308, 0.0], [1.0, 0.0, 0.0]], [0.0, 0.0, 0.0], 1.0)
    assert near.shape == (2,) and (near[1], far[1]) == (-1.0, 1.0)


def test_empty_batches():
    near, far = roots([0.0, 0.0, 0.0], np.empty((0, 3)), [0.0, 0.0, 5.0], 1.0)
    assert near.shape == far.shape == (0,) and near.dtype == np.float64


def test_every_thread_count_gives_the_same_bits():
    n = 2 * PARALLEL_FROM + 123
    o, d, c, r = _camera(n, np.float32, seed=4)
    own = o + np.random.default_rng(5).uniform(-0.1, 0.1, (n, 3)).astype(np.float32)
    before = numba.get_num_threads()
    try:
        answers = []
        for threads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS), numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(threads)
            answers.append((*roots(o, d, c, r), *roots(own, d, c, r)))
    finally:
        numba.set_num_threads(before)
    for other in answers[1:]:
        assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(answers[0], other))
