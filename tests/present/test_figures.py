"""The figures draw what the package computed: the three cases with their exact points, nothing invented."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

from derivations.present import figures  # noqa: E402
from derivations.sheet.ray_sphere import RaySphere  # noqa: E402

pytestmark = pytest.mark.numba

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


def test_camera_rays_frame_the_sphere_and_keep_the_dtype():
    origin, directions, centers, radii = figures.camera_rays(2000, pixels=8, dtype=np.float32)
    assert origin.dtype == directions.dtype == centers.dtype == radii.dtype == np.float32
    assert directions.shape == (64, 3) and centers.tolist() == [[0.0, 0.0, 2000.0]]
    assert np.allclose(np.linalg.norm(directions.astype(np.float64), axis=1), 1, atol=1e-6)
    # the outermost pixel centre looks past the sphere's rim, the central ones at it
    angles = np.arccos(directions[:, 2].astype(np.float64))
    assert angles.max() > np.arcsin(1 / 2000) > angles.min()


@pytest.mark.parametrize("kwargs, message", [(dict(distance=1), "distance"), (dict(distance=10, pixels=1), "pixels")])
def test_camera_rays_refuse_bad_input(kwargs, message):
    with pytest.raises(ValueError, match=message):
        figures.camera_rays(**kwargs)


def test_shaded_robust_sees_the_whole_disc_and_only_it():
    image = figures.shaded("robust", 4100, pixels=32)
    origin, directions, centers, _ = figures.camera_rays(4100, pixels=32)
    d = directions.astype(np.float64)
    off_axis = np.linalg.norm(np.cross(d, centers[0].astype(np.float64)), axis=1)  # distance of c from each ray
    assert np.sum(~np.isnan(image).ravel() != (off_axis < 1)) <= 4  # only pixels grazing the rim may differ
    assert np.nanmin(image) >= 0.1 and np.nanmax(image) <= 1.0


@pytest.fixture(scope="module")
def errors():
    return figures.pixel_errors(("textbook", "robust"), (100, 4100), pixels=16)


def test_pixel_errors_show_textbook_failing_far_away_and_robust_correctly_rounded(errors):
    rows = {(m, d): (median, biggest, wrong) for m, d, median, biggest, wrong in errors.rows()}
    assert all(biggest <= 0.5 and wrong == 0 for (m, _), (_, biggest, wrong) in rows.items() if m == "robust")
    assert rows["textbook", 4100][0] > 100 * rows["robust", 4100][0]
    assert rows["textbook", 4100][0] > rows["textbook", 100][0]
    table = errors._repr_markdown_().splitlines()
    assert table[0] == "| method | distance | median ULP | max ULP | hit/miss wrong |" and len(table) == 2 + 4
    assert repr(errors).splitlines()[0].split() == ["method", "distance", "median", "ULP", "max", "ULP", "hit/miss",
                                                    "wrong"]


def test_error_heatmap_draws_every_panel_with_the_errors(errors):
    fig = figures.error_heatmap(errors)
    images = [ax.images[0] for ax in fig.axes if ax.images]
    assert len(images) == 4
    shown = images[0].get_array().filled(np.nan)
    assert np.array_equal(np.isnan(shown), np.isnan(errors.errors["textbook", 100]))
    assert np.nanmin(shown) >= 0.5


def test_distant_spheres_one_panel_per_method_and_distance():
    fig = figures.distant_spheres(("robust",), (100, 200), pixels=8)
    assert [ax.get_title() for ax in fig.axes] == ["robust, distance 100", "robust, distance 200"]
    assert all(ax.images[0].get_array().shape == (8, 8) for ax in fig.axes)


def test_time_against_error_plots_each_row_where_the_benchmark_put_it():
    rows = [{"method": "textbook", "backend": "numba", "dtype": "float32", "max_ulp": 1e9, "ns_per_ray": 10.0,
             "pareto": True},
            {"method": "robust", "backend": "numba", "dtype": "float32", "max_ulp": 0.4, "ns_per_ray": 20.0,
             "pareto": True},
            {"method": "numpy textbook", "backend": "baseline", "dtype": "float32", "max_ulp": 1e9,
             "ns_per_ray": 50.0, "pareto": False}]
    fig = figures.time_against_error({"throughput": rows})
    (ax,) = fig.axes
    points = sorted(tuple(c.get_offsets()[0]) for c in ax.collections)
    assert points == sorted([(1e9, 10.0), (0.4, 20.0), (1e9, 50.0)])
    assert ax.get_xscale() == ax.get_yscale() == "log"
