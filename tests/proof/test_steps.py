"""Steps decide every link of their chain; a Derivation decides each step once and renders in Jupyter."""

import pytest
import sympy as sp

from derivations.proof.notation import Inner, Norm, vector
from derivations.proof.steps import Derivation, Result, Step

v = vector("v")
BINDINGS = {v: sp.ImmutableMatrix([3, 4, 0])}


def test_every_link_must_hold():
    good = Step("norm", "norm", (Norm(v), sp.sqrt(Inner(v, v)), 5), "definition")
    bad = Step("norm", "norm", (Norm(v), 6, 5), "a false middle link")
    assert good.decide(BINDINGS).verified
    assert not bad.decide(BINDINGS).verified


def test_inequality_step():
    k = sp.Symbol("k", positive=True)
    assert Step("pos", "k² + 1 > 1", (k**2 + 1, 1), "k > 0", relation=">").decide().verified
    assert not Step("neg", "1 > k² + 1", (1, k**2 + 1), "false", relation=">").decide().verified


@pytest.mark.parametrize("kwargs, message", [
    ({"chain": (1,)}, "at least two"),
    ({"relation": "<"}, "relation"),
    ({"chain": (3, 2, 1), "relation": ">"}, "exactly two"),
])
def test_malformed_steps_are_rejected(kwargs, message):
    fields = {"id": "s", "title": "t", "chain": (1, 1), "reason": "r", **kwargs}
    with pytest.raises(ValueError, match=message):
        Step(**fields)


def test_derivation_results_and_display():
    step = Step("norm", "norm of v", (Norm(v), 5), "definition")
    d = Derivation("demo", "Demo", [step], {"norm_v": Result(sp.Integer(5), Norm(v))}, BINDINGS, ["a note"])
    assert d.all_verified and d.result("norm_v") == 5
    with pytest.raises(KeyError, match="norm_v"):
        d.result("nope")
    markdown = d._repr_markdown_()
    assert "$$" in markdown and r"\lVert \mathbf{v} \rVert" in markdown and "a note" in markdown
    assert step._repr_latex_().startswith("$$")


def test_unverified_names_the_failing_step_and_why():
    good = Step("norm", "norm of v", (Norm(v), 5), "definition")
    bad = Step("wrong", "a wrong norm", (Norm(v), 6), "a false claim")
    d = Derivation("demo", "Demo", [good, bad], {}, BINDINGS)
    assert [step_id for step_id, _ in d.unverified] == ["wrong"]
    assert not d.all_verified
