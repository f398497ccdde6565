"""Exact, decided derivations of a worked exercise sheet, and the fast numeric kernels generated from them."""

from .catalog import exercises

__all__ = ["exercises", "roots", "Scene"]


def __getattr__(name):
    """roots and Scene on first use, so that ``derivations verify`` never imports Numba."""
    if name in ("roots", "Scene", "Hits"):
        from . import scene

        return getattr(scene, name)
    raise AttributeError(f"module 'derivations' has no attribute {name!r}")
