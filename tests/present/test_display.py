"""Notebook displays show the derivation's own steps, verdicts and results, in Markdown and in plain text."""

import pytest

from derivations import exercises
from derivations.present import display


@pytest.fixture(scope="module")
def ex1():
    return exercises()["exercise1"]


def test_steps_show_number_claim_reason_and_verdict(ex1):
    shown = display.steps(ex1, "norm_x", "u")
    step = next(s for s in ex1.steps if s.id == "norm_x")
    assert step.latex() in shown._repr_markdown_()
    assert shown._repr_markdown_().startswith(f"**2. {step.title}** — {step.reason} ✓")
    assert repr(shown).splitlines()[0] == "✓ 2. norm_x: ‖x‖ = √⟨x, x⟩ = √(2 + 1 + 0) = √3"
    assert "18. u:" in repr(shown)


def test_a_failed_step_shows_a_cross(ex1, monkeypatch):
    from derivations.proof.deciders import Decision

    decisions = list(ex1.decisions)
    decisions[1] = Decision(False, "not verified: test")
    monkeypatch.setitem(ex1.__dict__, "decisions", decisions)
    assert repr(display.steps(ex1, "norm_x")).startswith("✗ 2. norm_x")


def test_unknown_step_is_named(ex1):
    with pytest.raises(ValueError, match="step_id: exercise1 has no step 'norm_w'"):
        display.steps(ex1, "norm_w")
    with pytest.raises(ValueError, match="step_ids"):
        display.steps(ex1)


def test_results_table_has_exact_and_float_columns(ex1):
    table = display.results(ex1)._repr_markdown_().splitlines()
    assert table[0] == "| result | as the sheet writes it | exact | float |"
    assert len(table) == 2 + len(ex1.results)
    cos_row = next(row for row in table if row.startswith("| `cos_angle`"))
    assert "`0.804737854124365`" in cos_row
    assert all(row.count(" | ") == 3 for row in table[2:])  # no | inside LaTeX splits a cell


def test_results_of_a_symbolic_derivation_show_forms_only():
    ex2 = exercises()["exercise2"]
    table = display.results(ex2, numeric={"t_near": 1.0})._repr_markdown_().splitlines()
    assert table[0] == "| result | as the sheet writes it | lambdified |"
    assert next(row for row in table if row.startswith("| `t_near`")).endswith("| `1.0` |")


def test_kernel_costs_shrink_when_the_scene_needs_less():
    table = repr(display.kernel_costs(("textbook",))).splitlines()
    counts = {line.rsplit("  ", 2)[0]: tuple(map(int, line.split("  ")[-2:])) for line in table[1:]}
    both, near, hit = counts["textbook  t_near + t_far"], counts["textbook  t_near"], counts["textbook  hit"]
    assert both[0] >= near[0] > hit[0] and all(unit < anyd for anyd, unit in (both, near, hit))


def test_exercise1_numeric_is_within_a_few_ulps_of_the_exact_results(ex1):
    import numpy as np
    import sympy as sp

    values = display.exercise1_numeric()
    assert set(values) == set(ex1.results) - {"angle"}
    for name, value in values.items():
        exact = np.array([float(sp.N(e, 30)) for e in sp.Matrix([ex1.result(name)])])
        assert np.allclose(np.ravel(value), exact, rtol=4e-16, atol=1e-16), name
    table = display.results(ex1, numeric=values)._repr_markdown_().splitlines()
    assert table[0].endswith("| lambdified |")
    assert next(row for row in table if row.startswith("| `angle`")).endswith("|  |")


def _stress_row(regime, method, dtype, ulp, disagreements=0):
    stats = {"max": ulp, "median": ulp, "p99": ulp}
    return {"regime": regime, "method": method, "dtype": dtype, "t_near": stats, "t_far": stats,
            "disagreements": disagreements, "sign_errors": 0, "nonfinite": 0}


def test_stress_summary_is_one_row_per_regime_for_one_dtype():
    rows = [_stress_row(regime, method, dtype, ulp, flags) for regime in ("ordinary", "grazing")
            for method, ulp, flags in (("textbook", 122.0, 3), ("robust", 0.5, 0)) for dtype in ("float32", "float64")]
    table = display.stress_summary(rows, methods=("textbook", "robust"))._repr_markdown_().splitlines()
    assert table[0] == "| regime | textbook | robust |"
    assert table[2:] == ["| ordinary | 122 h3 | 0.5 |", "| grazing | 122 h3 | 0.5 |"]
    with pytest.raises(ValueError, match="dtype: no rows of 'float16'"):
        display.stress_summary(rows, dtype="float16")


def test_speed_summary_and_ratios_show_a_few_rows_of_a_run():
    result = {"throughput": [
        {"method": m, "backend": b, "dtype": t, "ns_per_ray": ns, "vs_numpy_textbook": x, "max_ulp": u}
        for m, b, t, ns, x, u in (("robust", "numba", "float32", 5.46, 11.4, 0.5),
                                  ("robust", "numpy", "float32", 40.0, 1.5, 0.5),
                                  ("numpy textbook", "baseline", "float32", 63.2, 1.0, 1.6e9),
                                  ("robust", "numba", "float64", 6.0, 10.0, 0.5))],
        "ratios": {"robust / textbook cost, numba float32": 0.9012}}
    assert repr(display.speed_summary(result)).splitlines()[1:] == [
        "robust          numba     5.5     11.4              0.5",
        "numpy textbook  baseline  63.2    1.0               1.6e+09"]
    ratios = display.ratios(result)._repr_markdown_().splitlines()
    assert ratios[2] == "| robust / textbook cost, numba float32 | 0.90 |"
