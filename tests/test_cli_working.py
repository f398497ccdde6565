"""derivations working: a student's working from a file, line by line, as text or the JSON contract."""

import json

from derivations.cli import main

ROOTS = "t² − 2at + a² + D² − r² = 0\n⇔ (t − a)² = r² − D²\n⇔ t = a ± √(r² − D²)\n"


def test_a_correct_working_exits_0_with_the_json_contract(tmp_path, capsys):
    path = tmp_path / "roots.txt"
    path.write_text(ROOTS, encoding="utf-8")
    assert main(["working", str(path), "--exercise", "exercise2", "--quantity", "exercise2.t_near", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["all_correct"] is True and data["first_wrong"] is None and data["reaches"] is True
    assert [line["verdict"] for line in data["lines"]] == ["correct"] * 3


def test_a_slip_exits_1_and_the_text_names_the_first_wrong_line(tmp_path, capsys):
    path = tmp_path / "expansion.txt"
    text = "‖td − c‖² − r²\n\n= t²‖d‖² − 2t⟨d, c⟩ + ‖c‖² − r²\n= t² − 2t⟨d, c⟩ + ‖c‖² − r²\n"
    path.write_text(text, encoding="utf-8")
    assert main(["working", str(path), "--exercise", "exercise2"]) == 1
    out = capsys.readouterr().out
    assert "assumption_not_given" in out and "first wrong line: 3" in out
    assert main(["working", str(path), "--exercise", "exercise2", "--assume", "‖d‖ = 1"]) == 0


def test_a_missing_file_or_a_bad_assumption_exits_2_naming_it(tmp_path, capsys):
    assert main(["working", str(tmp_path / "none.txt"), "--exercise", "exercise1"]) == 2
    assert "cannot read" in capsys.readouterr().err
    path = tmp_path / "w.txt"
    path.write_text("1", encoding="utf-8")
    assert main(["working", str(path), "--exercise", "exercise2", "--assume", "‖d‖ ="]) == 2
    assert "assumptions" in capsys.readouterr().err
