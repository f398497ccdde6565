"""nbval runs the notebooks in a kernel of this environment that imports this checkout, as the tests do.

The kernel's hash seed is pinned: which decider settles a step first can depend on SymPy's hash order, and
the verdict shown names it. Refresh outputs with the same seed (notebooks/README.md). The compile notice is off
in the kernel: a cold cache would add its stderr line to a cell's output, which the stored outputs never hold.
"""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def pytest_configure(config):
    """Put the checkout first on the kernel's path, pin its hash seed, silence the compile notice, find the
    sanitize file from any directory."""
    os.environ["PYTHONHASHSEED"] = "0"
    os.environ["DERIVATIONS_COMPILE_NOTICE"] = "off"
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))
    sanitize = config.option.nbval_sanitize_with
    if sanitize and not Path(sanitize).is_absolute() and not Path(sanitize).exists():
        config.option.nbval_sanitize_with = str(config.rootpath / sanitize)
