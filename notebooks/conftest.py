"""nbval runs the notebooks in a kernel of this environment that imports this checkout, as the tests do."""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def pytest_configure(config):
    """Put the checkout first on the kernel's path and find the sanitize file from any working directory."""
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))
    sanitize = config.option.nbval_sanitize_with
    if sanitize and not Path(sanitize).is_absolute() and not Path(sanitize).exists():
        config.option.nbval_sanitize_with = str(config.rootpath / sanitize)
