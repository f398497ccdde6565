"""A scene like Ray Tracing in One Weekend's final render: a ground sphere of radius 1000, a grid of ~480 small
spheres (r = 0.2) and three of radius 1, seen by its camera (from (13, 2, 3) towards the origin, 20° vertical
field of view, 3:2)."""

import numpy as np

LOOK_FROM, LOOK_AT, UP = np.array([13.0, 2.0, 3.0]), np.zeros(3), np.array([0.0, 1.0, 0.0])
FIELD_OF_VIEW = 20.0  # vertical, in degrees


def spheres(seed=0):
    """(centers (M, 3), radii (M,)) in float64: the ground first, then the small spheres, then the three large."""
    rng = np.random.default_rng(seed)
    small = []
    for a in range(-11, 11):
        for b in range(-11, 11):
            center = np.array([a + 0.9 * rng.uniform(), 0.2, b + 0.9 * rng.uniform()])
            if np.linalg.norm(center - [4.0, 0.2, 0.0]) > 0.9:
                small.append(center)
    large = [[0.0, 1.0, 0.0], [-4.0, 1.0, 0.0], [4.0, 1.0, 0.0]]
    centers = np.vstack([[0.0, -1000.0, 0.0], small, large])
    return centers, np.concatenate([[1000.0], np.full(len(small), 0.2), np.ones(3)])


def camera(width, height=None, dtype=np.float32):
    """(origin (3,), directions (height·width, 3), unit, row by row from the top) of the scene's camera."""
    height = height or int(round(width * 2 / 3))
    forward = LOOK_AT - LOOK_FROM
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, UP)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    half = np.tan(np.radians(FIELD_OF_VIEW) / 2)
    v, u = np.meshgrid(np.linspace(half, -half, height), np.linspace(-half, half, width) * width / height,
                       indexing="ij")
    directions = forward + u.reshape(-1, 1) * right + v.reshape(-1, 1) * up
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return LOOK_FROM.astype(dtype), directions.astype(dtype)
