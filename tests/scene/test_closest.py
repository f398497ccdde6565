"""The scene's kernel: its loops bound to the programs of roots()'s kernel of the same specialisation, so that a
program is compiled once for both."""

import pytest

from derivations.kernels.generate import kernel, programs
from derivations.scene.closest import LOOPS, scene_kernel


@pytest.mark.parametrize("method", ["robust", "stable"])
@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_the_scene_kernel_runs_the_roots_kernels_programs(method, dtype):
    scene, roots = scene_kernel(method, dtype).module, kernel(method, "numba", dtype, ("t_near", "t_far")).module
    assert scene is not roots and "closest_bvh_walk" in vars(scene) and "closest_bvh_walk" not in vars(roots)
    names = [text.split("(", 1)[0].removeprefix("def ") for _, text in programs(method, ("t_near", "t_far"), False,
                                                                                  dtype)]
    assert names and all(getattr(scene, name) is getattr(roots, name) for name in names)
    assert scene.LOOPS == tuple(__import__(name, fromlist=["_"]) for name in LOOPS)
