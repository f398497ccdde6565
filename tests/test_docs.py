"""The course site builds offline with Sphinx, warnings as errors: the handout, the notebooks, the API."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MISSING = [name for name in ("sphinx", "myst_nb", "sphinx_book_theme") if importlib.util.find_spec(name) is None]


@pytest.mark.slow
@pytest.mark.skipif(bool(MISSING), reason=f"the docs extra is not installed (pip install -e '.[docs]'): {MISSING}")
def test_site_builds_with_no_warning(tmp_path):
    done = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", "-c", "docs",
                           ".", str(tmp_path)], cwd=ROOT, capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    pages = {p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.html")}
    expected = {"docs/index.html", "docs/_generated/handout.html", "docs/api.html", "docs/benchmarks.html",
                "notebooks/01_vectors.html", "notebooks/04_check_your_answers.html"}
    assert expected <= pages
    handout = (tmp_path / "docs" / "_generated" / "handout.html").read_text(encoding="utf-8")
    assert "Appendix: how each step was decided" in handout
    api = (tmp_path / "docs" / "api.html").read_text(encoding="utf-8")
    assert "derivations.roots" in api and "chain_latex" in api
