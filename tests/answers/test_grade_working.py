"""Grading a working column: each row's working checked line by line, its summary after the answer's feedback."""

import csv
import io

from derivations.answers.grade import grade, parse_submissions, results_csv

NORM_Z = "‖z‖\n= √(⟨z, z⟩)\n= √(1 + 2 + (√2 − 1)²)\n= √(6 − 2√2)"
SLIP = "‖z‖\n= √(⟨z, z⟩)\n= √(3 + 2√2)"
SHEET_Z = "x × y\n= (1, -sqrt(2), sqrt(2)-1)"
RIGHT, WRONG = "sqrt(6 - 2*sqrt(2))", "sqrt(6 + 2*sqrt(2))"  # answers read with no note


def _graded(rows, header=("student", "variant", "quantity", "answer", "working"), workers=1, delimiter=","):
    out = io.StringIO()
    csv.writer(out, delimiter=delimiter).writerows([header, *rows])
    parsed = parse_submissions(out.getvalue())
    return parsed, grade(*parsed, workers=workers)


def test_each_working_is_summarised_after_the_feedback_and_the_score_stays_the_answers():
    _, verdicts = _graded([["ada", "", "exercise1.norm_z", RIGHT, NORM_Z],
                           ["bo", "", "norm_z", RIGHT, SLIP],
                           ["cy", "", "exercise1.norm_z", WRONG, NORM_Z],
                           ["di", "", "exercise1.norm_z", RIGHT, "  \n"]])
    assert verdicts[0].feedback == "Correct. working: 1–4 correct"
    assert verdicts[1].feedback.startswith("Correct. working: 1–2 correct; 3 incorrect. Line 3: Not correct")
    assert verdicts[2].feedback.endswith("working: 1–4 correct") and verdicts[2].code == "conjugate"
    assert verdicts[3].feedback == "Correct."
    assert [v.score for v in verdicts] == [1, 1, 0, 1]


def test_a_working_that_stops_short_of_the_result_says_so():
    _, (verdict,) = _graded([["ada", "", "exercise1.norm_z", RIGHT, "⟨z, z⟩\n= 6 − 2√2"]])  # ‖z‖², not ‖z‖
    assert verdict.feedback.endswith("working: 1–2 correct. The last line is not the value of exercise1.norm_z.")


def test_a_variants_row_checks_its_working_in_the_variants_numbers():
    _, verdicts = _graded([["ada", "2026-0", "exercise1.z", "[2 - sqrt(3), 2*sqrt(3), 2]", "x × y\n= (2 − √3, 2√3, 2)"],
                           ["bo", "2026-0", "exercise1.z", "[2 - sqrt(3), 2*sqrt(3), 2]", SHEET_Z],
                           ["cy", "", "exercise1.z", "(1, -sqrt(2), sqrt(2)-1)", SHEET_Z],
                           ["di", "2026-0", "exercise2.case", "tangent", "D² − r²"]])
    assert verdicts[0].feedback.endswith("working: 1–2 correct")
    assert "working: 1 correct; 2 incorrect. Line 2: Not correct: it is not equal to the line before in entry 1" in (
        verdicts[1].feedback)
    assert verdicts[2].feedback.endswith("working: 1–2 correct")
    assert verdicts[3].feedback == "Correct. working: 1 correct"  # a case has no value to reach


def test_hostile_or_unreadable_workings_are_invalid_lines_and_stop_nothing():
    _, verdicts = _graded([["ada", "", "exercise1.norm_z", RIGHT, "__import__('os').system('true')"],
                           ["bo", "", "exercise1.norm_z", RIGHT, "1\n" + "= 1\n" * 44],
                           ["cy", "", "exercise1.norm_z", RIGHT, "1\n= " + "1" * 2500],
                           ["di", "", "exercise9.x", "1", NORM_Z],
                           ["ed", "", "exercise1.norm_z", "", NORM_Z]])
    assert "working: 1 invalid. Line 1: This line could not be read: unexpected character '_'" in verdicts[0].feedback
    assert "working: 1–40 correct; 41 invalid" in verdicts[1].feedback and "beyond the limit 40" in verdicts[1].feedback
    assert "working: 1 correct; 2 invalid" in verdicts[2].feedback
    assert "working" not in verdicts[3].feedback and "working" not in verdicts[4].feedback  # no question to work to


def test_a_spreadsheets_guarding_apostrophe_is_taken_off_the_working():
    _, (verdict,) = _graded([["ada", "", "exercise1.norm_z", RIGHT, "'-‖z‖\n= −√(6 − 2√2)"]], delimiter=";")
    assert "working: 1–2 correct. The last line is not the value" in verdict.feedback  # −‖z‖ is not ‖z‖


def test_without_a_working_column_the_feedback_is_the_answers():
    (header, rows), verdicts = _graded([["ada", "", "exercise1.norm_z", RIGHT]],
                                       header=("student", "variant", "quantity", "answer"))
    assert verdicts[0].feedback == "Correct."


def test_many_workers_give_the_same_summaries_and_the_results_csv_holds_them():
    rows = [[f"s{k}", "", "exercise1.norm_z", RIGHT, [NORM_Z, SLIP][k % 2]] for k in range(6)]
    (header, parsed), alone = _graded(rows)
    _, together = _graded(rows, workers=2)
    assert [v.feedback for v in alone] == [v.feedback for v in together]
    out = list(csv.DictReader(io.StringIO(results_csv(header, parsed, together))))
    assert [row["feedback"] for row in out] == [v.feedback for v in alone] and out[0]["working"] == NORM_Z
