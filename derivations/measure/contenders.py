"""Everything the stress table and the benchmark measure, by name: our methods, the baselines, the peers.

Each contender is a callable (origins, directions, centers, radii) -> (t_near, t_far) on (N, 3) and (N,) arrays.
"""

from dataclasses import dataclass
from functools import partial

from ..sheet.formulations import METHODS


@dataclass(frozen=True)
class Entry:
    """One contender on one dtype: a method on a backend, or a baseline (backend says which)."""

    method: str
    backend: str
    dtype: str
    function: object

    @property
    def name(self):
        """The entry's label in tables and JSON: method [backend] dtype."""
        return f"{self.method} [{self.backend}] {self.dtype}"


def _kernel_call(method, backend, origins, directions, centers, radii):
    """One generated kernel on (N, 3)/(N,) arrays of one dtype, without roots()'s validation and broadcasting."""
    from ..kernels.generate import kernel

    return kernel(method, backend, origins.dtype.name)(origins, directions, centers, radii)


def ours(methods=METHODS, backend=None):
    """Our methods by name: through the public ``roots()`` (backend None), or one backend's kernels directly."""
    if backend is None:
        from ..kernels.roots import roots

        return {method: partial(roots, method=method) for method in methods}
    return {method: partial(_kernel_call, method, backend) for method in methods}


def baselines():
    """The hand-written baselines, by name."""
    from . import baselines as b

    return {"numpy textbook (hand-written)": b.numpy_textbook,
            "sympy.lambdify textbook": b.lambdify_textbook,
            "numba stable (hand-written)": b.numba_stable}


def entries(dtypes, backends):
    """Every contender × dtype: our methods on each backend, then the baselines."""
    out = []
    for dtype in dtypes:
        for backend in backends:
            out += [Entry(method, backend, dtype, f) for method, f in ours(backend=backend).items()]
        out += [Entry(name, "baseline", dtype, f) for name, f in baselines().items()]
    return out
