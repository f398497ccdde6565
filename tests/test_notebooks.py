"""The teaching notebooks keep their rules: no logic in code cells, every code cell with stored output, no errors."""

import ast
import re
from pathlib import Path

import nbformat
import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))
EXPECTED = ["01_vectors.ipynb", "02_ray_sphere.ipynb", "03_precision_and_speed.ipynb", "04_check_your_answers.ipynb",
            "05_bounces_and_shadows.ipynb"]


def _code_cells(path):
    return [cell for cell in nbformat.read(path, as_version=4).cells if cell.cell_type == "code"]


def test_the_five_notebooks_exist():
    assert [p.name for p in NOTEBOOKS] == EXPECTED


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_code_cells_define_nothing(path):
    defined = [(n, type(node).__name__) for n, cell in enumerate(_code_cells(path))
               for node in ast.walk(ast.parse(cell.source))
               if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda))]
    assert defined == []


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_code_cell_has_stored_output_and_only_marked_cells_raise(path):
    cells = _code_cells(path)
    assert cells
    assert [n for n, cell in enumerate(cells) if not cell.outputs] == []
    raised = [n for n, cell in enumerate(cells) if any(out.output_type == "error" for out in cell.outputs)]
    assert raised == [n for n, cell in enumerate(cells) if "raises-exception" in cell.metadata.get("tags", ())]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_cells_ran_in_order_from_a_fresh_kernel(path):
    counts = [cell.execution_count for cell in _code_cells(path)]
    assert counts == list(range(1, len(counts) + 1))


# What SymPy's printer used to leave in the sheet's chains, and what MathJax mis-sizes.
NOISE = re.compile(r"\\left\\\||\\right\\\||\+ -|\+ −|1 \\sqrt|1√|\(-1\) 1|\(−1\)·?1|\(-1\\right\) 1|"
                   r"[a-z]_\{[a-z]{2,}\}|half\\_|D_\{2\}|D₂|nonzero at\s*$")


def _stored_text(cell):
    for out in cell.outputs:
        for key in ("text/plain", "text/markdown", "text/latex", "text/html"):
            yield out.get("data", {}).get(key, "")
        yield out.get("text", "")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_nbval_comment_in_any_cell_source(path):
    assert [n for n, cell in enumerate(_code_cells(path)) if "NBVAL" in cell.source.upper()] == []


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_printing_noise_in_any_stored_output(path):
    found = [(n, m.group(0)) for n, cell in enumerate(_code_cells(path)) for shown in _stored_text(cell)
             for m in NOISE.finditer(shown)]
    assert found == []


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_outputs_need_no_emoji_font_and_name_no_optional_peer(path):
    shown = "".join(text for cell in _code_cells(path) for text in _stored_text(cell))
    assert [ch for ch in shown if 0x1F000 <= ord(ch) <= 0x1FAFF or ch in "✅❌⚠"] == []
    assert "mitsuba" not in shown.lower()
