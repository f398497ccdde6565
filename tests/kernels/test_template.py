"""The template modules bind in one scope, so a constant two of them define differently is refused, not silently
taken from the later module."""

import types

import pytest

from derivations.kernels import generate
from derivations.kernels.template import loop_modules, shared_scope


def _module(name, **values):
    module = types.ModuleType(name)
    vars(module).update(values)
    return module


def test_a_constant_two_modules_define_differently_is_refused():
    with pytest.raises(ValueError, match="'LANES'.*2048.*8"):
        shared_scope((_module("rows", LANES=2048), _module("cells", LANES=8)))


def test_the_same_value_or_object_in_two_modules_is_one_name():
    helper = object()
    scope = shared_scope((_module("a", W=None, STEP=4, f=helper), _module("b", W=None, STEP=4, f=helper)))
    assert scope["STEP"] == 4 and scope["f"] is helper


def test_the_kernels_template_modules_share_no_name_with_two_values():
    scope = shared_scope(loop_modules(generate.ROW_LOOPS))
    assert "loop" in scope and "loop_parallel" in scope
