"""derivations warm: every course call planned for each dtype, and after it a first call compiles nothing."""

import os
import subprocess
import sys

import pytest

from derivations.scene import route as routes
from derivations.scene import warm
from derivations.sheet.formulations import METHODS


def test_the_plan_covers_every_method_and_route_for_each_dtype():
    labels = [label for label, _ in warm.plan()]
    assert len(labels) == len(set(labels))
    for dtype in warm.DTYPES:
        mine = [label for label in labels if label.endswith(f"({dtype})")]
        assert all(any(f"roots {method}," in label for label in mine) for method in METHODS)
        assert all(any(f"scene {route}" in label for label in mine) for route in routes.ROUTES)
        assert any("an origin per ray" in label for label in mine)


def test_one_dtype_plans_only_its_calls():
    assert all(label.endswith("(float32)") for label, _ in warm.plan(("float32",)))


def test_an_unknown_dtype_is_named():
    with pytest.raises(ValueError, match="dtypes: expected float32 or float64, got 'float16'"):
        warm.plan(("float16",))


@pytest.mark.slow
@pytest.mark.numba
def test_after_warm_a_first_call_compiles_nothing(tmp_path):
    environment = {**os.environ, "DERIVATIONS_CACHE": str(tmp_path), "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    subprocess.run([sys.executable, "-m", "derivations", "warm", "--dtype", "float64"], env=environment,
                   capture_output=True, text=True, timeout=3000, check=True)
    first = ("import numpy as np; from derivations import Scene, roots; roots(np.zeros(3), np.ones(3), np.ones(3), "
             "0.5); Scene(np.array([[0, 0, 5.0], [1, 0, 9]]), np.array([1.0, 2])).intersect(np.zeros(3), "
             "np.array([[0, 0, 1.0], [0.1, 0, 1]]))")
    done = subprocess.run([sys.executable, "-c", first], env={**environment, "DERIVATIONS_COMPILE_NOTICE": "0"},
                          capture_output=True, text=True, timeout=600, check=True)
    assert "derivations: compiling" not in done.stderr
