"""nbval runs the notebooks in a kernel of this environment that imports this checkout, as the tests do.

The kernel's hash seed is pinned: which decider settles a step first can depend on SymPy's hash order, and
the verdict shown names it. Refresh outputs with the same seed (notebooks/README.md).
"""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def pytest_configure(config):
    """Put the checkout first on the kernel's path, pin its hash seed, find the sanitize file from any directory."""
    os.environ["PYTHONHASHSEED"] = "0"
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))
    sanitize = config.option.nbval_sanitize_with
    if sanitize and not Path(sanitize).is_absolute() and not Path(sanitize).exists():
        config.option.nbval_sanitize_with = str(config.rootpath / sanitize)
