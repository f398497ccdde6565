"""Every printed expression, read back by the package's own answer parser, is the expression printed (decided)."""

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations import exercises
from derivations.proof.notation import Norm, Reason, latex, sheet_product, sheet_quotient, sheet_sum, text, vector
from derivations.sheet.variants import variants
from tests.proof.roundtrip import misread

a, b = sp.symbols("a b", positive=True)
leaves = st.one_of(
    st.integers(-4, 4).map(sp.Integer),
    st.sampled_from([sp.sqrt(2), sp.sqrt(3), -sp.sqrt(5), sp.Rational(2, 3), sp.Rational(-1, 2), a, b,
                     Norm(vector("v"))]),
)


def _nonzero(expr):
    return expr.doit().is_zero is False


def _combine(children):
    pair = st.tuples(children, children)
    nonzero = children.filter(_nonzero)
    real_root = children.filter(lambda e: e.doit().is_nonnegative is True)  # the sheet's numbers are real
    return st.one_of(
        pair.map(lambda p: sheet_sum(*p)),
        pair.map(lambda p: sheet_sum(p[0], sheet_product(-1, p[1]))),
        pair.map(lambda p: sheet_product(*p)),
        pair.map(lambda p: p[0].doit() * p[1].doit()),  # as SymPy builds it
        st.tuples(children, nonzero).map(lambda p: sheet_quotient(*p)),
        st.tuples(children, nonzero).map(lambda p: p[0].doit() / p[1].doit()),
        st.tuples(nonzero, st.sampled_from([2, 3, -1, -2, 5])).map(lambda p: sp.Pow(*p, evaluate=False)),
        real_root.map(lambda e: sp.Pow(e, sp.S.Half, evaluate=False)),
        real_root.map(lambda e: sp.sqrt(e.doit())),
    )


expressions = st.recursive(leaves, _combine, max_leaves=8)
vectors = st.one_of(
    st.lists(expressions, min_size=3, max_size=3).map(sp.ImmutableMatrix),
    st.tuples(expressions.filter(_nonzero), st.lists(expressions, min_size=3, max_size=3)).map(
        lambda p: sp.MatMul(sp.Pow(p[0], -1, evaluate=False), sp.ImmutableMatrix(p[1]), evaluate=False)),
)


@settings(max_examples=500)  # cheap, and rarer trees (a power of a product) need the examples
@given(expressions)
def test_a_printed_expression_reads_back_as_itself(expr):
    assert misread(expr) == []


@settings(max_examples=300)
@given(vectors)
def test_a_printed_vector_reads_back_as_itself(expr):
    assert misread(expr) == []


@pytest.mark.parametrize("expr, shown", [
    (sp.Pow(sheet_product(2, sp.sqrt(3)), 2, evaluate=False), "(2√3)²"),
    (sp.Pow(sp.Integer(-2), 2, evaluate=False), "(−2)²"),
    (sp.Pow(sp.Rational(2, 3), 2, evaluate=False), "(2/3)²"),
    (sp.Pow(sp.sqrt(3), 2, evaluate=False), "(√3)²"),
    (sheet_product(a, sp.Rational(2, 3), b), "a·(2/3)b"),
])
def test_a_power_or_product_of_a_compound_is_bracketed(expr, shown):
    assert text(expr) == shown


@pytest.mark.parametrize("expr, shown, tex", [
    (sheet_product(sp.Rational(1, 9), sp.Rational(1, 9)), "1/9·1/9", r"\frac{1}{9} \cdot \frac{1}{9}"),
    (sheet_product(sp.sqrt(2), sp.sqrt(2)), "√2·√2", r"\sqrt{2} \cdot \sqrt{2}"),
    (sp.factor_terms((1 + sp.sqrt(2)) / 3), "(1 + √2)/3", r"\frac{1 + \sqrt{2}}{3}"),
])
def test_the_sheet_s_products_keep_their_written_form(expr, shown, tex):
    assert (text(expr), latex(expr)) == (shown, tex)


def _printed(derivations):
    """(where, expression) for every step's chain, assumption and reason formula, and every result."""
    for d in derivations:
        for step in d.steps:
            for i, e in enumerate(step.chain):
                yield f"{d.name}.{step.id}[{i}]", e
            for e in step.assumptions:
                yield f"{d.name}.{step.id} assumption", e.lhs
                yield f"{d.name}.{step.id} assumption", e.rhs
            for e in getattr(step.reason, "formulas", ()):
                yield f"{d.name}.{step.id} reason", e
        for name, result in d.results.items():
            yield f"{d.name}.{name} value", result.value
            yield f"{d.name}.{name} display", result.display


def _misread(derivations):
    return [(where, wrong) for where, e in _printed(derivations) for wrong in misread(e)]


def test_the_sheet_reads_back_as_printed():
    assert _misread(exercises().values()) == []


def _variant_derivations(count):
    return [d for v in variants(count, seed=2026) for d in v.exercises().values()]


def test_variants_read_back_as_printed():
    assert _misread(_variant_derivations(8)) == []


@pytest.mark.slow
def test_forty_variants_read_back_as_printed():
    assert _misread(_variant_derivations(40)) == []


def test_a_reason_with_the_variant_s_numbers_is_printed_by_the_printer():
    sheet = {(d.name, s.id): s.reason for d in exercises().values() for s in d.steps}
    for d in _variant_derivations(8):
        for step in d.steps:
            if sheet.get((d.name, step.id), step.reason) != step.reason:
                assert isinstance(step.reason, Reason) and step.reason.formulas, (d.name, step.id)
            for formula in getattr(step.reason, "formulas", ()):
                assert text(formula) in step.reason


def test_the_squares_of_z_are_bracketed_in_variant_2026_0():
    exercise1 = variants(1, seed=2026)[0].exercises()["exercise1"]
    reason = next(s.reason for s in exercise1.steps if s.id == "inner_zz")
    assert reason.startswith("(2 − √3)² + (2√3)² + 2²")
