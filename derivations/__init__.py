"""Exact, decided derivations of a worked exercise sheet, and the fast numeric kernels generated from them."""

from .sheet.catalog import exercises

__all__ = ["exercises", "roots", "Scene", "check", "check_working", "equivalent", "variants"]

_LAZY = {"roots": "kernels.roots", "Scene": "scene", "Hits": "scene", "check": "answers",
         "check_working": "answers", "equivalent": "answers", "variants": "sheet.variants"}


def __getattr__(name):
    """Heavy parts on first use, so that ``derivations verify`` never imports Numba: scene, answers."""
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'derivations' has no attribute {name!r}")
