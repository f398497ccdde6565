"""Test-run settings: nbval validates the notebooks whenever it is installed, and notebook items are marked."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent
SANITIZE = ROOT / "tests" / "nbval_sanitize.cfg"


def pytest_configure(config):
    """Turn nbval on, in this environment's kernel, with the committed sanitize file (unless asked otherwise)."""
    option = config.option
    if config.pluginmanager.hasplugin("nbval") and not (option.nbval or option.nbval_lax):
        option.nbval = True
        option.nbval_current_env = True
        option.nbval_sanitize_with = option.nbval_sanitize_with or str(SANITIZE)


def pytest_collection_modifyitems(items):
    """Every notebook cell, and the tests of the notebooks' rules, carry the ``notebooks`` marker."""
    for item in items:
        if item.path.suffix == ".ipynb" or item.path.name == "test_notebooks.py":
            item.add_marker(pytest.mark.notebooks)

