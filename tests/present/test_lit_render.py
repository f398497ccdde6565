"""The lit One-Weekend render: shadows where the light is blocked, light elsewhere, the same image every run."""

import numpy as np
import pytest

from derivations.present.lit_render import lit_one_weekend

pytestmark = pytest.mark.numba


def test_direct_light_casts_shadows_and_lights_the_rest():
    image, seconds, traced = lit_one_weekend(width=48, bounces=0)
    assert image.shape == (32, 48, 3) and seconds > 0 and traced > 32 * 48
    black = np.all(image == 0, axis=2)  # a hit whose shadow ray is blocked gathers nothing without bounces
    assert 0.01 < black.mean() < 0.5 and (image > 0.2).any()


def test_bounces_light_the_shadows_and_repeat_exactly():
    first, _, traced = lit_one_weekend(width=48, bounces=2)
    again, _, _ = lit_one_weekend(width=48, bounces=2)
    direct, _, _ = lit_one_weekend(width=48, bounces=0)
    assert np.array_equal(first, again) and traced > 3 * 32 * 48
    assert np.all(first >= direct - 1e-12) and np.all(first == 0, axis=2).mean() < np.all(direct == 0, axis=2).mean()


def test_bounces_must_be_a_count():
    with pytest.raises(ValueError, match="bounces: expected an integer"):
        lit_one_weekend(width=8, bounces=-1)
