"""Sphinx configuration of the course site: the docs pages, the handout, the notebooks (stored outputs), the API.

Build from the repository root (the notebooks live beside docs/, so the root is the source directory):
``python -m sphinx -W -b html -c docs . docs/_build/html``. The handout page is rendered from the package at
build time; the notebooks are shown with the outputs stored in them, never re-executed.
"""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from derivations import exercises  # noqa: E402
from derivations.present import handout  # noqa: E402

GENERATED = ROOT / "docs" / "_generated"
GENERATED.mkdir(exist_ok=True)
(GENERATED / "handout.md").write_text(handout.markdown(list(exercises().values())), encoding="utf-8")

project = "derivations"
author = "the derivations authors"
copyright = "the derivations authors"  # noqa: A001
root_doc = "docs/index"
include_patterns = ["docs/*.md", "docs/_generated/*.md", "notebooks/*.ipynb"]
exclude_patterns = ["docs/_build", "**/.ipynb_checkpoints"]

extensions = ["myst_nb", "sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.mathjax"]
myst_enable_extensions = ["dollarmath", "amsmath"]
nb_execution_mode = "off"
nb_render_markdown_format = "myst"
# The sheet itself (docs/assignment1.md) starts at a level-2 heading, as it was written.
suppress_warnings = ["myst.header"]

autodoc_member_order = "bysource"
autodoc_typehints = "none"

html_theme = "sphinx_book_theme"
html_title = "derivations: a worked sheet, exact, fast and teachable"
html_theme_options = {"show_toc_level": 2, "navigation_with_keys": False}
