"""A student's working, line by line: the sheet's derivations are correct, the slips are caught at their line."""

from dataclasses import replace

import pytest

from derivations.answers.working import LIMITS, LINES, Working
from derivations.answers.working import check_working as _check_working

PATIENT = replace(LIMITS, seconds=30)  # a loaded test machine must not turn a proof into a time-out


def check_working(text, **options):
    return _check_working(text, limits=PATIENT, **options)

EXPANSION = """\
‖td − c‖² − r²
= ⟨td − c, td − c⟩ − r²
= t²⟨d, d⟩ − 2t⟨d, c⟩ + ⟨c, c⟩ − r²
= t²‖d‖² − 2t⟨d, c⟩ + ‖c‖² − r²
"""
UNIT = "= t² − 2t⟨d, c⟩ + ‖c‖² − r²\n= t² − 2at + ‖c‖² − r²\n"
ROOTS = """\
t² − 2at + a² + D² − r² = 0
⇔ (t − a)² = r² − D²
⇔ t − a = ±√(r² − D²)
⇔ t = a ± √(r² − D²)
"""


def statuses(working):
    return [(line.status, line.verdict.code) for line in working.lines]


@pytest.mark.parametrize("text, quantity", [
    ("⟨z, z⟩\n= 1² + (−√2)² + (√2 − 1)²\n= 1 + 2 + 2 − 2√2 + 1\n= 6 − 2√2", None),
    ("dot(z, z)\n= 1^2 + (-sqrt(2))^2 + (sqrt(2) - 1)^2\n= 6 - 2*sqrt(2)", None),
    ("⟨x, y⟩/(‖x‖‖y‖)\n= (√2 + 1)/(√3·√3)\n= (1 + √2)/3", "exercise1.cos_angle"),
    ("dot(x, y)/(norm(x)*norm(y))\n= (sqrt(2) + 1)/3", "exercise1.cos_angle"),
    (r"\frac{\langle x, y \rangle}{\|x\| \, \|y\|}" "\n" r"= \frac{\sqrt{2} + 1}{\sqrt{3} \cdot \sqrt{3}}" "\n"
     r"= \frac{1 + \sqrt{2}}{3}", "exercise1.cos_angle"),
    ("x × y\n= (1·1 − 0·1, 0·1 − √2·1, √2·1 − 1·1)\n= (1, −√2, √2 − 1)", "exercise1.z"),
    ("cross(x, y)\n= [1, -sqrt(2), sqrt(2) - 1]", "exercise1.z"),
    ("1/(3(√2 − 1))\n= (√2 + 1)/(3(√2 − 1)(√2 + 1))\n= (√2 + 1)/(3(2 − 1))\n= (1 + √2)/3", "exercise1.cos_angle"),
    ("1/√(6 − 2√2)\n= √(6 − 2√2)/(6 − 2√2)\n= √(6 − 2√2)(6 + 2√2)/((6 − 2√2)(6 + 2√2))\n"
     "= √(6 − 2√2)(6 + 2√2)/28", None),
])
def test_the_sheets_own_exercise1_derivations_are_correct_line_by_line(text, quantity):
    working = check_working(text, exercise="exercise1", quantity=quantity)
    assert statuses(working) == [("correct", "correct")] * len(text.splitlines())
    assert working.all_correct and working.first_wrong is None
    assert working.reaches is (None if quantity is None else True)


def test_the_expansion_without_the_unit_direction_needs_no_assumption():
    working = check_working(EXPANSION, exercise="exercise2")
    assert working.all_correct and len(working.lines) == 4
    assert "expansion" in working.lines[2].verdict.method


@pytest.mark.parametrize("how", ["line", "teacher"])
def test_the_expansion_with_a_unit_direction_is_correct_once_it_is_assumed(how):
    text = ("assume ‖d‖ = 1\n" if how == "line" else "") + EXPANSION + UNIT
    working = check_working(text, exercise="exercise2", assumptions=["norm(d) = 1"] if how == "teacher" else None,
                            quantity="exercise2.quadratic")
    assert working.all_correct and working.reaches is True
    assert any("Gröbner" in line.verdict.method for line in working.lines)


def test_dropping_the_norm_of_d_without_the_assumption_is_caught_at_its_line():
    working = check_working(EXPANSION + UNIT, exercise="exercise2")
    assert working.first_wrong == 5
    line = working.lines[4]
    assert (line.status, line.verdict.code) == ("incorrect", "assumption_not_given")
    assert "‖d‖ = 1" in line.verdict.feedback and "assume" in line.verdict.feedback
    assert working.lines[5].status == "correct"  # judged against the line before: one slip, one wrong line


def test_the_roots_are_decided_from_the_quadratic_and_reach_both_results():
    for quantity in ("exercise2.t_near", "exercise2.t_far"):
        working = check_working(ROOTS, exercise="exercise2", quantity=quantity)
        assert working.all_correct and working.reaches is True, working
    assert "same real solutions" in working.lines[3].verdict.method


@pytest.mark.parametrize("text", [
    "t² − 2at + ‖c‖² − r² = 0\n<=> t = (2a +- sqrt(4a^2 - 4norm(c)^2 + 4r^2))/2\n<=> t = a +- sqrt(r^2 - D^2)",
    r"t^2 - 2at + a^2 + D^2 - r^2 = 0" "\n" r"\iff (t - a)^2 = r^2 - D^2" "\n" r"&\iff t = a \pm \sqrt{r^2 - D^2} \\",
    "t² − 2at + a² + D² − r² = 0\n⇔ t = a + √(r² − D²) or t = a − √(r² − D²)",
    "(t − a)² = r² − D²\n⇒ t = a + √(r² − D²)",
])
def test_the_roots_in_other_syntax_are_correct(text):
    assert check_working(text, exercise="exercise2").all_correct


@pytest.mark.parametrize("text, line, code", [
    ("⟨z, z⟩\n= 6 − 2√2\n= 2√2 − 6", 3, "wrong_sign"),                       # the whole sign
    ("⟨z, z⟩\n= 1 + 2 + 3 − 2√2\n= 1 + 2 + 3 + 2√2", 3, "wrong_sign"),       # one term's sign
    ("⟨z, z⟩\n= 2(3 − √2)\n= 3 − √2", 3, "dropped_factor"),                  # a constant factor
    ("⟨z, z⟩\n= 1 + 2 + (√2 − 1)²\n= 1 + 2 + 2 + 1", 3, "wrong_square"),     # (a − b)² as a² + b²
    ("⟨z, z⟩\n= 1 + 2 + (√2 − 1)²\n= 1 + 2 + 2 + 1 − 3√2", 3, "incorrect"),  # wrong, and no slip it can name
    ("(t − a)² − r²\n= t² + a² − r²", 2, "wrong_square"),
    ("t² − 2at + a² + D² − r² = 0\n⇔ (t − a)² = r² − D²\n⇔ t = a + √(r² − D²)", 3, "lost_root"),
    ("t² − 2at + a² + D² − r² = 0\n⇔ t = a ± √(r² + D²)", 2, "gained_root"),
    ("t(t − 2a) = 0\n⇔ t − 2a = 0", 2, "dropped_factor"),                    # a factor in t divided out
    ("(t − a)² = r² − D²\n⇒ t = a ± √(r² + D²)", 2, "gained_root"),
])
def test_each_slip_is_caught_at_its_line_with_what_is_wrong(text, line, code):
    working = check_working(text, exercise="exercise2" if "t" in text else "exercise1")
    assert working.first_wrong == line
    wrong = working.lines[line - 1]
    assert (wrong.status, wrong.verdict.code, wrong.verdict.exact) == ("incorrect", code, True)
    assert all(other.status == "correct" for other in working.lines if other.line != line)


def test_a_lost_root_is_shown_with_the_point_where_it_is_lost():
    working = check_working("(t − a)² = r² − D²\n⇔ t = a + √(r² − D²)", exercise="exercise2")
    feedback = working.lines[1].verdict.feedback
    assert "solves the line before, not this one" in feedback and "(at " in feedback and "r = " in feedback


def test_a_line_after_an_invalid_one_is_judged_against_the_last_line_read():
    working = check_working("⟨z, z⟩\n= 6 − # 2√2\n= 6 − 2√2", exercise="exercise1")
    assert [line.status for line in working.lines] == ["correct", "invalid", "correct"]
    assert working.first_wrong == 2 and "'#' at position 6" in working.lines[1].verdict.feedback


def test_blank_lines_are_ignored_and_lines_are_counted_without_them():
    working = check_working("\n\n⟨z, z⟩\n\n   \n= 6 + 2√2\n", exercise="exercise1")
    assert [line.line for line in working.lines] == [1, 2] and working.first_wrong == 2


@pytest.mark.parametrize("text, message", [
    ("= 1", "first line"),
    ("1\n2", "start the line with"),
    ("t = 1\n= 1\n⇔ t = 1", "compares equations"),
    ("1\n= t = 2", "one expression"),
    ("t = 1\n⇔ t = 1 or 2", "equation"),
    ("1\n= a ± 1", "±"),
])
def test_a_line_in_the_wrong_form_is_invalid_with_the_reason(text, message):
    working = check_working(text, exercise="exercise2")
    wrong = working.lines[working.first_wrong - 1]
    assert wrong.status == "invalid" and message in wrong.verdict.feedback


def test_the_json_contract():
    data = check_working(ROOTS, exercise="exercise2", quantity="exercise2.t_far").to_json()
    assert set(data) == {"lines", "first_wrong", "all_correct", "reaches"}
    assert all(set(line) == {"line", "text", "verdict", "code", "feedback", "method"} for line in data["lines"])
    assert [line["line"] for line in data["lines"]] == [1, 2, 3, 4] and data["reaches"] is True


def test_a_variants_numbers_are_its_vectors():
    from derivations import variants

    mine = variants(1, seed=7)[0]
    z = mine.answers["exercise1.z"]
    working = check_working(f"x × y\n= {z}", exercise="exercise1", variant=mine.id, quantity="exercise1.z")
    assert working.all_correct and working.reaches is True
    assert not check_working("x × y\n= (1, −√2, √2 − 1)", exercise="exercise1", variant=mine.id).all_correct


def test_the_last_line_must_reach_the_quantity_when_one_is_given():
    working = check_working("⟨z, z⟩\n= 6 − 2√2", exercise="exercise1", quantity="exercise1.norm_z")
    assert working.first_wrong is None and working.reaches is False and not working.all_correct
    with pytest.raises(AssertionError, match="norm_z"):
        working.assert_correct()


def test_assert_correct_names_the_first_wrong_line_for_otter_and_nbgrader():
    assert check_working(ROOTS, exercise="exercise2").assert_correct().all_correct
    with pytest.raises(AssertionError, match=r"line 2 \(= 6 \+ 2√2\): A sign is wrong"):
        check_working("⟨z, z⟩\n= 6 + 2√2", exercise="exercise1").assert_correct()


def test_the_jupyter_card_shows_each_line_with_its_verdict_escaped():
    card = check_working("⟨z, z⟩\n= 6 + 2√2\n= <b>", exercise="exercise1")._repr_html_()
    assert card.count("<tr>") == 3 and "⟨z, z⟩" in card and "A sign is wrong" in card
    assert "<b>" not in card and "&lt;b&gt;" in card
    assert "line 2" in card and 'src="data:image/svg+xml,' in card


@pytest.mark.parametrize("kwargs, argument", [
    ({"exercise": "exercise3"}, "exercise"),
    ({"exercise": "exercise1", "variant": "no-such-variant"}, "variant"),
    ({"exercise": "exercise2", "assumptions": "‖d‖ = 1"}, "assumptions"),
    ({"exercise": "exercise2", "assumptions": ["‖d‖ ="]}, "assumptions"),
    ({"exercise": "exercise2", "assumptions": ["d > 0"]}, "assumptions"),
    ({"exercise": "exercise1", "quantity": "exercise2.t_far"}, "quantity"),
])
def test_a_teachers_bad_argument_is_a_value_error_naming_it(kwargs, argument):
    with pytest.raises(ValueError, match=argument):
        check_working("1", **kwargs)


def test_more_lines_than_the_limit_are_cut_with_an_invalid_line():
    working = check_working("1\n" + "= 1\n" * LINES, exercise="exercise1")
    assert len(working.lines) == LINES + 1 and working.first_wrong == LINES + 1
    assert "limit" in working.lines[-1].verdict.feedback


@pytest.mark.parametrize("text", [None, 42, "", " \n\t\n", "x" * 100_001])
def test_no_text_or_too_much_is_one_invalid_line(text):
    working = check_working(text, exercise="exercise1")
    assert isinstance(working, Working) and [line.status for line in working.lines] == ["invalid"]
    assert not working.all_correct and working.first_wrong == 1


def test_a_gradebook_summary_names_each_line_and_the_first_wrong_ones_feedback():
    from derivations.answers import working_for

    working = working_for("exercise2.t_far", "(t − a)² = r² − D²\n⇔ t = a + √(r² − D²)\n⇔ t − a = √(r² − D²)",
                          limits=PATIENT)
    assert working.reaches is True and working.first_wrong == 2
    summary = working.summary()
    assert summary.startswith("working: 1 correct; 2 lost_root; 3 correct. Line 2: A solution of the line before")
    assert working_for("exercise2.t_near", ROOTS, limits=PATIENT).summary() == "working: 1–4 correct"


def test_the_preview_reads_each_line_without_judging_it():
    from derivations.answers.working import preview

    shown = preview("assume ‖d‖ = 1\n\n‖td − c‖²\n= ⟨td − c, td − c⟩ +\n⇔ t = a ± 1", exercise="exercise2")
    assert [entry["line"] for entry in shown] == [1, 2, 3, 4]
    assert shown[1]["interpreted"]["text"] == "‖t·d − c‖²" and "<math" in shown[1]["interpreted"]["mathml"]
    assert shown[2]["interpreted"] is None and "ends too early" in shown[2]["error"]
    assert shown[3]["interpreted"]["text"] == "⇔ t = a + 1 or t = a − 1"


@pytest.mark.parametrize("text", ["assume 0 = 1\n1\n= 2", "assume ‖d‖ = 1\nassume ‖d‖ = 2\n1\n= 2",
                                  "assume t = 1\nassume t = 2\n1\n= 2"])
def test_an_assumption_that_would_prove_everything_is_invalid(text):
    working = check_working(text, exercise="exercise2")
    assert working.lines[-1].status == "incorrect" and not working.all_correct
    assert any(line.status == "invalid" and line.relation == "assume" for line in working.lines)


def test_lines_after_an_unreadable_first_line_say_there_is_nothing_to_compare():
    working = check_working("‖d‖ +\n= 1", exercise="exercise2")
    assert [line.status for line in working.lines] == ["invalid", "invalid"]
    assert "nothing to compare" in working.lines[1].verdict.feedback


def test_check_working_is_exported_from_the_package():
    import derivations

    assert derivations.check_working is _check_working


def test_a_line_cut_by_its_time_limit_is_undecided_never_passed():
    working = _check_working(ROOTS, exercise="exercise2", limits=replace(LIMITS, seconds=1e-6))
    assert [line.status for line in working.lines] == ["undecided"] * 4
    assert all("time limit" in line.verdict.method for line in working.lines) and not working.all_correct
