"""A working's lines read into trees: relations, 'or' and ± unfolded, vector algebra, positions as typed."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations.answers.errors import ParseError
from derivations.answers.interpret import interpret, unparse
from derivations.answers.lexicon import lexicon
from derivations.answers.limits import DEFAULT
from derivations.answers.parse import Vocabulary, parse
from derivations.answers.reading import read

EX2 = lexicon("exercise2").vocabulary


def reading(line, first=False):
    return read(line, EX2, DEFAULT, first=first)


@pytest.mark.parametrize("line, relation", [
    ("= t", "="), ("⇔ t = 1", "⇔"), ("<=> t = 1", "⇔"), (r"\iff t = 1", "⇔"), (r"&\Leftrightarrow t = 1 \\", "⇔"),
    ("⇒ t = 1", "⇒"), ("=> t = 1", "⇒"), (r"\implies t = 1", "⇒"), ("$\\Rightarrow t = 1$", "⇒"),
    ("assume ‖d‖ = 1", "assume"), ("Assume: norm(d) = 1", "assume"),
])
def test_the_relation_at_the_start_of_a_line(line, relation):
    assert reading(line).relation == relation


def test_plus_minus_is_the_pair_of_equations_and_or_their_union():
    pair = reading("⇔ t = a ± √(r² − D²)")
    assert len(pair.trees) == 2 and pair.kind == "eqs"
    assert pair.trees == reading("⇔ t = a + √(r² − D²) or t = a − √(r² − D²)").trees
    assert pair.trees == reading(r"\iff t = a \pm \sqrt{r^2 - D^2}").trees
    assert pair.trees == reading("<=> t = a +- sqrt(r^2-D^2)").trees
    assert reading("⇔ t = a ∓ 1").trees == reading("⇔ t = a - 1 or t = a + 1").trees
    assert pair.interpreted.text == "⇔ t = a + √(r² − D²) or t = a − √(r² − D²)"


@pytest.mark.parametrize("text, same", [
    ("⟨d, c⟩", "dot(d, c)"), ("‖t d − c‖²", "norm(t*d - c)^2"), ("d × c", "cross(d, c)"),
    (r"\langle d, c \rangle", "dot(d, c)"), (r"\|t d - c\|^2", "norm(t*d - c)^2"), (r"\lVert c \rVert", "norm(c)"),
    (r"d \times c", "cross(d, c)"), ("2‖d‖", "2*norm(d)"), ("‖d‖‖c‖", "norm(d)*norm(c)"),
])
def test_vector_algebra_in_every_syntax_reads_as_one_tree(text, same):
    assert reading(text, first=True).trees == reading(same, first=True).trees


def test_a_parse_error_points_into_the_line_as_typed():
    with pytest.raises(ParseError, match="'#' at position 6"):
        reading("⇔ t = # 1")
    with pytest.raises(ParseError, match="not closed by ‖"):
        reading("= ‖d")


def test_outside_a_working_the_answer_language_is_unchanged():
    plain = Vocabulary(frozenset({"x"}))
    with pytest.raises(ParseError, match="unknown function 'norm'"):
        parse("norm(x)", plain)
    assert parse("2×x", plain).tree == parse("2*x", plain).tree


ATOMS = st.sampled_from(["d", "c", "o", "t", "r", "a", "D", "2", "sqrt(2)"])


@given(st.recursive(ATOMS, lambda inner: st.one_of(
    st.tuples(inner, st.sampled_from(["+", "-", "*"]), inner).map(lambda p: f"({p[0]} {p[1]} {p[2]})"),
    st.tuples(inner, inner).map(lambda p: f"dot({p[0]}, {p[1]})"),
    st.tuples(inner, inner).map(lambda p: f"cross({p[0]}, {p[1]})"),
    inner.map(lambda p: f"norm({p})")), max_leaves=6))
def test_the_printed_forms_read_back_as_the_same_tree(text):
    tree = parse(text, EX2).tree
    assert parse(unparse(tree, most=10_000), EX2).tree == tree
    assert parse(interpret(tree).text, EX2).tree == tree
