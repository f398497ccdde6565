"""Test-wide settings: Hypothesis is derandomized and keeps no example database, so every run is the same."""

from hypothesis import settings

settings.register_profile("deterministic", derandomize=True, database=None, deadline=None)
settings.load_profile("deterministic")
