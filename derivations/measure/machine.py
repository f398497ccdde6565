"""A description of the machine and software a benchmark ran on, for the published results."""

import os
import platform
from datetime import datetime, timezone
from importlib import metadata


def _cpu_model():
    """The CPU model name from /proc/cpuinfo, or platform's guess elsewhere."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(package):
    """The installed version of a distribution, or None."""
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


def describe():
    """CPU, core count, OS, Python and library versions, and the UTC time, as a JSON-ready dict."""
    return {"cpu": _cpu_model(), "cores": os.cpu_count(), "os": platform.platform(),
            "python": platform.python_version(),
            "packages": {name: _version(name) for name in ("numpy", "numba", "sympy", "mitsuba")},
            "date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}
