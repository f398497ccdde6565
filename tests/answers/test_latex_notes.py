"""LaTeX answers: a product written by juxtaposition is LaTeX's own notation and earns no note."""

from derivations import check


def test_latex_sqrt_product_has_no_juxtaposition_note():
    verdict = check("exercise1.norm_z", r"\sqrt{6-2\sqrt{2}}")
    assert verdict.correct and "read as" not in verdict.feedback


def test_plain_text_sqrt_product_keeps_its_note():
    verdict = check("exercise1.norm_z", "sqrt(6-2 sqrt(2))")
    assert verdict.correct and "'2 sqrt' read as '2*sqrt'" in verdict.feedback
