"""The figures draw what the package computed: the three cases with their exact points, nothing invented."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

from derivations import figures  # noqa: E402
from derivations.cases import RaySphere  # noqa: E402

R = sp.Rational


@pytest.fixture(scope="module")
def cases():
    return [RaySphere((R(12, 13), R(5, 13), 0), (5, 0, 0), 3), RaySphere((R(4, 5), R(3, 5), 0), (5, 0, 0), 3),
            RaySphere((R(3, 5), R(4, 5), 0), (5, 0, 0), 3)]


def _marked_points(ax):
    """The (x, y) of every single-point marker line on an axes, other than the centre '+' and the origin."""
    return [tuple(line.get_xydata()[0]) for line in ax.lines
            if len(line.get_xdata()) == 1 and line.get_marker() == "o" and line.get_color() != "k"]


def test_three_cases_draws_each_case_with_its_points(cases):
    fig = figures.three_cases(cases)
    assert [ax.get_title() for ax in fig.axes] == ["secant: D < r", "tangent: D = r", "miss: D > r"]
    for ax, case in zip(fig.axes, cases):
        circle = ax.patches[0]
        assert tuple(circle.center) == (5.0, 0.0) and circle.radius == 3.0
        expected = [(float(p[0]), float(p[1])) for p in case.points]
        assert np.allclose(_marked_points(ax), expected) if expected else _marked_points(ax) == []


def test_three_cases_refuses_what_it_cannot_draw(cases):
    with pytest.raises(ValueError, match="cases"):
        figures.three_cases([])
    with pytest.raises(ValueError, match="plane z = 0"):
        figures.three_cases([RaySphere((0, 0, 1), (0, 0, 5), 1)])
