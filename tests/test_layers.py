"""The package's layers: each module imports only from its own subpackage's layer or from lower ones."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "derivations"
# Lowest first. The top-level modules (__init__, __main__, cli) sit above every subpackage.
LAYERS = ["proof", "sheet", "answers", "kernels", "scene", "measure", "present", "serve"]
TOP = len(LAYERS)
MODULES = sorted(PACKAGE.rglob("*.py"))


def _layer(parts):
    """The layer of a module given as its dotted parts below ``derivations``."""
    return LAYERS.index(parts[0]) if parts and parts[0] in LAYERS else TOP


def _imported(path):
    """(line, dotted parts below ``derivations``) of every package module that ``path`` imports, lazily or not."""
    here = list(path.relative_to(PACKAGE).with_suffix("").parts)
    package = here[:-1]  # __init__ is its package's module: its relative imports start at the package itself
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[: len(package) - node.level + 1]
            target = base + (node.module.split(".") if node.module else [])
            for alias in node.names if not node.module else [None]:
                yield node.lineno, target + ([alias.name] if alias else [])
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names = [node.module] if isinstance(node, ast.ImportFrom) else [a.name for a in node.names]
            for name in filter(None, names):
                if name.split(".")[0] == "derivations":
                    yield node.lineno, name.split(".")[1:]


def test_every_subpackage_is_a_known_layer():
    subpackages = {p.relative_to(PACKAGE).parts[0] for p in MODULES if p.parent != PACKAGE}
    assert subpackages <= set(LAYERS), subpackages - set(LAYERS)


def test_the_top_level_holds_at_most_seven_modules():
    assert len([p for p in MODULES if p.parent == PACKAGE]) <= 7


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_go_down_the_layers(path):
    own = _layer(list(path.relative_to(PACKAGE).parts))
    upward = [f"line {line}: derivations.{'.'.join(target)}" for line, target in _imported(path)
              if _layer(target) > own]
    assert upward == [], f"{path.relative_to(PACKAGE)} imports from a higher layer"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_is_over_450_lines(path):
    assert len(path.read_text(encoding="utf-8").splitlines()) <= 450
