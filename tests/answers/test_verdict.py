"""A Verdict keeps the JSON contract, works in assert (nbgrader/otter style), renders in Jupyter; the CLI uses it."""

import json
import subprocess
import sys

import pytest

import derivations
from derivations.answers import CODES, Verdict, check, names
from derivations.cli import main


def test_assert_idiom_and_bool():
    assert check("exercise1.cos_angle", "(1+sqrt(2))/3").correct
    assert check("exercise1.cos_angle", "(1+sqrt(2))/3")
    assert not check("exercise1.cos_angle", "(1-sqrt(2))/3")
    with pytest.raises(AssertionError):
        assert check("exercise1.cos_angle", "0.8047").correct


def test_json_contract():
    data = check("exercise1.cos_angle", "(1-sqrt(2))/3").to_json()
    assert set(data) == {"verdict", "code", "feedback", "exact"}
    assert data["verdict"] == "incorrect" and data["code"] == "conjugate" and data["exact"] is True
    assert json.loads(json.dumps(data)) == data


def test_every_code_has_a_sentence_and_a_verdict():
    for code, (verdict, _sentence) in CODES.items():
        assert verdict in ("correct", "incorrect", "invalid")
        assert Verdict.of(code, "x").feedback.endswith(".")


def test_a_code_must_match_its_verdict():
    with pytest.raises(ValueError, match="does not go with"):
        Verdict("correct", "wrong_sign", "", True)


def test_card_for_jupyter_shows_the_verdict_the_code_and_the_answer_typed():
    card = check("exercise1.cos_angle", "2sqrt(2)/3 + 1/3")._repr_html_()
    assert "<strong>incorrect</strong>" in card and "<code>" not in card.split("</strong>")[1].split("</div>")[0]
    assert "Your answer: <code>2sqrt(2)/3 + 1/3</code>" in card
    assert 'src="data:image/svg+xml,' in card
    assert not any(ord(ch) > 0xFFFF or 0x2600 <= ord(ch) <= 0x27BF for ch in card)  # no emoji
    unsimplified = check("exercise1.cos_angle", "1/(3*(sqrt(2)-1))")._repr_html_()
    assert "<strong>correct</strong> · <code>correct_unsimplified</code>" in unsimplified


def test_card_escapes_the_students_text():
    card = check("exercise1.cos_angle", "<script>")._repr_html_()
    assert "<script>" not in card and "&lt;script&gt;" in card


def test_a_refutation_says_where_the_difference_is_nonzero():
    method = check("exercise1.norm_x", "2").method
    assert method == "refuted: the difference is nonzero: answer − expected = 2 − √3"
    assert check("exercise2.D_squared", "c1^2").method.startswith("refuted: the difference is nonzero at c₁ = ")


def test_unknown_quantity_is_the_teachers_error():
    with pytest.raises(ValueError, match="exercise1 has no result 'cosine'"):
        check("exercise1.cosine", "1")


def test_only_the_sheets_results_are_questions():
    assert [name.partition(".")[0] for name in names()] == ["exercise1"] * 9 + ["exercise2"] * 7
    with pytest.raises(ValueError, match="only the sheet's results"):
        check("formulations.textbook_t_near", "1")


def test_non_text_answer_is_invalid():
    assert check("exercise1.cos_angle", 0.8).verdict == "invalid"


def test_package_exports_check_and_equivalent_lazily():
    assert derivations.check is check
    code = "import sys, derivations; print('derivations.answers' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        derivations.nothing  # noqa: B018


def test_cli_check_json_and_exit_status(capsys):
    assert main(["check", "exercise1.cos_angle", "(1+sqrt(2))/3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"verdict": "correct", "code": "correct",
                                                   "feedback": "Correct.", "exact": True}
    assert main(["check", "exercise1.z", "--", "-[1, -sqrt(2), sqrt(2)-1]"]) == 1
    assert "wrong_sign" in capsys.readouterr().out


def test_cli_check_invalid_answer_and_unknown_quantity(capsys):
    assert main(["check", "exercise1.cos_angle", "__import__('os')", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["verdict"] == "invalid"
    assert main(["check", "exercise1.nothing", "1"]) == 2
    assert "no result 'nothing'" in capsys.readouterr().err
    assert main(["check", "exercise1.cos_angle"]) == 2


def test_cli_check_list_names_every_quantity_without_its_value(capsys):
    assert main(["check", "--list"]) == 0
    out = capsys.readouterr().out
    for quantity in names():
        assert quantity + ":" in out
    assert "sqrt" not in out


def test_cli_equiv(capsys):
    assert main(["equiv", "cos(x+y)", "cos(x)cos(y)-sin(x)sin(y)", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["verdict"] == "correct"
    assert main(["equiv", "t^2*(d1^2+d2^2+d3^2)", "t^2", "--assume", "d1^2+d2^2+d3^2 = 1"]) == 0
    capsys.readouterr()
    assert main(["equiv", "1", "[1, 2] + 1"]) == 2
    assert "teacher" in capsys.readouterr().err
