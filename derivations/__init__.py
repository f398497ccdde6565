"""Exact, decided derivations of a worked exercise sheet, and the fast numeric kernels generated from them."""

from .catalog import exercises

__all__ = ["exercises", "roots", "Scene", "check", "equivalent"]

_LAZY = {"roots": "scene", "Scene": "scene", "Hits": "scene", "check": "answers", "equivalent": "answers"}


def __getattr__(name):
    """Heavy parts load on first use (``derivations verify`` never imports Numba): scene and answers."""
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
