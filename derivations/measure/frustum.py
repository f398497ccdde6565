"""Spheres on a camera's frustum: the closest-hit benchmark's scenes of M spheres, each a fair share of the view."""

import numpy as np


def camera(rays, spheres, dtype, seed=0):
    """A pinhole camera at a tilted origin looking at a cloud of spheres: (origin (3,), directions, centers, radii)."""
    rng = np.random.default_rng([seed, spheres])
    side = int(np.ceil(np.sqrt(rays)))
    u, v = np.meshgrid(np.linspace(-0.5, 0.5, side), np.linspace(-0.5, 0.5, side))
    local = np.column_stack([u.ravel(), v.ravel(), np.ones(side * side)])[:rays]
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))  # tilt the whole camera: nothing axis-aligned
    directions = local @ rotation.T
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    origin = rng.uniform(-1, 1, 3)
    depth = rng.uniform(5, 50, spheres)
    spread = np.column_stack([rng.uniform(-0.45, 0.45, (spheres, 2)) * depth[:, None], depth])
    centers = origin + spread @ rotation.T
    radii = depth * rng.uniform(0.5, 1.0, spheres) * 0.3 / np.sqrt(spheres)  # a fair share of the view each
    return tuple(np.ascontiguousarray(a, dtype=dtype) for a in (origin, directions, centers, radii))


def light(origin, directions, centers):
    """A point light beside the camera's view: half the spheres' median depth along the view and as far to its side."""
    axis = directions.astype(np.float64).mean(axis=0)
    axis /= np.linalg.norm(axis)
    depth = float(np.median((centers.astype(np.float64) - origin) @ axis))
    side = np.cross(axis, np.eye(3)[np.argmin(np.abs(axis))])
    return origin + 0.5 * depth * (axis + side / np.linalg.norm(side))
