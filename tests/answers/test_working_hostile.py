"""Hostile and malformed lines of a working are invalid at their line, and nothing in them is run."""

import builtins

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.answers import guard
from derivations.answers.working import check_working

HOSTILE = [
    "__import__('os').system('echo hacked')",
    "= eval('1+1')",
    "⇔ exec('import os')",
    "= lambda: 0",
    "= ().__class__.__bases__[0].__subclasses__()",
    r"= \input{/etc/passwd}",
    r"⇔ \def\x{1} \x = 1",
    "= sympify('x')",
    "= open('/etc/passwd').read()",
    "= 1; import os",
    "= `ls`",
    "= $(rm -rf /)",
    "= " + "(" * 500,
    "= " + "1+" * 2000 + "1",
    "= 9" * 1 + "9" * 40,
    "= 2^(10^10)",
    "= ‖‖d‖",
    "⇔ t = 1 or or t = 2",
    "assume __import__('os')",
    "assume 1 = 1 = 1",
]


@pytest.fixture
def nothing_runs(monkeypatch):
    """Count what reaches the guarded worker (standing in for it: no SymPy work); fail on eval, exec or SymPy's text
    parsers."""
    def refuse(*args, **kwargs):
        raise AssertionError("reached code that must not run for a hostile line")

    judged = []

    def bounded(results, seconds):
        judged.append(results)
        return {"code": "correct", "detail": "", "exact": True, "method": "stand-in"}, True

    monkeypatch.setattr(guard, "bounded", bounded)
    monkeypatch.setattr(builtins, "eval", refuse)
    monkeypatch.setattr(builtins, "exec", refuse)
    monkeypatch.setattr(sympy, "sympify", refuse)
    monkeypatch.setattr(sympy.parsing.sympy_parser, "parse_expr", refuse)
    return judged


@pytest.mark.parametrize("line", HOSTILE)
def test_a_hostile_line_is_invalid_at_its_line_and_runs_nothing(line, nothing_runs):
    first = line[0] not in "=⇔"  # a line with a relation follows a first line, which alone is judged
    for exercise in ("exercise1", "exercise2"):
        nothing_runs.clear()
        working = check_working(line if first else "1\n" + line, exercise=exercise)
        assert working.lines[-1].status == "invalid" and working.first_wrong == len(working.lines), (exercise, line)
        assert len(nothing_runs) == (0 if first else 1)


def test_a_hostile_line_in_the_middle_leaves_the_lines_around_it_judged():
    text = "⟨z, z⟩\n= 1 + 2 + (√2 − 1)²\n" + "\n".join(f"= {h}" for h in HOSTILE[:6]) + "\n= 6 − 2√2"
    working = check_working(text, exercise="exercise1")
    statuses = [line.status for line in working.lines]
    assert statuses == ["correct", "correct"] + ["invalid"] * 6 + ["correct"]
    assert working.first_wrong == 3


LINE = st.text(alphabet=st.sampled_from(list("tdcraDxyzAo0123456789+-*/^()[]⟨⟩‖,=±√²−×· .\\{}_or⇔⇒<>")), max_size=40)


@settings(max_examples=60)
@given(st.lists(LINE, min_size=1, max_size=4))
def test_any_text_gives_one_verdict_a_line_and_never_raises(lines):
    text = "\n".join(lines)
    working = check_working(text, exercise="exercise2")
    rows = [row for row in text.splitlines() if row.strip()]
    assert len(working.lines) == max(len(rows), 1)
    for line in working.lines:
        assert line.status in ("correct", "incorrect", "invalid", "undecided")
        assert "internal error" not in line.verdict.method, (text, line.verdict.method)
    data = working.to_json()
    assert data["first_wrong"] == next((i for i, line in enumerate(data["lines"], 1)
                                        if line["verdict"] != "correct"), None)
