"""Exact, decided derivations of a worked exercise sheet, and the fast numeric kernels generated from them."""

from .catalog import exercises

__all__ = ["exercises", "check", "equivalent"]


def __getattr__(name):
    """Heavy parts load on first use: ``check`` and ``equivalent`` come from derivations.answers."""
    if name in ("check", "equivalent"):
        from . import answers

        return getattr(answers, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
