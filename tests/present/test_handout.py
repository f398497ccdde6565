"""The handout reads like a course book: title, problem, numbered steps, results, notes, deciders in an appendix;
its LaTeX compiles with lualatex with no error, missing glyph or overfull line."""

import re
import shutil
import subprocess

import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations import exercises
from derivations.present import handout

NOISE = re.compile(r"\\left\\\||\+ -|1 \\sqrt|\(-1\) 1|\(-1\\right\) 1|\\\\_|[a-z]_\{[a-z]{2,}\}")


@pytest.fixture(scope="module")
def derivations():
    return list(exercises().values())


def test_markdown_has_the_parts_of_a_handout(derivations):
    shown = handout.markdown(derivations)
    assert shown.startswith(f"# {handout.TITLE}\n")
    for part in ("### Problem", "### Solution", "### Results", "### Notes", "## Appendix: how each step was decided"):
        assert part in shown
    total = sum(len(d.steps) for d in derivations)
    assert f"**{total}. " in shown and f"| {total} | `" in shown
    assert "Decided by" not in shown and "Decided by" in handout.markdown(derivations, proofs=True)
    assert "**Task 1.** Compute" in shown and r"\mathbf{A} = \begin{bmatrix}" in shown


@pytest.mark.parametrize("render", [handout.markdown, handout.latex_document])
def test_no_printing_noise_in_any_rendered_output(derivations, render):
    assert NOISE.findall(render(derivations)) == []
    assert "\\_" not in handout.markdown(derivations)


TEXT_FONT_HAS = re.compile(r"[\x20-\x7e–—…‘’“”éöüèàç\n]")


@given(st.sampled_from([s for d in exercises().values() for s in [d.title, *d.notes]
                        + [x for step in d.steps for x in (step.title, step.reason)]]))
def test_text_symbols_are_set_in_math_mode(text):
    outside = re.sub(r"\\ensuremath\{(?:[^{}]|\{(?:[^{}]|\{[^{}]*\})*\})*\}", "", handout.text_latex(text))
    assert TEXT_FONT_HAS.sub("", outside) == ""


def test_statement_speaks_of_the_derivations_own_givens(derivations):
    ex1 = derivations[0]
    assert r"\sqrt{2}" in handout.statement(ex1)[1]
    assert handout.statement(derivations[-1])  # the formulations are posed too


@pytest.mark.skipif(shutil.which("lualatex") is None,
                    reason="lualatex is not installed (apt-get install texlive-luatex texlive-latex-recommended "
                           "fonts-lmodern)")
@pytest.mark.parametrize("proofs", [False, True], ids=["appendix", "proofs"])
def test_latex_handout_compiles_clean(tmp_path, derivations, proofs):
    shown = derivations if not proofs else derivations[:1]  # --proofs: the deciders under each step
    (tmp_path / "handout.tex").write_text(handout.latex_document(shown, proofs=proofs), encoding="utf-8")
    done = subprocess.run(["lualatex", "-interaction=nonstopmode", "-halt-on-error", "handout.tex"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300, check=False)
    log = (tmp_path / "handout.log").read_text(encoding="utf-8", errors="replace")
    assert done.returncode == 0, log[-2000:]
    problems = [line for line in log.splitlines() if line.startswith("!") or "Missing character" in line
                or line.startswith("Overfull")]
    assert problems == []
    assert (tmp_path / "handout.pdf").stat().st_size > 10_000
