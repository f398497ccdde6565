"""The template modules bind in one scope, so a constant two of them define differently is refused, not silently
taken from the later module."""

import types

import pytest

from derivations.kernels import generate
from derivations.kernels.template import bind, loop_modules, shared_scope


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


VARIANTS = '''
from derivations.kernels.template import template

ONE = None  # bound per variant
twice_plus_one = twice_plus_two = None


@template(variants={"twice_plus_one": {"ONE": True}, "twice_plus_two": {"ONE": False}})
def twice_plus(x):
    if ONE:
        return 2 * x + 1
    return "two"  # an int and a str do not unify: this compiles only where the branch on ONE is pruned first


@template()
def both(x):
    return twice_plus_one(x), twice_plus_two(x)
'''


def test_a_template_with_variants_is_bound_once_per_name_its_branches_pruned(tmp_path):
    module = types.ModuleType("variants_probe")
    exec(compile(VARIANTS, "variants_probe.py", "exec"), vars(module))
    generated = tmp_path / "generated.py"
    generated.write_text("# the generated module's file: Numba caches the bound templates beside it\n")
    namespace = {"__file__": str(generated), "__name__": "generated"}
    bind(namespace, (module,))
    assert "twice_plus" not in namespace
    assert namespace["twice_plus_one"](3) == 7 and namespace["twice_plus_two"](3) == "two"
    assert namespace["both"](5) == (11, "two")
    assert namespace["twice_plus_one"].py_func.__qualname__ == "twice_plus_one"  # its own cache files
