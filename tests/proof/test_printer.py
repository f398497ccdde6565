"""The printers write signs, products, brackets and names as the sheet does, for every step and result."""

import re

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from sympy.core.facts import InconsistentAssumptions

from derivations.proof.notation import Inner, Norm, sheet_product, sheet_quotient, sheet_sum, vector
from derivations.proof.printer import chain_latex, latex, split_sign, text
from derivations.sheet import catalog

x, y = vector("x"), vector("y")
sqrt2 = sp.sqrt(2)

# What SymPy's own printer leaves in a teacher's chain: a plus before a minus, a product with a leading 1 or a
# bracketed −1, MathJax's mis-sized \left\|, an underscore escaped in a math name, D2 meaning D².
NOISE_LATEX = re.compile(r"\+ -|\+ \\left\(-|1 \\sqrt|\(-1\\right\) 1|\(-1\) 1|\\left\\\||\\right\\\||"
                         r"[a-z]_\{[a-z]{2,}\}|half_|D_\{2\}|\\operatorname\{Norm|\\operatorname\{Inner")
NOISE_TEXT = re.compile(r"\+ [-−]|(?<![\d.])1√|\(−1\)·?1|\*|\\hat|Eq\(|D₂|\(\([^()]*\)\)")


def _every_expression():
    for d in catalog.exercises().values():
        for step in d.steps:
            yield f"{d.name}.{step.id}", step.chain, step.assumptions
        for name, result in d.results.items():
            yield f"{d.name}.result.{name}", (result.display,), ()


EXPRESSIONS = list(_every_expression())


@pytest.mark.parametrize(("where", "chain", "assumptions"), EXPRESSIONS, ids=[e[0] for e in EXPRESSIONS])
def test_no_noise_in_any_step_or_result(where, chain, assumptions):
    shown_latex = chain_latex(chain, "=", assumptions) if len(chain) > 1 else latex(chain[0])
    shown_text = " = ".join(text(e) for e in chain + tuple(assumptions))
    assert NOISE_LATEX.findall(shown_latex) == []
    assert NOISE_TEXT.findall(shown_text) == []


def test_a_chain_never_claims_a_tautology():
    repeated = [w for w, chain, _ in EXPRESSIONS if len(chain) > 1
                and any(text(a) == text(b) for a, b in zip(chain, chain[1:]))]
    assert repeated == []


def test_signs_and_products_as_the_sheet_writes_them():
    assert text(sheet_sum(sheet_product(1, sqrt2), sheet_product(-sqrt2, 1), sheet_product(sqrt2 - 1, 0))) == \
        "1·√2 − √2·1 + (√2 − 1)·0"
    row = sheet_sum(sheet_product(-1, 1), sheet_product(-3, -sqrt2))
    assert latex(row) == r"- 1 \cdot 1 - 3 \cdot \left(- \sqrt{2}\right)"
    assert text(sheet_sum(sheet_product(-1, 1), sheet_product(-3, -sqrt2))) == "−1·1 − 3·(−√2)"
    assert latex(sheet_sum(2, 1, 0)) == "2 + 1 + 0"
    assert text(sqrt2 - 1) == "√2 − 1"
    assert text(sheet_quotient(sheet_sum(1, sqrt2), 3)) == "(1 + √2)/3"
    assert latex(sheet_quotient(sheet_sum(1, sqrt2), 3)) == r"\frac{1 + \sqrt{2}}{3}"


def test_vectors_norms_and_names():
    assert latex(Norm(sheet_sum(x, -y)) ** 2) == r"\lVert \mathbf{x} - \mathbf{y} \rVert^{2}"
    assert text(Inner(x, y) / (Norm(x) * Norm(y))) == "⟨x, y⟩/(‖x‖‖y‖)"
    assert text(sp.ImmutableMatrix([1, 2, 3])) == "[1, 2, 3]ᵀ"
    assert text(vector(r"\hat{z}")) == "ẑ"
    assert latex(sp.Symbol("half_b")) == r"\mathrm{half\_b}"
    assert latex(sp.Symbol("t_near")) == r"t_{\mathrm{near}}"
    assert (latex(sp.Symbol("D^2")), text(sp.Symbol("D^2"))) == ("D^{2}", "D²")
    assert (latex(sp.Symbol("B'")), text(sp.Symbol("B'"))) == ("B'", "B′")
    assert text(sp.Symbol("c1")) == "c₁"


def test_a_long_chain_is_aligned_one_link_per_line():
    long = [sheet_sum(*(sp.Symbol(f"x{i}") ** 2 for i in range(1, 8))) for _ in range(3)]
    shown = chain_latex(long)
    assert shown.startswith(r"\begin{aligned}") and shown.count(r"\\") == 2 and shown.count("&= ") == 2
    assert r"\begin{aligned}" not in chain_latex([sp.Symbol("a"), sp.Symbol("b")])


ATOMS = st.sampled_from([sp.Integer(0), sp.Integer(1), sp.Integer(-1), sp.Integer(2), sp.Integer(-3), sqrt2,
                         -sqrt2, sp.Symbol("a"), sp.Symbol("t"), Inner(x, y), Norm(x) ** 2, sqrt2 - 1])


def _trees():
    return st.recursive(ATOMS, lambda inner: st.one_of(
        st.lists(inner, min_size=2, max_size=4).map(lambda args: sheet_sum(*args)),
        st.lists(inner, min_size=2, max_size=3).map(lambda args: sheet_product(*args)),
    ), max_leaves=8)


@given(_trees())
def test_no_noise_in_any_written_sum_or_product(expr):
    assert NOISE_LATEX.findall(latex(expr)) == []
    assert NOISE_TEXT.findall(text(expr)) == []


@given(_trees())
def test_split_sign_keeps_the_value(expr):
    negative, magnitude = split_sign(expr)
    assert sp.simplify((-magnitude if negative else magnitude).doit() - expr.doit()) == 0


class _Stubborn(sp.Mul):
    """A product SymPy cannot rebuild: its evaluating constructor meets inconsistent cached facts."""

    def __new__(cls, *args, evaluate=True):
        if evaluate:
            raise InconsistentAssumptions({"zero": False}, "even", True)
        return sp.Mul.__new__(cls, *args, evaluate=False)


def test_a_product_sympy_cannot_rebuild_prints_as_written():
    """SymPy's cache can hold inconsistent facts about an unevaluated product of zeros (seen once in a full run):
    rebuilding it then raises, and the printer writes it in its own order instead of failing."""
    expr = _Stubborn(sp.Integer(0), sp.Symbol("a"), evaluate=False)
    assert text(expr) == "0a" and latex(expr) == "0 a"
