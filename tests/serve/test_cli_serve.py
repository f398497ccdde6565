"""``derivations serve``: a random teacher token is printed when none is given; bad options exit with a message."""

import os
import select
import subprocess
import sys
import time

import pytest

from derivations.cli import main, parser

from .server import ROOT, free_port

pytest.importorskip("uvicorn", reason="the serve extra is not installed (pip install -e '.[serve]')")


def test_it_binds_loopback_unless_told_otherwise():
    args = parser().parse_args(["serve"])
    assert (args.host, args.port, args.db, args.teacher_token) == ("127.0.0.1", 8000, "attempts.sqlite3", None)


def test_a_short_token_is_refused_before_anything_listens(tmp_path, capsys):
    assert main(["serve", "--teacher-token", "short", "--db", str(tmp_path / "a.sqlite3")]) == 2
    assert "token: expected a teacher token of at least 8 characters" in capsys.readouterr().err


def test_a_database_that_cannot_be_opened_is_named(tmp_path, capsys):
    missing = tmp_path / "no such directory" / "a.sqlite3"
    assert main(["serve", "--teacher-token", "long-enough-token", "--db", str(missing)]) == 2
    assert "--db: cannot open" in capsys.readouterr().err


def test_a_short_token_from_the_environment_is_refused_too(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("DERIVATIONS_TEACHER_TOKEN", "short")
    assert main(["serve", "--db", str(tmp_path / "a.sqlite3")]) == 2
    assert "at least 8 characters" in capsys.readouterr().err


def test_the_help_says_how_long_a_token_must_be_and_prefers_the_environment(capsys):
    with pytest.raises(SystemExit):
        main(["serve", "--help"])
    shown = " ".join(capsys.readouterr().out.split())
    assert "at least 8 characters" in shown and "prefer $DERIVATIONS_TEACHER_TOKEN" in shown and "--roster" in shown


@pytest.mark.parametrize("text, message", [("name,code\nAda,abc\n", "expected a header with the columns"),
                                           ("student,code\nAda,abc\nBo,abc\n", "row 3: the code of 'Bo'")])
def test_a_bad_roster_is_refused_before_anything_listens(tmp_path, capsys, text, message):
    roster = tmp_path / "roster.csv"
    roster.write_text(text, encoding="utf-8")
    assert main(["serve", "--teacher-token", "long-enough-token", "--db", str(tmp_path / "a.sqlite3"),
                 "--roster", str(roster)]) == 2
    error = capsys.readouterr().err
    assert error.startswith("derivations serve: --roster: ") and message in error and error.count("\n") == 1


def test_without_a_token_a_random_one_is_printed(tmp_path):
    port = free_port()
    command = [sys.executable, "-m", "derivations", "serve", "--port", str(port), "--db", str(tmp_path / "a.sqlite3")]
    environment = {k: v for k, v in os.environ.items() if k != "DERIVATIONS_TEACHER_TOKEN"}
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                               env={**environment, "PYTHONPATH": str(ROOT)})
    try:
        output, deadline = b"", time.monotonic() + 60
        while b"teacher token:" not in output and time.monotonic() < deadline:  # bounded by the deadline
            ready, _, _ = select.select([process.stdout], [], [], 1.0)
            if ready:
                output += os.read(process.stdout.fileno(), 4096)
        lines = output.decode().splitlines()
        assert lines[0] == f"practice page: http://127.0.0.1:{port}/   attempts: {tmp_path / 'a.sqlite3'}"
        token = lines[1].split()[2]
        assert lines[1].startswith("teacher token: ") and len(token) >= 20
    finally:
        process.terminate()
        process.wait(timeout=20)
        process.stdout.close()
