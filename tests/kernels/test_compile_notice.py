"""The compile notice: one line on stderr while a first call compiles, nothing when the code comes from the cache."""

import io
import os
import subprocess
import sys

import numba
import pytest
from numba.core import event

from derivations.kernels import compile_notice
from derivations.kernels.compile_notice import Notice

FIRST_CALL = "import numpy as np; from derivations import roots; roots(np.zeros(3), np.ones(3), np.ones(3), 0.5)"


def test_the_wait_comes_from_the_environment(monkeypatch):
    monkeypatch.setenv(compile_notice.ENVIRONMENT, "2.5")
    assert compile_notice.after() == 2.5
    monkeypatch.setenv(compile_notice.ENVIRONMENT, "off")
    assert compile_notice.after() is None
    monkeypatch.delenv(compile_notice.ENVIRONMENT)
    assert compile_notice.after() == compile_notice.DEFAULT_AFTER


def test_a_bad_wait_names_the_variable(monkeypatch):
    monkeypatch.setenv(compile_notice.ENVIRONMENT, "soon")
    with pytest.raises(ValueError, match=compile_notice.ENVIRONMENT):
        compile_notice.after()


def _compiled_under(notice):
    """Compile a fresh function while ``notice`` listens."""
    @numba.njit
    def twice(x):
        return 2 * x

    event.register("numba:compile", notice)
    try:
        assert twice(3) == 6
        assert twice(4) == 8  # the same types: no second compile
    finally:
        event.unregister("numba:compile", notice)


def test_a_compile_past_the_wait_prints_one_line():
    stream = io.StringIO()
    _compiled_under(Notice("/cache", 0.0, stream))
    lines = stream.getvalue().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("derivations: compiling ") and "twice" in lines[0] and "/cache" in lines[0]
    assert lines[0].endswith(" s")


def test_a_compile_within_the_wait_prints_nothing():
    stream = io.StringIO()
    _compiled_under(Notice("/cache", 600.0, stream))
    assert stream.getvalue() == ""


@pytest.mark.numba
def test_a_cold_first_call_says_so_and_a_warm_one_does_not(tmp_path):
    environment = {**os.environ, "DERIVATIONS_CACHE": str(tmp_path), "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
                   compile_notice.ENVIRONMENT: "0"}
    runs = [subprocess.run([sys.executable, "-c", FIRST_CALL], capture_output=True, text=True, env=environment,
                           timeout=600, check=True) for _ in range(2)]
    cold, warm = (run.stderr for run in runs)
    assert "derivations: compiling Kernel robust float64" in cold and str(tmp_path) in cold
    assert "derivations: compiling" not in warm
