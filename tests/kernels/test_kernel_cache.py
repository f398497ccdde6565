"""A generated kernel's fingerprint covers the package's version and every module it runs, so that an edit to any
of them, or an upgrade, compiles a new kernel instead of running the old compiled code."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from derivations.kernels import generate, template

PACKAGE = Path(generate.__file__).resolve().parents[1]
ROOTS = (*generate.IMPORTS, *generate.ROW_LOOPS)


def test_the_fingerprint_covers_what_the_generated_module_imports_and_what_those_import():
    names = {m.__name__ for m in template.sources(ROOTS)}
    assert set(ROOTS) <= names
    assert {"derivations.kernels.simd", "derivations.kernels.robust.eft_numba"} <= names  # via row_loops, rescale


def test_every_module_in_the_fingerprint_changes_it(monkeypatch):
    before, source = template.fingerprint(ROOTS), template.inspect.getsource
    for module in template.sources(ROOTS):
        with monkeypatch.context() as patch:
            patch.setattr(template.inspect, "getsource", lambda m, _m=module: source(m) + ("#" if m is _m else ""))
            assert template.fingerprint(ROOTS) != before, module.__name__


def test_another_package_version_changes_the_fingerprint(monkeypatch):
    before = template.fingerprint(ROOTS)
    monkeypatch.setattr(template, "version", lambda name: "0.0.0+other")
    assert template.fingerprint(ROOTS) != before


_RUN = """
from derivations.kernels.generate import kernel
import numpy as np
rays = np.ones((4, 3))
kernel("textbook", "numba", "float64", ("hit",))(rays, rays, rays + 5, np.ones(4))
"""


def _kernels(cache):
    """The generated modules in a cache, and Numba's index files of their compiled functions."""
    return sorted(p.name for p in cache.glob("kernel_*.py")), sorted(p.name for p in cache.rglob("*.nbi"))


@pytest.mark.numba
def test_an_edit_to_a_module_the_kernel_imports_compiles_a_new_kernel(tmp_path):
    """In a copy of the package with a cache of its own: a second run reuses the kernel; after an edit to the
    error-free transformations (imported by every generated module, in no loop template) a new one is compiled."""
    shutil.copytree(PACKAGE, tmp_path / "derivations", ignore=shutil.ignore_patterns("__pycache__"))
    cache = tmp_path / "cache"
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "DERIVATIONS_CACHE": str(cache),
           "NUMBA_CACHE_DIR": str(cache / "numba")}

    def run():
        subprocess.run([sys.executable, "-c", _RUN], env=env, cwd=tmp_path, check=True, timeout=900)
        return _kernels(cache)

    first = run()
    assert len(first[0]) == 1 and first[1]
    assert run() == first
    eft = tmp_path / "derivations" / "kernels" / "robust" / "eft_numba.py"
    eft.write_text(eft.read_text() + "\n# an edit\n")
    modules, indices = run()
    assert len(modules) == 2 and set(first[0]) < set(modules)
    assert len(indices) > len(first[1])
