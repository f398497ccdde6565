"""Exact, decided derivations of a worked exercise sheet, and the fast numeric kernels generated from them."""

from .catalog import exercises

__all__ = ["exercises"]
