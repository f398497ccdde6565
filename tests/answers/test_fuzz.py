"""Fuzzing: random strings and random expression trees never raise out of check, and every SymPy step is guarded."""

from unittest import mock

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from derivations.answers import Verdict, check, equivalent, guard
from derivations.answers.limits import DEFAULT

ALPHABET = "0123456789 .+-*/^()[],;=tdcr123xyzeπ√∛sqrtcoinaplgbm\\{}&_−×·÷²³⁻¹ᵀ⟨⟩"
QUANTITIES = ["exercise1.cos_angle", "exercise1.u", "exercise2.t_near", "exercise2.quadratic"]

CONSTANTS = ["pi", "e", "2", "3", "0", "1.5", "sqrt(2)", "-1", "1/3"]
SYMBOLS = {"exercise1": [], "exercise2": ["t", "r", "d1", "d2", "c1", "c3", "o2"]}
UNARY = ["sqrt", "cbrt", "abs", "exp", "log", "sin", "cos", "acos", "atan", "-"]
BINARY = ["+", "-", "*", "/", "^", " ", "−", "×", "·", "÷"]


def _combine(children):
    unary = st.tuples(st.sampled_from(UNARY), children).map(lambda p: f"{p[0]}({p[1]})")
    binary = st.tuples(children, st.sampled_from(BINARY), children).map(lambda p: f"({p[0]}){p[1]}({p[2]})")
    vector = st.lists(children, min_size=1, max_size=3).map(lambda xs: "[" + ", ".join(xs) + "]")
    tuple_ = st.lists(children, min_size=2, max_size=3).map(lambda xs: "(" + ", ".join(xs) + ")")
    angled = st.lists(children, min_size=2, max_size=3).map(lambda xs: "⟨" + ", ".join(xs) + "⟩")
    column = st.lists(children, min_size=1, max_size=3).map(lambda xs: "[" + "; ".join(xs) + "]")
    root = children.map(lambda c: f"√{c}")
    power = st.tuples(children, st.sampled_from(["²", "³", "⁻¹", "ᵀ"])).map(lambda p: f"({p[0]}){p[1]}")
    return unary | binary | vector | tuple_ | angled | column | root | power


def trees(exercise):
    """Random answers built from the grammar, with the symbols of the exercise."""
    return st.recursive(st.sampled_from(CONSTANTS + SYMBOLS[exercise]), _combine, max_leaves=12)


TREES = trees("exercise2")
FUZZ = settings(max_examples=60, suppress_health_check=[HealthCheck.too_slow])


def _checked(quantity, answer):
    bounds, real = [], guard.bounded

    def recorded(results, seconds):
        bounds.append(seconds)
        return real(results, seconds)

    with mock.patch.object(guard, "bounded", recorded):
        verdict = check(quantity, answer)
    method = verdict.method
    refused_unbuilt = method == "syntax" or method.startswith("limit:") and "seconds" not in method
    assert bounds == ([] if refused_unbuilt else [DEFAULT.seconds]), (answer, method, bounds)  # SymPy work: guarded
    assert isinstance(verdict, Verdict)
    assert verdict.verdict in ("correct", "incorrect", "invalid")
    assert not verdict.method.startswith("internal error"), (answer, verdict.method)
    return verdict


@FUZZ
@given(st.sampled_from(QUANTITIES), st.text(ALPHABET, max_size=40))
def test_random_strings_never_raise(quantity, answer):
    _checked(quantity, answer)


@FUZZ
@given(st.sampled_from(QUANTITIES), st.text(max_size=30))
def test_random_unicode_never_raises(quantity, answer):
    _checked(quantity, answer)


@FUZZ
@given(st.sampled_from(QUANTITIES).flatmap(lambda q: st.tuples(st.just(q), trees(q.partition(".")[0]))))
def test_random_expression_trees_never_raise(case):
    verdict = _checked(*case)
    if verdict.correct:  # a random tree is only accepted when the deciders proved it
        assert verdict.exact


@settings(max_examples=30)
@given(TREES, TREES)
def test_random_pairs_in_equivalent_never_raise(student, teacher):
    try:
        verdict = equivalent(student, teacher)
    except ValueError:  # the teacher's text may itself be meaningless (e.g. a vector inside sqrt): the teacher's error
        return
    assert verdict.verdict in ("correct", "incorrect", "invalid")
    assert not verdict.method.startswith("internal error"), (student, teacher, verdict.method)
