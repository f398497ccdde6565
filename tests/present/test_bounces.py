"""The path-traced One-Weekend scene of notebook 05: camera rays, shadow rays and diffuse bounces, all spawned."""

import numpy as np
import pytest

from derivations.present import bounces

pytestmark = pytest.mark.numba


@pytest.fixture(scope="module")
def direct_and_once():
    return bounces.render(width=60, bounces=0), bounces.render(width=60, bounces=1)


def test_the_render_counts_its_rays_and_is_an_image(direct_and_once):
    direct, once = direct_and_once
    for result in (direct, once):
        assert result.image.shape == (40, 60, 3) and 0 <= result.image.min() and result.image.max() <= 1
        assert result.seconds > 0 and result.rays["camera"] == 2400
    assert direct.rays["bounce"] == 0 and 0 < direct.rays["shadow"] < 2400  # a shadow ray per hit; the sky is missed
    assert once.rays["bounce"] == direct.rays["shadow"] and once.rays["shadow"] > direct.rays["shadow"]


def test_a_bounce_only_adds_light_and_shadows_are_black_without_one(direct_and_once):
    direct, once = direct_and_once
    assert np.all(once.image >= direct.image)
    black = np.all(direct.image == 0, axis=2)  # direct light alone: a shadowed (or unlit) hit gets nothing
    assert 0.01 < black.mean() < 0.3 and not np.all(once.image[black] == 0)


def test_the_same_seed_gives_the_same_image(direct_and_once):
    again = bounces.render(width=60, bounces=1)
    assert np.array_equal(again.image, direct_and_once[1].image) and again.rays == direct_and_once[1].rays


@pytest.mark.parametrize("kwargs, message", [({"width": 2}, "width: expected an int of at least 3"),
                                             ({"width": 60.0}, "width: expected"),
                                             ({"bounces": -1}, "bounces: expected an int ≥ 0")])
def test_bad_arguments_name_themselves(kwargs, message):
    with pytest.raises(ValueError, match=message):
        bounces.render(**kwargs)
