"""Everything the stress table and the benchmark measure, by name: our methods, the baselines, the peers.

Each contender is a callable (origins, directions, centers, radii) -> (t_near, t_far) on (N, 3) and (N,) arrays.
"""

from functools import partial

METHODS = ("textbook", "half_b", "seed", "stable", "robust")
BACKENDS = ("numpy", "numba")


def ours(methods=METHODS, backend=None):
    """Our generated kernels through the public ``roots()``, one per method, by method name (default backend)."""
    from .scene import roots

    options = {} if backend is None else {"backend": backend}
    return {method: partial(roots, method=method, **options) for method in methods}


def baselines():
    """The hand-written baselines, by name."""
    from . import baselines as b

    return {"numpy textbook (hand-written)": b.numpy_textbook,
            "sympy.lambdify textbook": b.lambdify_textbook,
            "numba stable (hand-written)": b.numba_stable}
