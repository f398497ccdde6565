"""The README stays true: its Python example runs, and its Quick start is the two commands CI runs."""

import re
import subprocess
import sys
from pathlib import Path

README = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")


def test_python_example_runs(tmp_path):
    example = "\n".join(re.findall(r"```python\n(.*?)```", README, re.S))
    script = tmp_path / "example.py"
    script.write_text(example, encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, check=False,
                          cwd=Path(__file__).parents[1])
    assert done.returncode == 0, done.stderr


def test_quick_start_is_the_two_commands_ci_runs():
    block = README.split("## Quick start", 1)[1].split("```", 2)[1]
    commands = [line for line in block.splitlines() if line.strip()]
    assert commands == ['pip install -e . && derivations', 'pip install -e ".[test]" && pytest']
    ci = (Path(__file__).parents[1] / ".ci" / "run").read_text(encoding="utf-8")
    assert commands[1] in ci


def test_commands_table_is_one_table():
    section = README.split("## Commands", 1)[1].split("\n## ", 1)[0]
    rows = [n for n, line in enumerate(section.splitlines()) if line.startswith("| `derivations")]
    table = section.splitlines()[rows[0]:rows[-1] + 1]
    assert all(line.startswith("|") for line in table)  # a blank line would end the table and show raw pipes
    assert len(rows) >= 6
