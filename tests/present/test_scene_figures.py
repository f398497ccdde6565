"""The One-Weekend render and the closest-hit growth plot: what the notebook cell shows."""

import numpy as np
import pytest

from derivations.present.figures import closest_hit_growth, one_weekend

pytestmark = pytest.mark.numba


def test_the_render_shows_ground_spheres_and_sky():
    image, seconds = one_weekend(width=90, shading="normals")
    assert image.shape == (60, 90, 3) and 0 <= image.min() and image.max() <= 1 and seconds > 0
    assert np.allclose(image[0, 0], image[0, -1])  # the top corners are sky, the same gradient row
    assert not np.allclose(image[-1, 45], image[0, 45])  # the bottom is ground, not sky
    with pytest.raises(ValueError, match="shading: expected"):
        one_weekend(width=30, shading="toon")


def test_the_render_by_brute_force_is_the_same_image():
    image, _ = one_weekend(width=90, shading="normals")
    brute, seconds = one_weekend(width=90, shading="normals", brute_force=True)
    assert seconds > 0
    np.testing.assert_allclose(brute, image, atol=1e-6)


def test_the_growth_plot_is_log_log_with_every_contender():
    rows = [{"spheres": m, "ns_per_ray": {"ours t+index": 10.0 * m**0.2, "numba brute force (hand-written)": 2.0 * m}}
            for m in (1, 16, 256)]
    weekend = {"spheres": 485, "ns_per_ray": {"ours t+index": 50.0}}
    fig = closest_hit_growth({"closest_hit": rows, "weekend": weekend})
    ax = fig.axes[0]
    assert ax.get_xscale() == ax.get_yscale() == "log"
    assert {t.get_text() for t in ax.get_legend().get_texts()} >= {"ours t+index", "ours t+index, One Weekend",
                                                                   "numba brute force (hand-written)"}
