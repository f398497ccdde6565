"""The One-Weekend-like scene path-traced through ``Scene.intersect``, ``spawn`` and ``spawn_to``: from each pixel a
camera ray, then diffuse bounces, each hit lit by a point light through a shadow ray; what a graphics course's next
assignment renders, with every ray spawned so that it never hits the sphere it leaves."""

from time import perf_counter
from typing import NamedTuple

import numpy as np

LIGHT_POWER = 0.9  # radiance the point light gives a surface facing it, unshadowed
SKY_LOW, SKY_HIGH = np.array([1.0, 1.0, 1.0]), np.array([0.5, 0.7, 1.0])  # the sky's gradient, horizon to zenith
GROUND_ALBEDO = np.array([0.5, 0.5, 0.5])
NEED = ("index", "point", "normal", "point_error")  # what spawn and spawn_to read


class Render(NamedTuple):
    """An image (H, W, 3) in [0, 1] (gamma 2), the seconds its queries and spawns took, and the rays each kind
    of query traced: camera, bounce and shadow."""

    image: np.ndarray
    seconds: float
    rays: dict


def albedos(radii, seed):
    """Each sphere's colour: the ground's grey for the largest, else a seeded random colour in [0.2, 0.9]."""
    colours = np.random.default_rng(seed).uniform(0.2, 0.9, (len(radii), 3))
    colours[np.argmax(radii)] = GROUND_ALBEDO
    return colours


def sky(directions):
    """The sky's radiance along each direction (N, 3): white at the horizon, blue above."""
    unit = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    up = 0.5 * (unit[:, 1:2] + 1.0)
    return (1.0 - up) * SKY_LOW + up * SKY_HIGH


def render(width=240, bounces=2, seed=0, dtype=np.float32):
    """The scene at ``width`` pixels across (3:2) with up to ``bounces`` diffuse bounces per camera ray (0: direct
    light alone), one ray per pixel: a hit adds the light its shadow ray sees (Lambert, times the path's albedos), a
    ray that escapes the sky. Traced twice, the second timed, so that compiling is not counted (``Render``)."""
    if not (isinstance(width, int) and width >= 3):
        raise ValueError(f"width: expected an int of at least 3, got {width!r}")
    if not (isinstance(bounces, int) and bounces >= 0):
        raise ValueError(f"bounces: expected an int ≥ 0, got {bounces!r}")
    trace(width, bounces, seed, dtype)
    return trace(width, bounces, seed, dtype)


def trace(width, bounces, seed, dtype):
    """One path-traced image (``render``'s contract), its own queries timed."""
    from ..measure import secondary, weekend
    from ..scene import Scene

    centers, radii = (x.astype(dtype) for x in weekend.spheres())
    origin, directions = weekend.camera(width, dtype=dtype)
    scene, colours, rng = Scene(centers, radii), albedos(radii, seed), np.random.default_rng(seed)
    pixels = np.arange(len(directions))
    radiance, weight = np.zeros((len(directions), 3)), np.ones((len(directions), 3))
    rays, seconds = {"camera": len(directions), "bounce": 0, "shadow": 0}, 0.0
    o, d = origin, directions
    for depth in range(bounces + 1):
        start = perf_counter()
        hits = scene.intersect(o, d, need=NEED)
        seconds += perf_counter() - start
        kept = hits.index >= 0
        radiance[pixels[~kept]] += weight[~kept] * sky(d[~kept].astype(np.float64))
        hits = type(hits)(*(None if f is None else f[kept] for f in hits))
        pixels, weight = pixels[kept], weight[kept] * colours[hits.index]
        if not len(pixels):
            break
        start = perf_counter()
        shadow_o, shadow_d, t_max = scene.spawn_to(hits, secondary.LIGHT)
        shadowed = scene.intersect(shadow_o, shadow_d, need="hit", t_max=t_max).hit
        seconds += perf_counter() - start
        normal, toward = hits.normal.astype(np.float64), shadow_d.astype(np.float64)
        facing = np.clip(np.sum(normal * toward, axis=1) / np.linalg.norm(toward, axis=1), 0.0, None)
        radiance[pixels] += weight * (LIGHT_POWER * facing * ~shadowed)[:, None]
        rays["shadow"] += len(pixels)
        if depth == bounces:
            break
        d = secondary.diffuse(normal, rng).astype(dtype)
        start = perf_counter()
        o = scene.spawn(hits, d)
        seconds += perf_counter() - start
        rays["bounce"] += len(pixels)
    image = np.sqrt(np.clip(radiance, 0.0, 1.0))
    return Render(image.reshape(-1, width, 3), seconds, rays)
