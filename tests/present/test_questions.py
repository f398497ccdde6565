"""Question sheets: the same quantities for every variant, the tasks with the student's numbers, clean LaTeX."""

import re

import pytest

from derivations.present.questions import ASKED, Sheet, latex_document, markdown, name_latex
from derivations.proof.printer import latex
from derivations.sheet.variants import variants
from tests import lualatex


@pytest.fixture(scope="module")
def one_of_each():
    return [variants(1, 11, cases=[case])[0] for case in ("secant", "tangent", "miss")]


def _asked(text):
    return re.findall(r"^\| `([a-z0-9_.A-Z]+)` \|", text, flags=re.M)


def test_every_case_s_sheet_asks_the_same_quantities(one_of_each):
    asked = [_asked(markdown(Sheet(v))) for v in one_of_each]
    assert asked[0] == asked[1] == asked[2] == [q for q, _ in ASKED]
    assert {"exercise2.t_near", "exercise2.t_far", "exercise2.case"} <= set(asked[0])


def test_a_sheet_gives_no_case_away(one_of_each):
    def without_numbers(v):  # the two lines that give the numbers, and the id
        lines = markdown(Sheet(v)).replace(v.id, "ID").splitlines()
        numbers = [line for line in lines if line.startswith((r"$\mathbf{x} = ", r"$\mathbf{o} = "))]
        assert len(numbers) == 2
        return [line for line in lines if line not in numbers]

    texts = [without_numbers(v) for v in one_of_each]
    assert texts[0] == texts[1] == texts[2]


def test_a_sheet_carries_the_tasks_with_the_student_s_numbers(one_of_each):
    for v in one_of_each:
        text = markdown(Sheet(v, "Ann", "K7M2PQ9X"))
        assert "**Task 3.** Compute" in text and "if the ray meets the sphere" in text
        for name in ("x", "y", "A", "o", "d", "c", "r"):
            assert latex(getattr(v, name)) in text, name
        assert "Student: Ann. Your code: K7M2PQ9X." in text


def test_a_name_is_text_with_its_specials_escaped():
    assert name_latex("José Ñ_%&\\x\x07") == r"José Ñ\_\%\&\textbackslash{}x"


@lualatex.needed
def test_the_class_sheets_compile_clean_one_page_each(tmp_path, one_of_each):
    sheets = [Sheet(v, name, f"CODE{k}") for k, (v, name) in enumerate(zip(one_of_each, ["Ann", "José Ñúñez",
                                                                                         "O'Brien & {Co}"]))]
    assert lualatex.problems(tmp_path, "questions", latex_document(sheets)) == []
    log = (tmp_path / "questions.log").read_text(encoding="utf-8", errors="replace")
    assert re.search(r"Output written on questions\.pdf \(3 pages", log)


def test_a_name_with_a_line_break_stays_on_its_line(one_of_each):
    text = markdown(Sheet(one_of_each[0], "Ann\n# Lee", "CODE"))
    assert "**Student: Ann# Lee. Your code: CODE.**" in text and "\n# Lee" not in text
