"""The printed straight-line program of one kernel against its committed copy: a change to the printer or to
the formulation shows up as a diff (refresh the copy with ``python -m tests.kernels.test_golden`` and review it)."""

from pathlib import Path

from derivations.kernels.generate import programs

GOLDEN = Path(__file__).parent / "golden" / "stable_float64_t_near_t_far.txt"


def printed():
    """stable's scalar program for (t_near, t_far), float64, d not declared unit."""
    [(decorator, text)] = programs("stable", ("t_near", "t_far"), False, "float64")
    assert decorator == "jit"
    return text + "\n"


def test_stable_program_is_printed_as_committed():
    assert printed() == GOLDEN.read_text()


if __name__ == "__main__":
    GOLDEN.write_text(printed())
