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


def _vector_width():
    """The widest SIMD registers LLVM compiles for on this CPU, as LLVM names the CPU: "znver1, AVX2"."""
    from llvmlite import binding

    features = binding.get_host_cpu_features()
    widest = next((name for flag, name in (("avx512f", "AVX-512"), ("avx2", "AVX2"), ("avx", "AVX"), ("sse2", "SSE2"))
                   if features.get(flag)), "no x86 SIMD")
    return f"{binding.get_host_cpu_name()}, {widest}"


def describe():
    """CPU (and the SIMD width the kernels get), core count, OS, Python and library versions, and the UTC time, as
    a JSON-ready dict."""
    return {"cpu": _cpu_model(), "simd": _vector_width(), "cores": os.cpu_count(), "os": platform.platform(),
            "python": platform.python_version(),
            "packages": {name: _version(name) for name in ("numpy", "numba", "sympy", "mitsuba")},
            "date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}
