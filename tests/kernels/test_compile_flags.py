"""Numba's compile flags, hashed and compared as Numba does once compile_flags is installed: the same values, hash and
equality as its own property-by-property definitions, on any flags."""

import hypothesis.strategies as st
from hypothesis import given, settings
from numba.core import targetconfig
from numba.core.compiler import Flags

from derivations.kernels import compile_flags

compile_flags.install()  # as importing the kernels does, once per process

BOOLEANS = sorted(name for name, option in Flags.options.items() if option.type is bool)
ERROR_MODELS = "python", "numpy"


def _numba_values(flags):
    """Numba's own TargetConfig.values: each option read through its property."""
    return {name: getattr(flags, name) for name in flags.options}


@st.composite
def _flags(draw):
    """Flags with a drawn subset of the boolean options and the error model set (to a default or not)."""
    flags = Flags()
    for name in draw(st.lists(st.sampled_from(BOOLEANS), unique=True)):
        setattr(flags, name, draw(st.booleans()))
    if draw(st.booleans()):
        flags.error_model = draw(st.sampled_from(ERROR_MODELS))
    return flags


def test_install_replaces_the_definitions_once():
    compile_flags.install()
    kind = targetconfig.TargetConfig
    assert kind.values is compile_flags._values
    assert kind.__hash__ is compile_flags._hash and kind.__eq__ is compile_flags._equal


@settings(max_examples=200, deadline=None)
@given(_flags(), _flags())
def test_values_hash_and_equality_are_numbas(first, second):
    assert first.values() == _numba_values(first)
    assert list(first.values()) == list(first.options)  # in the options' order, as Numba's
    assert hash(first) == hash(tuple(sorted(first.options))) == hash(second)
    assert (first == second) == (_numba_values(first) == _numba_values(second))
    assert first == first.copy()


def test_a_default_set_equals_it_unset_and_a_change_does_not():
    unset, same, changed = Flags(), Flags(), Flags()
    same.nrt = Flags.options["nrt"].default
    changed.nrt = not Flags.options["nrt"].default
    assert unset == same and unset != changed
    assert unset != "nrt" and unset.__eq__("nrt") is NotImplemented
