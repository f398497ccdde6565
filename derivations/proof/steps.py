"""Steps of a derivation (claims written as the sheet writes them) and the Derivation that decides them."""

from dataclasses import dataclass, field
from functools import cached_property

from .deciders import Decision, decide_equal, decide_positive, explicit
from .printer import chain_latex, latex

MARK = {True: "✓", False: "✗"}


@dataclass(frozen=True)
class Step:
    """One claim e0 = e1 = … (or e0 > e1), with the reason it holds and the assumptions in force."""

    id: str
    title: str
    chain: tuple
    reason: str
    assumptions: tuple = ()
    relation: str = "="

    def __post_init__(self):
        if len(self.chain) < 2:
            raise ValueError(f"step {self.id}: chain needs at least two expressions, got {len(self.chain)}")
        if self.relation not in ("=", ">"):
            raise ValueError(f"step {self.id}: relation must be '=' or '>', got {self.relation!r}")
        if self.relation == ">" and len(self.chain) != 2:
            raise ValueError(f"step {self.id}: an inequality compares exactly two expressions")

    def decide(self, bindings=None):
        """Decide every link of the chain; the step holds only when all do."""
        if self.relation == ">":
            return decide_positive(self.chain[0] - self.chain[1], self.assumptions, bindings)
        decisions = [decide_equal(a, b, self.assumptions, bindings) for a, b in zip(self.chain, self.chain[1:])]
        failed = [d for d in decisions if not d.verified]
        if failed:
            return failed[0]
        return Decision(True, ", ".join(dict.fromkeys(d.method for d in decisions)))

    def latex(self):
        """The claim in the sheet's notation, with its assumptions; a long chain is aligned, one link per line."""
        return chain_latex(self.chain, self.relation, self.assumptions)

    def _repr_latex_(self):
        return "$$%s$$" % self.latex()


@dataclass(frozen=True)
class Result:
    """A named result: its value in components and the form the sheet writes it in."""

    value: object
    display: object

    def latex(self):
        return latex(self.display)


@dataclass
class Derivation:
    """An ordered list of steps, the named results they establish, and notes on where the sheet is loose."""

    name: str
    title: str
    steps: list
    results: dict
    bindings: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    def decide(self, step):
        """Decide one step (possibly a changed copy) with this derivation's vectors bound to components."""
        return step.decide(self.bindings)

    @cached_property
    def decisions(self):
        """Each step's decision, in order, decided once."""
        return [self.decide(step) for step in self.steps]

    @property
    def unverified(self):
        """(step id, why not) for every step no decider proved; empty when the derivation holds."""
        return [(s.id, d.method) for s, d in zip(self.steps, self.decisions) if not d.verified]

    @property
    def all_verified(self):
        return not self.unverified

    def result(self, name):
        """The value of a named result, in components."""
        try:
            return self.results[name].value
        except KeyError:
            raise KeyError(f"{self.name} has no result {name!r}; it has {', '.join(self.results)}") from None

    def explicit(self, expr):
        """An expression in this derivation's notation, in components."""
        return explicit(expr, self.bindings)

    def _repr_markdown_(self):
        return markdown(self)


def markdown(d):
    """A Markdown handout: the steps in the sheet's notation, each with its reason and verdict."""
    lines = [f"## {d.title}", ""]
    for number, (step, decision) in enumerate(zip(d.steps, d.decisions), 1):
        lines += [f"**{number}. {step.title}** — {step.reason} {MARK[decision.verified]} *({decision.method})*", "",
                  f"$${step.latex()}$$", ""]
    if d.results:
        lines += ["**Results**", ""] + [f"- `{name}`: ${r.latex()}$" for name, r in d.results.items()] + [""]
    if d.notes:
        lines += ["**Notes**", ""] + [f"- {note}" for note in d.notes]
    return "\n".join(lines) + "\n"
