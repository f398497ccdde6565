"""Printed straight-line programs against their committed copies: stable's scalar program, and each of robust's
(every tier and the closest hit's, float32 and float64). A change to a printer or to a formulation shows up as a
diff: refresh the copies with ``python -m tests.kernels.test_golden`` and review it."""

from pathlib import Path

import pytest

from derivations.kernels.generate import programs

GOLDEN = Path(__file__).parent / "golden"
NEED = ("t_near", "t_far")


def _name(text):
    """A printed program's function name."""
    return text.split("(", 1)[0].removeprefix("def ")


def printed(method, dtype):
    """The method's programs for (t_near, t_far), d not declared unit, by file name: each as it is printed, its
    decorator (jit: inlined into the loops, rare: called) on the first line."""
    out = {}
    for decorator, text in programs(method, NEED, False, dtype):
        name = f"{method}_{dtype}_t_near_t_far" if method != "robust" else f"robust_{dtype}_{_name(text)}"
        out[f"{name}.txt"] = (text if method != "robust" else f"@{decorator}\n{text}") + "\n"
    return out


CASES = [("stable", "float64"), ("robust", "float32"), ("robust", "float64")]
FILES = [(method, dtype, name) for method, dtype in CASES for name in printed(method, dtype)]


def test_every_golden_file_is_a_printed_program():
    assert {name for _, _, name in FILES} == {p.name for p in GOLDEN.glob("*.txt")}


@pytest.mark.parametrize("method, dtype, name", FILES, ids=[name for _, _, name in FILES])
def test_the_program_is_printed_as_committed(method, dtype, name):
    assert printed(method, dtype)[name] == (GOLDEN / name).read_text()


if __name__ == "__main__":
    for method, dtype in CASES:
        for name, text in printed(method, dtype).items():
            (GOLDEN / name).write_text(text)
