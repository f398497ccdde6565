"""Plain and Markdown tables."""

from derivations.measure.tables import markdown, plain


def test_plain_aligns_left_then_right():
    assert plain([("a", "bb", "c"), ("long", "1", "22")], left=2).splitlines() == ["a     bb   c", "long  1   22"]


def test_markdown_has_header_rule_and_rows():
    assert markdown([("x", "y"), ("1", "2")]).splitlines() == ["| x | y |", "| --- | --- |", "| 1 | 2 |"]
