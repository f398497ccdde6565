"""A derivation as a terminal report or as the JSON of ``derivations verify --json``."""

import sympy as sp

from ..proof.notation import text
from ..proof.steps import MARK


def _link(step):
    return " > " if step.relation == ">" else " = "


def _result_text(result, width=100):
    """The sheet's form of a result, followed by its value when the form names vectors and the value is short."""
    shown, value = text(result.display), text(result.value)
    names_vectors = bool(sp.sympify(result.display).atoms(sp.MatrixSymbol))
    return f"{shown} = {value}" if names_vectors and len(value) <= width else shown


def report(derivations):
    """Plain text: each step with its verdict, claim, reason and decider, then results and notes."""
    lines = []
    for d in derivations:
        lines.append(d.title)
        for step, decision in zip(d.steps, d.decisions):
            lines.append(f"  {MARK[decision.verified]} {step.id}: {step.title}")
            lines.append("      " + _link(step).join(text(e) for e in step.chain))
            lines.append(f"      because {step.reason}; decided by {decision.method}")
        if d.results:
            lines.append("  results:")
            lines.extend(f"    {name} = {_result_text(r)}" for name, r in d.results.items())
        if d.notes:
            lines.append("  notes:")
            lines.extend(f"    - {note}" for note in d.notes)
        lines.append("")
    verified = sum(dec.verified for d in derivations for dec in d.decisions)
    total = sum(len(d.steps) for d in derivations)
    verdict = "every step verified" if verified == total else f"{total - verified} step(s) NOT verified"
    lines.append(f"{verified}/{total} steps verified: {verdict}.")
    return "\n".join(lines)


def as_json(derivations):
    """The contract of ``derivations verify --json`` (see DESIGN.md), as a dict."""
    return {
        "all_verified": all(d.all_verified for d in derivations),
        "exercises": [
            {
                "name": d.name,
                "title": d.title,
                "steps": [
                    {"id": s.id, "title": s.title, "latex": s.latex(), "reason": s.reason,
                     "verified": dec.verified, "method": dec.method}
                    for s, dec in zip(d.steps, d.decisions)
                ],
                "results": {name: {"expr": sp.sstr(r.value), "latex": r.latex()} for name, r in d.results.items()},
                "notes": list(d.notes),
            }
            for d in derivations
        ],
    }
