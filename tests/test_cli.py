"""The command line keeps its contract: default verify, JSON shape, exit status, render formats."""

import json
import subprocess
import sys

import pytest
import sympy as sp

from derivations.cli import main


def test_default_is_verify_and_succeeds(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "every step verified" in out and "✓ norm_z" in out


def test_json_contract(capsys):
    assert main(["verify", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["all_verified"] is True
    names = [e["name"] for e in data["exercises"]]
    assert names[:2] == ["exercise1", "exercise2"]
    for exercise in data["exercises"]:
        assert set(exercise) >= {"name", "title", "steps", "results", "notes"}
        for step in exercise["steps"]:
            assert set(step) >= {"id", "title", "latex", "verified", "method"}
        for result in exercise["results"].values():
            sp.sympify(result["expr"])  # our own output, trusted: parseable by SymPy as the contract says
    ex1 = data["exercises"][0]
    assert sp.sympify(ex1["results"]["cos_angle"]["expr"]) == (1 + sp.sqrt(2)) / 3


def test_exercise_filter_and_flag_without_command(capsys):
    assert main(["--json", "--exercise", "exercise2"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [e["name"] for e in data["exercises"]] == ["exercise2"]


def test_unknown_exercise_is_a_clear_error(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["verify", "--exercise", "exercise9"])
    assert exit_info.value.code == 2
    assert "exercise9" in capsys.readouterr().err


def test_exit_status_is_nonzero_when_a_step_fails(monkeypatch, capsys):
    from derivations.sheet import exercise1

    broken = exercise1.derivation()
    monkeypatch.setattr(type(broken), "all_verified", property(lambda self: False))
    assert main(["verify", "--exercise", "exercise1"]) == 1


@pytest.mark.parametrize("fmt, marker", [("markdown", "$$"), ("latex", r"\documentclass")])
def test_render_formats(capsys, fmt, marker):
    assert main(["render", "--format", fmt]) == 0
    out = capsys.readouterr().out
    assert marker in out and "Exercise 2" in out


def test_python_dash_m_runs_the_main_job():
    done = subprocess.run([sys.executable, "-m", "derivations", "--exercise", "exercise1"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert "steps verified" in done.stdout
