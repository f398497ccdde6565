"""robust's printer: value types, one printer per target, and the two targets' programs computing the same bits."""

import math

import numpy as np
import pytest

from derivations.kernels.robust import eft_numpy
from derivations.kernels.robust import programs as rc
from derivations.kernels.robust.exact_discriminant import settled, settled_arrays
from derivations.kernels.robust.printer import NumbaPrinter, NumpyPrinter, Pair, Single, Term
from derivations.measure.regimes import generate

pytestmark = pytest.mark.numba


def test_a_value_is_a_single_or_a_pair_with_its_parts():
    assert Single("x").pair == ("x", "0.0") and Single("x").parts == ("x",)
    assert Pair("h", "l").pair == ("h", "l") and Pair("h", "l").high == "h"


def test_numpy_subtracts_a_negated_term_and_numba_adds_it():
    terms = [Term(("p",), True), Term(("x", "y"), True, -1.0), Term(("e",), False, 2.0)]
    assert NumpyPrinter("plain").sum_text(terms) == "p - x*y + (2.0*e)"
    assert NumbaPrinter("plain").sum_text(terms) == "p + (-1.0*x*y) + (2.0*e)"
    assert NumpyPrinter("plain").sum_text(terms[1::-1]) == "p - x*y"


def test_choices_and_conditions_follow_the_target():
    assert NumbaPrinter("plain").choice("t", "x", "y") == "(x if t else y)"
    assert NumpyPrinter("plain").choice("t", "x", "y") == "pick(t, x, y)"
    assert NumpyPrinter("plain").all_of("a", "b") == "np.logical_and(a, b)"


@pytest.mark.parametrize("call, message", [
    (lambda: rc.source("fast", "fast", ("t_near",), False, target="cuda"), "target: expected one of numba, numpy"),
    (lambda: rc.source("fast", "exact", ("t_near",), False), "mode: expected one of plain, fast, precise"),
])
def test_bad_printer_requests_name_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def _run(source, namespace, arguments):
    exec(source, namespace)
    with np.errstate(all="ignore"):  # a lane that misses takes √ of a negative number: NaN, as in the kernels
        return namespace["program"](*arguments)


@pytest.mark.parametrize("mode", sorted(rc.TOLERANCE.keys() | {"precise"}))
@pytest.mark.parametrize("need", [("hit",), ("t_near",), ("t_near", "t_far")])
def test_numba_and_numpy_programs_give_the_same_bits(mode, need):
    """The Numba target's program, run as Python on scalars, and the NumPy target's on arrays agree lane by lane
    (bit for bit, except plain's two roots: Numba divides once for both, w = 1/(a·q), a few roundings apart)."""
    shared = mode == "plain" and len(need) == 2
    rays = [generate(regime, 40, np.float64, seed=3) for regime in ("ordinary", "grazing", "secondary", "b_zero")]
    o, d, c, r = (np.concatenate(parts) for parts in zip(*rays))
    columns = [*o.T, *d.T, *c.T, r]
    arrays = _run(rc.source("program", mode, need, False, target="numpy"),
                  {"np": np, "math": np, "abs": np.abs, "pick": np.where, "settled": settled_arrays, **eft_numpy.NUMPY},
                  columns)
    scalar = rc.source("program", mode, need, False, target="numba")
    for i in range(len(r)):
        lane = _run(scalar, {"math": np, "settled": settled, **eft_numpy.NUMPY},
                    [x[i] for x in columns])  # NumPy scalars: IEEE
        for got, want in zip(lane, arrays):
            want = np.broadcast_to(want, r.shape)[i]
            same = got == want or (math.isnan(got) and math.isnan(want))
            assert same or (shared and abs(got - want) <= 2.0**-50 * abs(want)), (i, got, want)
