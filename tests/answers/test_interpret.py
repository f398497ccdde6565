"""What an answer was read as: the text and LaTeX read back to the same tree, and the MathML is well-formed."""

import xml.etree.ElementTree as ElementTree

from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.answers.interpret import interpret
from derivations.answers.latex import parse_latex
from derivations.answers.limits import Limits
from derivations.answers.parse import Vocabulary, parse

V = Vocabulary(frozenset({"x", "y", "d1"}), vectors=True)
WIDE = Limits(length=10**5, nodes=10**4, exponent=10**4, root=10**4, degree=10**6, terms=10**9, bits=10**9)
ALIASES = {"arcsin": "asin", "arccos": "acos", "arctan": "atan"}
ATOMS = st.sampled_from([("int", 0), ("int", 2), ("int", 12), ("dec", "1.5"), ("dec", "1e-3"), ("const", "pi"),
                         ("const", "e"), ("name", "x"), ("name", "y"), ("name", "d1")])
ONE = ["sqrt", "cbrt", "abs", "exp", "ln", "cos", "acos", "arcsin", "tan"]


def _scalar(children):
    binary = st.tuples(st.sampled_from(["add", "sub", "mul", "div", "pow"]), children, children)
    call = st.tuples(st.just("call"), st.sampled_from(ONE), children.map(lambda c: [c]))
    two = st.tuples(st.just("call"), st.sampled_from(["log", "root"]),
                    st.tuples(children, st.sampled_from([("int", 2), ("int", 3)])).map(list))
    return st.tuples(st.just("neg"), children) | binary | call | two


SCALARS = st.recursive(ATOMS, _scalar, max_leaves=8)
VECTORS = st.lists(SCALARS, min_size=2, max_size=3).map(lambda es: ("vec", es))
MATRICES = st.lists(st.lists(SCALARS, min_size=2, max_size=2, unique=False), min_size=1, max_size=2).map(
    lambda rows: ("mat", rows))
TREES = (SCALARS | VECTORS | MATRICES | VECTORS.map(lambda v: ("T", v))
         | st.tuples(st.just("eq"), SCALARS, SCALARS))


def _same(node, latex=False):
    """A tree up to spelling: arc names, and what LaTeX cannot tell apart (∛x is \\sqrt[3]{x}; a row's ᵀ)."""
    if not isinstance(node, tuple):
        return [_same(n, latex) for n in node] if isinstance(node, list) else node
    kind = node[0]
    if kind == "call":
        name, args = ALIASES.get(node[1], node[1]), [_same(a, latex) for a in node[2]]
        if latex and name == "cbrt":
            return ("call", "root", [args[0], ("int", 3)])
        return ("call", name, args)
    if kind == "T" and node[1][0] == "mat" and len(node[1][1]) == 1:
        return ("T", ("vec", [_same(e, latex) for e in node[1][1][0]]))
    return tuple(_same(part, latex) for part in node)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(TREES)
def test_the_text_reads_back_to_the_same_tree(tree):
    text = interpret(tree).text
    assert _same(parse(text, V, WIDE).tree) == _same(tree), text


@settings(max_examples=200, deadline=None, derandomize=True)
@given(TREES)
def test_the_latex_reads_back_to_the_same_tree(tree):
    latex = interpret(tree).latex
    assert _same(parse_latex(latex, V, WIDE).tree, latex=True) == _same(tree, latex=True), latex


@settings(max_examples=200, deadline=None, derandomize=True)
@given(TREES)
def test_the_mathml_is_one_well_formed_math_element(tree):
    element = ElementTree.fromstring(interpret(tree).mathml)
    assert element.tag == "{http://www.w3.org/1998/Math/MathML}math"
