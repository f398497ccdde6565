"""The variants, check --variant and grade commands keep their contracts (DESIGN.md)."""

import csv
import json
import subprocess
import sys

from derivations.cli import main


def test_variants_json_contract(capsys):
    assert main(["variants", "--count", "2", "--seed", "3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["seed"] == 3 and len(data["variants"]) == 2
    for v in data["variants"]:
        assert set(v) == {"id", "note", "all_verified", "parameters", "answers"} and v["all_verified"] is True
        assert set(v["parameters"]) == {"x", "y", "A", "o", "d", "c", "r"}
        assert v["answers"]["exercise2.case"] in ("secant", "tangent", "miss")
        assert "exercise1.norm_x" in v["answers"] and "exercise1.z" in v["answers"]
    assert main(["variants", "--count", "2", "--seed", "3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == data


def test_variants_out_writes_handouts_and_a_key(tmp_path, capsys):
    assert main(["variants", "--count", "2", "--seed", "3", "--cases", "secant,miss", "--out", str(tmp_path)]) == 0
    ids = [line.split(":")[0].split()[-1] for line in capsys.readouterr().out.splitlines()[:2]]
    for identifier in ids:
        handout = (tmp_path / f"{identifier}.md").read_text(encoding="utf-8")
        assert "Exercise 1" in handout and "✗" not in handout
        assert (tmp_path / f"{identifier}.tex").read_text(encoding="utf-8").startswith("%")
        assert "exercise1.u" in (tmp_path / f"{identifier}-questions.md").read_text(encoding="utf-8")
    key = json.loads((tmp_path / "answer_key.json").read_text(encoding="utf-8"))
    assert [v["id"] for v in key["variants"]] == ids
    assert all(v["answers"]["exercise2.case"] != "tangent" for v in key["variants"])
    rows = list(csv.reader((tmp_path / "answer_key.csv").read_text(encoding="utf-8").splitlines()))
    assert rows[0] == ["variant", "quantity", "answer"] and len(rows) > 20


def test_check_against_a_variant(capsys):
    main(["variants", "--count", "1", "--seed", "3", "--json"])
    v = json.loads(capsys.readouterr().out)["variants"][0]
    assert main(["check", "--variant", v["id"], "exercise1.z", v["answers"]["exercise1.z"], "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["code"] == "correct"
    assert main(["check", "--variant", "no-such", "exercise1.z", "[1, 2, 3]", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["verdict"] == "invalid"


def test_grade_writes_every_row_and_a_summary(tmp_path, capsys):
    subs = tmp_path / "subs.csv"
    subs.write_text("student,variant,quantity,answer\nann,,exercise1.norm_x,sqrt(3)\nann,,exercise1.norm_y,2\n"
                    "bob,,exercise1.norm_x,\n", encoding="utf-8")
    out = tmp_path / "results.csv"
    assert main(["grade", str(subs), "--out", str(out), "--workers", "1"]) == 0
    rows = list(csv.DictReader(out.read_text(encoding="utf-8").splitlines()))
    assert [(r["student"], r["code"], r["score"]) for r in rows] == [("ann", "correct", "1"), ("ann", "incorrect", "0"),
                                                                      ("bob", "invalid", "0")]
    summary = capsys.readouterr().out
    assert "exercise1.norm_x: correct 1, invalid 1" in summary and "ann: 1 / 2" in summary


def test_a_malformed_file_exits_non_zero_with_one_line_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_bytes(b"student,quantity\n\xff\n")
    done = subprocess.run([sys.executable, "-m", "derivations", "grade", str(bad)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and "bad.csv: not UTF-8" in done.stderr and "Traceback" not in done.stderr


def test_variants_with_a_roster_give_each_student_a_variant_and_a_fresh_code(tmp_path, capsys):
    names = tmp_path / "names.csv"
    names.write_bytes("id;student\r\n1;Ann\r\n2;=HYPERLINK(\"x\")\r\n3;\r\n4;José\r\n".encode("utf-8-sig"))
    out = tmp_path / "sheets"
    assert main(["variants", "--count", "2", "--seed", "3", "--roster", str(names), "--out", str(out)]) == 0
    ids = [line.split(":")[0].split()[-1] for line in capsys.readouterr().out.splitlines()[:2]]
    roster = list(csv.DictReader((out / "roster.csv").read_text(encoding="utf-8").splitlines()))
    assert [r["student"] for r in roster] == ["Ann", "'=HYPERLINK(\"x\")", "José"]
    assert [r["variant"] for r in roster] == [ids[0], ids[1], ids[0]]
    codes = [r["code"] for r in roster]
    assert len(set(codes)) == 3 and all(len(c) == 8 and c.isalnum() and not set(c) & set("0O1IL") for c in codes)
    for k, r in enumerate(roster, 1):
        sheet = (out / f"student-{k:03d}-{r['variant']}-questions.md").read_text(encoding="utf-8")
        assert f"Your code: {r['code']}." in sheet
    assert (out / "questions.tex").read_text(encoding="utf-8").count(r"\section*{Assignment 1") == 3
    again = tmp_path / "again"
    assert main(["variants", "--count", "2", "--seed", "3", "--roster", str(names), "--out", str(again)]) == 0
    assert [r["code"] for r in csv.DictReader((again / "roster.csv").read_text(encoding="utf-8").splitlines())] != codes


def test_a_roster_without_a_student_column_is_one_line(tmp_path, capsys):
    names = tmp_path / "names.csv"
    names.write_text("name\nAnn\n", encoding="utf-8")
    assert main(["variants", "--count", "1", "--seed", "3", "--roster", str(names), "--out", str(tmp_path)]) == 2
    assert "missing column(s) student" in capsys.readouterr().err


def test_a_roster_with_no_names_is_one_line(tmp_path, capsys):
    names = tmp_path / "names.csv"
    names.write_text("student\n\n  \n", encoding="utf-8")
    assert main(["variants", "--count", "1", "--seed", "3", "--roster", str(names), "--out", str(tmp_path)]) == 2
    assert "names.csv: no names in its student column" in capsys.readouterr().err


def test_a_roster_s_file_is_what_the_page_reads(tmp_path, capsys):
    from derivations.serve.roster import read_roster

    names = tmp_path / "names.csv"
    names.write_text("student\n-Ann\nBo\n", encoding="utf-8")
    assert main(["variants", "--count", "1", "--seed", "3", "--roster", str(names), "--out", str(tmp_path)]) == 0
    found = read_roster(tmp_path / "roster.csv")
    assert sorted(s.name for s in found.values()) == ["-Ann", "Bo"] and len({s.variant for s in found.values()}) == 1


def test_a_roster_name_too_long_for_the_page_is_refused(tmp_path, capsys):
    names = tmp_path / "names.csv"
    names.write_text("student\n" + "A" * 101 + "\n", encoding="utf-8")
    assert main(["variants", "--count", "1", "--seed", "3", "--roster", str(names), "--out", str(tmp_path)]) == 2
    assert "longer than 100 characters" in capsys.readouterr().err
