"""The answer language: plain text and LaTeX read into trees, with clear errors and the implicit products reported."""

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.answers.interpret import unparse
from derivations.answers.latex import parse_latex, to_plain
from derivations.answers.limits import LimitError
from derivations.answers.parse import ParseError, Vocabulary, parse

EX2 = Vocabulary(frozenset({"t", "r", "d1", "d2", "d3", "c1", "c2", "c3"}))
X = Vocabulary(frozenset({"x", "y"}))


def tree(text, vocabulary=X):
    return parse(text, vocabulary).tree


@pytest.mark.parametrize("a, b", [
    ("x^2", "x**2"),
    ("2^-1", "2^(-1)"),
    ("2^3^2", "2^(3^2)"),
    ("-x^2", "-(x^2)"),
    ("1/2*x", "(1/2)*x"),
    ("√2", "sqrt(2)"),
    ("2·x − 1", "2*x - 1"),
    ("x²", "x^2"),
    ("π", "pi"),
    ("+x", "x"),
])
def test_spellings_of_the_same_tree(a, b):
    assert tree(a) == tree(b)


@pytest.mark.parametrize("text, note", [
    ("2sqrt(2)", "'2 sqrt' read as '2*sqrt'"),
    ("2 x", "'2 x' read as '2*x'"),
    ("x(y+1)", "'x (' read as 'x*('"),
    ("(x)(y)", "') (' read as ')*('"),
])
def test_implicit_multiplication_is_accepted_and_reported(text, note):
    parsed = parse(text, X)
    assert note in parsed.notes
    assert parsed.tree[0] == "mul"


def test_run_together_names_split_into_known_symbols():
    parsed = parse("rt + d1c1", EX2)
    assert parsed.tree == ("add", ("mul", ("name", "r"), ("name", "t")),
                           ("mul", ("name", "d1"), ("name", "c1")))
    assert "'rt' read as 'r*t'" in parsed.notes


def test_vectors_matrices_transpose_and_equations():
    assert tree("[1, x, 2]") == ("vec", [("int", 1), ("name", "x"), ("int", 2)])
    assert tree("[[1, 2], [3, 4]]")[0] == "mat"
    assert tree("[1, 2]^T")[0] == "T"
    assert tree("x^2 = 1")[0] == "eq"


def test_decimals_and_scientific_notation_are_decimals():
    assert tree("1.5") == ("dec", "1.5")
    assert tree(".5") == ("dec", ".5")
    assert tree("1e-3") == ("dec", "1e-3")
    assert tree("2e") == ("mul", ("int", 2), ("const", "e"))


@pytest.mark.parametrize("text, message", [
    ("", "empty"),
    ("   ", "empty"),
    ("foo(1)", "unknown function 'foo'"),
    ("z", "unknown name 'z' at position 0; allowed names: x, y, pi, e"),
    ("sqrt cos(x)", "sqrt at position 0 needs parentheses"),
    ("root(2)", "root takes 2 argument(s), got 1"),
    ("log(1, 2, 3)", "log takes 1 or 2 argument(s), got 3"),
    ("(x", "unclosed '('"),
    ("x)", "unbalanced ')'"),
    ("[x)", "unbalanced ')'"),
    ("x = 1 = 2", "only one '='"),
    ("x +", "ends too early"),
    ("[[1, 2], [3]]", "rows of the matrix"),
    ("[[1, 2], 3]", "mixes rows and entries"),
    ("x # 1", "unexpected character '#' at position 2"),
    ("x_1", "unexpected character '_'"),
    ("2 * * 3", "unexpected '*' at position 4"),
])
def test_errors_say_what_and_where(text, message):
    with pytest.raises(ParseError, match=re.escape(message)):
        parse(text, X)


def test_limits_are_named():
    with pytest.raises(LimitError) as error:
        parse("x" * 5000, X)
    assert error.value.limit == "length"


def test_an_open_vocabulary_takes_any_name_as_a_symbol_but_never_a_function():
    parsed = parse("theta + alpha1", Vocabulary(open=True))
    assert parsed.names == {"theta", "alpha1"}
    assert parse("sqrt(theta)", Vocabulary(open=True)).tree[0] == "call"


@pytest.mark.parametrize("latex, plain", [
    (r"\frac{1+\sqrt{2}}{3}", "((1+ sqrt(2))/(3))"),
    (r"\frac12", "((1)/(2))"),
    (r"\sqrt[3]{8}", " root(8, 3)"),
    (r"2 \cdot x", "2 * x"),
    (r"\left(x\right)^{2}", "(x)^(2)"),
    (r"x^T", "x^T"),
    (r"d_1 c_{2}", "d1 c2"),
    (r"\mathrm{e}^{x}", " e ^(x)"),
    (r"\cos x", " cos(x)"),
    (r"\cos(x)", " cos(x)"),
    (r"$\pi$", " pi "),
    (r"\begin{bmatrix} 1 \\ 2 \end{bmatrix}", "[1, 2]"),
    (r"\begin{pmatrix} 1 & 2 \\ 3 & 4 \end{pmatrix}", "[[1, 2], [3, 4]]"),
    (r"\begin{bmatrix} 1 & 2 & 3 \end{bmatrix}", "[[1, 2, 3]]"),
])
def test_latex_is_rewritten_to_the_plain_language(latex, plain):
    assert to_plain(latex) == plain


@pytest.mark.parametrize("latex, message", [
    (r"\input{x}", r"unsupported LaTeX command \input"),
    (r"\begin{verbatim}x\end{verbatim}", "unsupported LaTeX environment 'verbatim'"),
    (r"x & y", "outside a matrix"),
    (r"\begin{bmatrix} 1 & 2 \\ 3 \end{bmatrix}", "different lengths"),
    (r"d_{1+1}", "subscript must be letters or digits"),
    (r"\frac{1}", "ends too early"),
])
def test_latex_errors_name_the_problem(latex, message):
    with pytest.raises(ParseError, match=re.escape(message)):
        parse_latex(latex, X)


def test_latex_and_plain_give_the_same_tree():
    assert parse_latex(r"\frac{1+\sqrt{2}}{3}", X).tree == parse("(1+sqrt(2))/3", X).tree


ATOMS = st.sampled_from([("int", 2), ("int", 0), ("dec", "1.5"), ("const", "pi"), ("const", "e"), ("name", "x"),
                         ("name", "y")])


def _node(children):
    binary = st.tuples(st.sampled_from(["add", "sub", "mul", "div", "pow"]), children, children)
    return (st.tuples(st.just("neg"), children)
            | binary
            | st.tuples(st.just("call"), st.sampled_from(["sqrt", "cos", "acos"]), children.map(lambda c: [c]))
            | st.tuples(st.just("vec"), st.lists(children.filter(lambda c: c[0] != "vec"), min_size=1, max_size=3)))


@settings(max_examples=200)
@given(st.recursive(ATOMS, _node, max_leaves=10))
def test_unparse_then_parse_gives_the_same_tree(node):
    assert parse(unparse(node, most=10**6), X).tree == node
