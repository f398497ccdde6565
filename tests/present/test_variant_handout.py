"""`derivations render --variant ID` prints that student's sheet: their numbers, the problems, the worked steps."""

import re

import pytest

from derivations.cli import main
from derivations.present import variant_files
from derivations.proof.printer import latex
from derivations.sheet.variants import variants
from tests import lualatex

NOISE = re.compile(r"\\left\\\||\+ -|1 \\sqrt|\(-1\) 1|\\\\_")


@pytest.fixture(scope="module")
def mine():
    return variants(1, seed=2026)[0]


def test_markdown_sheet_has_the_students_numbers_problems_and_steps(mine, capsys):
    assert main(["render", "--variant", mine.id]) == 0
    shown = capsys.readouterr().out
    assert shown == variant_files.handout(mine)
    assert f"*Variant {mine.id}: worked solutions with your numbers" in shown
    for name in ("x", "y", "A", "o", "d", "c", "r"):
        assert latex(getattr(mine, name)) in shown, name
    assert shown.count("### Problem") == 2 and "**1. " in shown and "### Results" in shown
    assert "the case is " + mine.case in shown
    assert not NOISE.search(shown)


def test_another_variant_prints_other_numbers(mine):
    other = variants(2, seed=2026)[1]
    assert latex(other.x) != latex(mine.x) and latex(other.x) in variant_files.handout(other)


@pytest.mark.parametrize("argv, argument", [
    (["--variant", "7-x"], "--variant: expected an id SEED-NUMBER"),
    (["--variant", "2026-0", "--exercise", "exercise1"], "--exercise:"),
])
def test_a_bad_argument_is_one_line_naming_it_and_status_2(capsys, argv, argument):
    assert main(["render", *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.startswith("derivations render: " + argument)
    assert captured.err.count("\n") == 1


@lualatex.needed
def test_latex_sheet_compiles_clean(tmp_path, mine, capsys):
    assert main(["render", "--variant", mine.id, "--format", "latex"]) == 0
    assert lualatex.problems(tmp_path, "sheet", capsys.readouterr().out) == []
    assert "Variant " + mine.id in (tmp_path / "sheet.tex").read_text(encoding="utf-8")
