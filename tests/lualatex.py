"""Compile a LaTeX document with lualatex and list what went wrong: errors, missing glyphs, overfull lines."""

import shutil
import subprocess

import pytest

needed = pytest.mark.skipif(shutil.which("lualatex") is None,
                            reason="lualatex is not installed (apt-get install texlive-luatex "
                                   "texlive-latex-recommended fonts-lmodern)")


def problems(directory, name, source):
    """Compile ``source`` as ``directory/name.tex``; the log's error, missing-glyph and overfull lines (none: clean)."""
    (directory / f"{name}.tex").write_text(source, encoding="utf-8")
    done = subprocess.run(["lualatex", "-interaction=nonstopmode", "-halt-on-error", f"{name}.tex"],
                          cwd=directory, capture_output=True, text=True, timeout=300, check=False)
    log = (directory / f"{name}.log").read_text(encoding="utf-8", errors="replace")
    assert done.returncode == 0, log[-2000:]
    return [line for line in log.splitlines()
            if line.startswith("!") or "Missing character" in line or line.startswith("Overfull")]
