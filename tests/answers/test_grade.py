"""Grading a class's CSV: one result row per input row, in order; carried forward, guarded; malformed files."""

import csv
import io

import pytest

from derivations.answers.grade import (
    MalformedFile,
    check_scores,
    grade,
    parse_submissions,
    read_submissions,
    results_csv,
)
from derivations.sheet.variants import variants

Z_WRONG = "[1, -sqrt(2), sqrt(2)+1]"  # the sign of √2 in z3 flipped
ROWS = [  # (student, variant, quantity, answer, expected code)
    ("ann", "", "exercise1.cos_angle", "(1+sqrt(2))/3", "correct"),
    ("ann", "", "exercise1.z", Z_WRONG, "incorrect"),
    ("ann", "", "exercise1.norm_z", "sqrt(6+2*sqrt(2))", "carried_forward"),
    ("ann", "", "exercise1.z_hat", Z_WRONG + "/sqrt(6+2*sqrt(2))", "carried_forward"),
    ("ann", "", "exercise1.norm_x", "sqrt(2)", "incorrect"),
    ("bob", "", "exercise1.z", "[1, 1, 1]", "incorrect"),              # a stock answer ...
    ("bob", "", "exercise1.norm_z", "sqrt(3)", "incorrect"),           # ... earns nothing forward
    ("bob", "", "exercise1.z_hat", Z_WRONG + "/sqrt(6+2*sqrt(2))", "incorrect"),  # ann's z is not bob's
    ("bob", "", "exercise1.norm_x", "__import__('os').system('echo hacked')", "invalid"),
    ("bob", "", "exercise1.norm_x", "   ", "invalid"),
    ("bob", "", "exercise1.no_such", "1", "invalid"),
    ("bob", "no-such-variant", "exercise1.norm_x", "sqrt(3)", "invalid"),
    ("bob", "", "exercise1.norm_x", "sqrt(" * 300, "invalid"),
    ("bob", "", "exercise1.norm_x", "1+" * 100_000 + "1", "invalid"),  # 200 001 characters
    ("bob", "", "exercise1.norm_x", "sqrt(3)", "correct"),
]


def _csv(rows, header=("student", "variant", "quantity", "answer")):
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return out.getvalue()


@pytest.fixture(scope="module")
def graded():
    header, rows = parse_submissions(_csv([r[:4] for r in ROWS]))
    return header, rows, grade(header, rows, workers=2)


def test_one_result_row_per_input_row_in_order(graded):
    header, rows, verdicts = graded
    table = list(csv.reader(io.StringIO(results_csv(header, rows, verdicts))))
    assert table[0] == ["student", "variant", "quantity", "answer", "verdict", "code", "score", "feedback"]
    assert [row[:4] for row in table[1:]] == [list(r[:4]) for r in ROWS]
    assert [row[5] for row in table[1:]] == [r[4] for r in ROWS]


def test_scores_and_verdicts(graded):
    _, _, verdicts = graded
    by_code = {v.code: v for v in verdicts}
    assert by_code["correct"].score == 1.0 and by_code["incorrect"].score == 0.0
    assert by_code["carried_forward"].verdict == "incorrect" and 0 < by_code["carried_forward"].score < 1
    assert "earlier answer (z)" in by_code["carried_forward"].feedback
    assert all(v.verdict == "invalid" and v.feedback for v in verdicts if v.code == "invalid")


def test_invalid_rows_say_why(graded):
    _, _, verdicts = graded
    feedback = [v.feedback for v, r in zip(verdicts, ROWS) if r[4] == "invalid"]
    assert any("empty" in f for f in feedback) and any("no_such" in f for f in feedback)
    assert any("variant" in f for f in feedback) and any("unexpected character" in f for f in feedback)


def test_one_worker_gives_the_same_results(graded):
    header, rows, verdicts = graded
    assert [(v.code, v.score) for v in grade(header, rows, workers=1)] == [(v.code, v.score) for v in verdicts]


def test_carried_forward_uses_the_latest_earlier_answer():
    rows = [("cy", "", "exercise1.z", Z_WRONG), ("cy", "", "exercise1.z", "[2, 2, 3]"),
            ("cy", "", "exercise1.norm_z", "sqrt(6+2*sqrt(2))"),  # follows the first z, not the latest
            ("di", "", "exercise1.norm_z", "sqrt(6+2*sqrt(2))"),  # no earlier z at all
            ("ed", "", "exercise1.norm_z", "sqrt(6+2*sqrt(2))"), ("ed", "", "exercise1.z", Z_WRONG)]  # z comes later
    header, parsed = parse_submissions(_csv(rows))
    verdicts = grade(header, parsed, workers=1)
    assert all(v.verdict == "incorrect" and v.code != "carried_forward" for v in verdicts)


def test_carried_forward_in_a_variant_and_per_quantity_scores():
    v = variants(1, 21)[0]
    wrong_inner = v.answers["exercise1.inner_xy"] + " + sqrt(2)*0 + 1"
    cos = f"({wrong_inner})/(({v.answers['exercise1.norm_x']})*({v.answers['exercise1.norm_y']}))"
    rows = [("fay", v.id, "exercise1.inner_xy", wrong_inner), ("fay", v.id, "exercise1.cos_angle", cos)]
    header, parsed = parse_submissions(_csv(rows))
    scores = {"exercise1.cos_angle": {"carried_forward": 0.25}}
    verdicts = grade(header, parsed, workers=1, scores=scores)
    assert [x.code for x in verdicts] == ["incorrect", "carried_forward"] and verdicts[1].score == 0.25


def test_a_ragged_row_is_kept_and_invalid():
    header, rows = parse_submissions("student,variant,quantity,answer\nann,,exercise1.norm_x,sqrt(3),extra\nann,,\n")
    verdicts = grade(header, rows, workers=1)
    assert [v.code for v in verdicts] == ["invalid", "invalid"] and "quoted" in verdicts[0].feedback
    assert len(results_csv(header, rows, verdicts).splitlines()) == 3


@pytest.mark.parametrize("data, problem", [
    (b"", "empty"),
    (b"name,answer\nann,1\n", "missing column(s) student, variant, quantity"),
    (b"student,variant,quantity,answer\nann,,exercise1.z,\xff\n", "not UTF-8"),
    (b'student,variant,quantity,answer\nann,,exercise1.z,"[1, 2\n', "not CSV"),
    (b"\x00\x01\x02PK\x03\x04", "not CSV"),
])
def test_a_malformed_file_is_one_line_naming_the_problem(tmp_path, data, problem):
    path = tmp_path / "subs.csv"
    path.write_bytes(data)
    with pytest.raises(MalformedFile, match="subs.csv: ") as error:
        read_submissions(path)
    assert problem in str(error.value) and "\n" not in str(error.value)


def test_a_byte_order_mark_is_not_part_of_the_header(tmp_path):
    path = tmp_path / "bom.csv"
    path.write_bytes("student,variant,quantity,answer\nann,,exercise1.norm_x,sqrt(3)\n".encode("utf-8-sig"))
    header, rows = read_submissions(path)
    assert header[0] == "student" and len(rows) == 1


@pytest.mark.parametrize("scores", [[], {"*": 1}, {"*": {"bogus": 1}}, {"*": {"correct": 2}}, {"*": {"correct": True}}])
def test_bad_score_tables_are_refused(scores):
    with pytest.raises(ValueError, match="scores"):
        check_scores(scores)


def test_the_per_answer_time_bound_holds_for_every_row():
    from derivations.answers.limits import Limits

    header, rows = parse_submissions(_csv([("gus", "", "exercise1.norm_x", "sqrt(3)"),
                                           ("gus", "", "exercise1.z", Z_WRONG)]))
    verdicts = grade(header, rows, workers=1, limits=Limits(seconds=1e-6))
    assert [v.code for v in verdicts] == ["invalid", "invalid"]
    assert all("time limit" in v.feedback for v in verdicts)


def _codes(rows):
    header, parsed = parse_submissions(_csv(rows))
    return [v.code for v in grade(header, parsed, workers=1)]


@pytest.mark.parametrize("earlier, later", [
    (("exercise1.inner_xy", "2"), ("exercise1.cos_angle", "2/3")),                    # the √2 forgotten
    (("exercise1.inner_xy", "-(1+sqrt(2))"), ("exercise1.cos_angle", "-(1+sqrt(2))/3")),  # a sign slip
    (("exercise1.z", "[1, 2, 3]"), ("exercise1.z_hat", "[1, 2, 3]/sqrt(14)")),
    (("exercise1.z", "[2, 2, 1]"), ("exercise1.norm_z", "3")),
])
def test_an_ordinary_slip_carries_forward(earlier, later):
    codes = _codes([("hal", "", *earlier), ("hal", "", *later)])
    assert codes[0] not in ("correct", "invalid") and codes[1] == "carried_forward"


def test_u_from_a_wrong_z_carries_forward():
    import sympy as sp

    from derivations.sheet.exercise1 import A_value
    from derivations.sheet.variants import ascii_text

    z = sp.Matrix([2, 2, 1])  # ‖z‖ = 3
    u = ascii_text(A_value * z) + "/3"
    assert _codes([("hal", "", "exercise1.z", "[2, 2, 1]"), ("hal", "", "exercise1.u", u)])[1] == "carried_forward"


def test_a_wrong_D_squared_carries_into_the_roots_of_a_variant():
    import sympy as sp

    from derivations.sheet.variants import ascii_text

    v = variants(1, 5, cases=["secant"])[0]
    a, D2 = v.d.dot(v.c - v.o), v.expected("exercise2.D_squared")
    wrong = D2 + 1 if D2 + 1 < v.r**2 else D2 - 1
    roots = [ascii_text(a - sp.sqrt(v.r**2 - wrong)), ascii_text(a + sp.sqrt(v.r**2 - wrong))]
    rows = [("ivy", v.id, "exercise2.D_squared", ascii_text(wrong)),
            ("ivy", v.id, "exercise2.t_near", roots[0]), ("ivy", v.id, "exercise2.t_far", roots[1])]
    assert _codes(rows) == ["incorrect", "carried_forward", "carried_forward"]


@pytest.mark.parametrize("rows", [
    [("exercise1.z", "[0, 0, 0]"), ("exercise1.norm_z", "0")],
    [("exercise1.z", "0"), ("exercise1.norm_z", "0")],
    [("exercise1.inner_xy", "0"), ("exercise1.cos_angle", "0")],
    [("exercise1.z", "[1, -1, 1]"), ("exercise1.norm_z", "sqrt(3)")],
])
def test_a_stock_answer_earns_nothing_forward(rows):
    codes = _codes([("jo", "", *row) for row in rows])
    assert codes[0] != "correct" and codes[1] == "incorrect"


SPREADSHEET_ROWS = [("kim", "", "exercise1.cos_angle", "(1+sqrt(2))/3"), ("kim", "", "exercise1.z", "[1, 2; 3]"),
                    ("lee", "", "exercise1.norm_x", "-sqrt(3)"), ("lee", "", "exercise1.angle", "acos((1+sqrt(2))/3)")]


@pytest.mark.parametrize("delimiter, encoding, newline", [
    (";", "utf-8", "\n"), ("\t", "utf-8", "\n"), (",", "utf-8-sig", "\r\n"), (";", "utf-8-sig", "\r\n"),
])
def test_semicolon_tab_and_excel_files_grade_like_comma_ones(tmp_path, delimiter, encoding, newline):
    def written(delimiter, encoding, newline):
        out = io.StringIO()
        csv.writer(out, delimiter=delimiter, lineterminator=newline).writerows(
            [("student", "variant", "quantity", "answer"), *SPREADSHEET_ROWS])
        path = tmp_path / f"subs-{len(list(tmp_path.iterdir()))}.csv"
        path.write_bytes(out.getvalue().encode(encoding))
        return read_submissions(path)

    comma = written(",", "utf-8", "\n")
    other = written(delimiter, encoding, newline)
    assert other == comma and other[1] == [list(r) for r in SPREADSHEET_ROWS]
    assert [v.code for v in grade(*other, workers=1)] == [v.code for v in grade(*comma, workers=1)]


def test_a_missing_column_echoes_the_whole_header():
    with pytest.raises(MalformedFile) as error:
        parse_submissions("student;variant;quantity;answers\nann;;exercise1.norm_x;sqrt(3)\n")
    assert "'student', 'variant', 'quantity', 'answers'" in str(error.value)
    assert "missing column(s) answer;" in str(error.value)


def test_short_quantity_names_grade_as_the_full_ones():
    short = [(s, v, q.partition(".")[2], a) for s, v, q, a in SPREADSHEET_ROWS]
    assert _codes(short) == _codes(SPREADSHEET_ROWS)
    assert "correct" in _codes(short)


def test_an_ambiguous_short_name_names_both_quantities():
    from derivations.answers.grade import full_name

    name, problem = full_name("t", ("exercise1.t", "exercise2.t", "exercise2.u"))
    assert "exercise1.t or exercise2.t" in problem
    assert full_name("u", ("exercise1.t", "exercise2.u")) == ("exercise2.u", None)
    assert full_name("exercise9.w", ()) == ("exercise9.w", None)


def test_a_cell_a_spreadsheet_would_run_is_written_as_text_and_read_back_as_typed():
    header, rows = parse_submissions(_csv([("=cmd()", "", "exercise1.z", "-[-1, sqrt(2), 1-sqrt(2)]"),
                                           ("mo", "", "exercise1.norm_x", "'-sqrt(3)")]))
    verdicts = grade(header, rows, workers=1)
    assert [v.code for v in verdicts] == ["correct", "wrong_sign"]
    written = list(csv.reader(io.StringIO(results_csv(header, rows, verdicts))))
    assert written[1][0] == "'=cmd()" and written[1][3] == "'-[-1, sqrt(2), 1-sqrt(2)]"
    again_header, again = parse_submissions(results_csv(header, rows, verdicts))
    assert [v.code for v in grade(again_header, again, workers=1)] == [v.code for v in verdicts]
