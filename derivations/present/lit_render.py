"""The One-Weekend-like scene lit by a point light: diffuse bounces and a shadow ray per bounce, every secondary
ray started by ``Scene.spawn`` / ``spawn_to``, every query through ``Scene.intersect``."""

from time import perf_counter

import numpy as np

from ..measure.secondary import LIGHT, diffuse

NEED = ("index", "point", "normal", "point_error")
POWER = 120.0  # the light's intensity: irradiance POWER·cos/distance² at a lit point
SKY = 0.6  # the sky's weight in what a ray that escapes gathers


def _albedo(radii, seed):
    """A colour per sphere: the ground grey, the others seeded pastel."""
    colours = 0.25 + 0.65 * np.random.default_rng(seed).uniform(size=(len(radii), 3))
    colours[0] = 0.5
    return colours


def _sky(directions):
    """The sky's gradient (white at the horizon to blue overhead) for unit-ish directions."""
    d = directions.astype(np.float64)
    up = 0.5 * (d[:, 1:2] / np.linalg.norm(d, axis=1, keepdims=True) + 1)
    return (1 - up) * np.ones(3) + up * np.array([0.5, 0.7, 1.0])


def lit_one_weekend(width=200, bounces=2, seed=0):
    """(image (H, W, 3) in [0, 1], seconds, rays traced) of the scene with ``bounces`` diffuse bounces, each hit
    lit through a shadow ray toward the bench's point light (measure.secondary.LIGHT); float32, one sample per pixel."""
    from ..measure import weekend
    from ..scene import Scene

    if not (isinstance(bounces, int) and bounces >= 0):
        raise ValueError(f"bounces: expected an integer ≥ 0, got {bounces!r}")
    centers, radii = (x.astype(np.float32) for x in weekend.spheres())
    origin, directions = weekend.camera(width)
    scene, albedo, rng = Scene(centers, radii), _albedo(radii, seed), np.random.default_rng(seed)
    start, traced = perf_counter(), len(directions)
    hits = scene.intersect(origin, directions, need=NEED)
    pixel = np.arange(len(directions))
    weight, colour = np.ones((len(directions), 3)), np.zeros((len(directions), 3))
    for bounce in range(bounces + 1):
        missed = hits.index < 0
        colour[pixel[missed]] += SKY * weight[missed] * _sky(directions[missed])
        keep = ~missed
        hits = type(hits)(*(None if f is None else f[keep] for f in hits))
        pixel, weight, directions = pixel[keep], weight[keep] * albedo[hits.index], directions[keep]
        if not len(pixel):
            break
        o, toward, t_max = scene.spawn_to(hits, LIGHT)
        lit = ~scene.intersect(o, toward, need="hit", t_max=t_max).hit
        distance = np.linalg.norm(toward.astype(np.float64), axis=1)
        cosine = np.clip(np.sum(hits.normal * toward, axis=1) / distance, 0, None)
        colour[pixel] += weight * (lit * POWER * cosine / distance**2 / np.pi)[:, None]
        traced += len(pixel)
        if bounce == bounces:
            break
        directions = diffuse(hits.normal.astype(np.float64), rng).astype(np.float32)
        hits = scene.intersect(scene.spawn(hits, directions), directions, need=NEED)
        traced += len(pixel)
    seconds = perf_counter() - start
    image = np.sqrt(colour.clip(0, 1))  # gamma 2, as Ray Tracing in One Weekend
    return image.reshape(-1, width, 3), seconds, traced
