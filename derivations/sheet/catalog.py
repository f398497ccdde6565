"""The exercises by name, and their results by dotted name such as ``exercise1.cos_angle``."""

from importlib import import_module

NAMES = ("exercise1", "exercise2", "formulations")


def exercises(names=NAMES):
    """The derivations by name, in the sheet's order; each is built and decided once per process."""
    return {name: derivation(name) for name in names}


def derivation(name):
    """One derivation by name, e.g. ``derivation("exercise2")``."""
    if name not in NAMES:
        raise ValueError(f"exercise: expected one of {', '.join(NAMES)}, got {name!r}")
    return import_module(f"{__package__}.{name}").derivation()


def quantities():
    """Every result's dotted name, e.g. ``exercise1.cos_angle``."""
    return [f"{name}.{result}" for name, d in exercises().items() for result in d.results]


def result(quantity):
    """The named Result for a dotted name ``exercise.result``."""
    exercise, _, name = str(quantity).partition(".")
    if not name:
        raise ValueError(f"quantity: expected 'exercise.result' such as 'exercise1.cos_angle', got {quantity!r}")
    found = derivation(exercise).results.get(name)
    if found is None:
        raise ValueError(
            f"quantity: {exercise} has no result {name!r}; it has {', '.join(derivation(exercise).results)}"
        )
    return found
