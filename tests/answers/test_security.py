"""Untrusted answers: injections are invalid and have no side effect; huge inputs stop at a named limit."""

import os

import pytest

from derivations.answers import check, equivalent, guard
from derivations.answers.limits import Limits


def injections(marker):
    """Strings that would create ``marker`` if anything evaluated them as Python, a shell or TeX."""
    path = str(marker)
    return [
        f"__import__('os').system('touch {path}')",
        f"open('{path}', 'w')",
        f"exec(\"open('{path}', 'w')\")",
        f"eval(\"open('{path}', 'w')\")",
        "().__class__.__base__.__subclasses__()",
        "x.__class__",
        "sqrt(2).evalf",
        "(lambda: 1)()",
        "lambda x: x",
        "[c for c in (1, 2)]",
        "{1: 2}",
        f"'{path}'",
        f'"{path}"',
        "os.system",
        "system(1)",
        "getattr(sqrt, 'x')",
        "Symbol('x')",
        "sqrt(2); open(1)",
        "1 if 1 else 2",
        "sqrt(2) @ 3",
        "`ls`",
        "$(touch x)",
        rf"\input{{{path}}}",
        rf"\write18{{touch {path}}}",
        rf"\immediate\write18{{touch {path}}}",
        r"\def\x{1}\x",
        r"\csname input\endcsname",
        r"\begin{verbatim}x\end{verbatim}",
        "sqrt(2)\x00",
        "x = __import__('os')",
        f"⟨__import__('os').system('touch {path}')⟩",
        f"(open('{path}', 'w'), 1, 2)",
        f"[open('{path}'); 1; 2]",
        "√__import__('os')",
        "sqrt __import__",
        "cos⁻¹(__class__)",
        "x²\u202e⁻¹",
        "1 ⁄ 0 ∗ ⁺",
    ]


@pytest.mark.parametrize("quantity", ["exercise1.cos_angle", "exercise2.t_near"])
def test_injections_are_invalid_and_do_nothing(tmp_path, quantity):
    marker = tmp_path / "MARKER"
    for text in injections(marker):
        verdict = check(quantity, text)
        assert verdict.verdict == "invalid", (text, verdict)
        assert not verdict.correct
    assert not marker.exists()
    assert os.listdir(tmp_path) == []


def test_injections_are_invalid_in_equivalent_too(tmp_path):
    marker = tmp_path / "MARKER"
    for text in injections(marker):
        assert equivalent(text, "x^2 - 1").verdict == "invalid", text
    assert not marker.exists()


def test_a_teacher_string_is_not_evaluated_either(tmp_path):
    marker = tmp_path / "MARKER"
    with pytest.raises(ValueError, match="teacher"):
        equivalent("1", f"__import__('os').system('touch {marker}')")
    assert not marker.exists()


HUGE = [  # (answer, the limit that stops it)
    ("9^9^9^9", "exponent"),
    ("9**9**9**9", "exponent"),
    ("(t-1)^100000", "exponent"),
    ("1" * 10**6, "length"),
    ("(" * 10**4 + "t" + ")" * 10**4, "length"),
    ("(" * 500 + "t" + ")" * 500, "depth"),
    ("-" * 1500 + "t", "depth"),
    ("+".join(["t"] * 600), "nodes"),
    ("1" * 31, "digits"),
    ("1e1000", "exponent"),
    ("t^(1/1000001)", "root"),
    ("root(t, 99)", "root"),
    ("(t+r+d1+d2+d3+c1)^60", "terms"),
    ("(t+r+d1+d2+d3+c1+c2)^12", "terms"),
    ("sqrt((t+r+d1+d2+d3+c1)^12)", "terms"),
    ("((t^10)^10)^10", "degree"),
    ("((((10^30)^100)^100)^100)", "bits"),
    ("123456789012345678901234567890^100 * 987654321098765432109876543210^100", "bits"),
    ("(123456789012345678901234567890^100 + 1) / 987654321098765432109876543210^100", "bits"),
    (r"\frac{" * 100 + "1" + "}{2}" * 100, "depth"),
    ("⟨" * 500 + "t" + "⟩" * 500, "depth"),
    ("t" + "⁹" * 40, "digits"),
    ("t⁹⁹⁹", "exponent"),
    ("√" * 1500 + "t", "depth"),
    ("(" + ", ".join(["t"] * 600) + ")", "nodes"),
    ("[" + "; ".join(["t"] * 600) + "]", "nodes"),
]


@pytest.mark.parametrize("answer, limit", HUGE)
def test_huge_inputs_stop_at_a_named_limit_before_any_sympy_work(monkeypatch, answer, limit):
    def no_sympy_work(*args, **kwargs):
        raise AssertionError("the worker was started for an input outside the limits")

    monkeypatch.setattr(guard, "bounded", no_sympy_work)
    verdict = check("exercise2.t_near", answer)
    assert verdict.verdict == "invalid"
    assert verdict.method == f"limit: {limit}", verdict
    assert f"limit: {limit}" in verdict.feedback


def test_the_guard_reports_an_error_in_the_worker():
    def failing():
        raise RuntimeError("boom")
        yield

    value, finished = guard.bounded(failing, 5)
    assert finished and value[0] == "error" and "boom" in value[1]


def test_a_slow_decision_becomes_an_invalid_verdict_at_the_time_limit():
    # within the static limits, yet too much for a 1 ms budget: the answer is invalid, naming the time limit
    verdict = check("exercise1.norm_z", "sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)", limits=Limits(seconds=0.001))
    assert verdict.verdict == "invalid" and verdict.method == "limit: seconds"
    assert not verdict.exact


def test_without_fork_the_work_runs_in_process_with_the_same_verdicts(monkeypatch):
    monkeypatch.delattr(os, "fork")
    assert check("exercise1.cos_angle", "(1+sqrt(2))/3").code == "correct"
    assert check("exercise1.cos_angle", "(1-sqrt(2))/3").code == "conjugate"
    value, finished = guard.bounded(lambda: iter([1, 2]), 1)
    assert (value, finished) == (2, True)


def test_a_wrong_answer_too_hard_to_refute_exactly_is_still_incorrect_in_time():
    # the minimal polynomial of this difference has degree 128: the numeric difference is reported first
    verdict = check("exercise1.norm_z", "sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13)+sqrt(17)")
    assert verdict.verdict == "incorrect"
