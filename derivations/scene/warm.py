"""Every kernel a course uses, compiled ahead: ``derivations warm`` runs each on a tiny input, once per machine.

The README's and the notebooks' calls take these kernels: ``roots()`` for each method, from one origin and sphere
and from one each, and ``Scene.intersect`` by every route (brute force and sweep of a small scene, its tree from one
origin in packets and walked by rays with an origin each, which per-ray bounds take too, a large query's packets of
near rays, scattered shadow rays in their origins' order, by float64 slabs for axis-aligned ones, a camera's grid
ray by ray and cell by cell, on a small scene and on one whose grid's build runs on Numba's threads, and rays from
surfaces, which take robust's later tiers after the loop). A kernel is compiled on its first call and kept in the
kernel cache (``DERIVATIONS_CACHE``, default ``~/.cache/derivations``), so a JupyterHub image or a CI cache step
that runs this once makes every later first call a load.
"""

from functools import cache

import numpy as np

from ..kernels.roots import roots
from ..sheet.formulations import METHODS
from . import route as routes
from .grid.build import PARALLEL_FROM
from .scene import Scene

DTYPES = ("float32", "float64")
SCENE_SPHERES = 100  # spheres of the scene whose tree and grid are warmed (a tree from route.BVH_FROM)
CAMERA_RAYS = 1024  # rays of the warmed camera queries (a grid from route.GRID_RAYS_FROM)
LARGE_SPHERES = PARALLEL_FROM  # spheres of the scene whose camera's grid is built and tabled on Numba's threads
LARGE_RAYS = 4096  # rays of its camera's query: enough that the grid's lists are sorted


def _rays(count, dtype, seed):
    """count directions within about 35° of +z and origins in front of the scene, seeded."""
    rng = np.random.default_rng(seed)
    d = np.column_stack([rng.uniform(-0.7, 0.7, (count, 2)), np.ones(count)]).astype(dtype)
    return rng.normal(size=(count, 3)).astype(dtype) - [0, 0, 30], d


def _scattered_shadow_rays(scene, count, dtype, seed):
    """The hit flags of count shadow rays through ``scene``'s tree toward a light beyond it from origins scattered
    through it, seeded: their own order keeps near origins apart, their origins' order brings them together."""
    rng = np.random.default_rng(seed)
    o = (rng.uniform(-20, 20, (count, 3)) + [0, 0, 20]).astype(dtype)
    d = (np.array([0, 0, 60], dtype) - o).astype(dtype)
    return scene.intersect(o, d, need="hit", t_max=np.full(count, 0.99), route=routes.BVH)


def calls(dtype):
    """(label, call) for one dtype: each call compiles (or loads) one kernel; the scenes are made by the first call
    that needs them."""
    rng = np.random.default_rng(0)
    one = np.zeros(3, dtype), np.array([0, 0, 1], dtype), np.array([0, 0, 5], dtype), dtype(1)
    own = tuple(np.broadcast_to(x, (4, *np.shape(x))).astype(dtype) for x in one)
    centers = (rng.uniform(-10, 10, (SCENE_SPHERES, 3)) + [0, 0, 20]).astype(dtype)
    radii = rng.uniform(0.2, 1, SCENE_SPHERES).astype(dtype)
    small = cache(lambda: Scene(np.array([[0, 0, 5], [0, 1, 8]], dtype), np.array([1, 0.5], dtype)))
    big = cache(lambda: Scene(centers, radii))
    spread = np.random.default_rng(1)
    large = cache(lambda: Scene((spread.uniform(-10, 10, (LARGE_SPHERES, 3)) + [0, 0, 20]).astype(dtype),
                                spread.uniform(0.01, 0.05, LARGE_SPHERES).astype(dtype)))
    touching = cache(lambda: Scene(np.array([[0, 0, 9], [0, 0, 12]], dtype), np.array([1, 2], dtype)))
    surface = np.array([[0, 0, 8], [0, 0, 10]], dtype)  # on one sphere; where the two touch
    origins, directions = _rays(CAMERA_RAYS, dtype, 1)
    camera = np.array([0, 0, -30], dtype)
    out = []
    for method in METHODS:
        out += [(f"roots {method}, one origin and sphere", lambda m=method: roots(*one, method=m)),
                (f"roots {method}, one each", lambda m=method: roots(*own, method=m))]
    for route in (routes.BRUTE_FORCE, routes.SWEEP):
        out.append((f"scene {route}", lambda r=route: small().intersect(one[0], directions[:4], route=r)))
    out += [("scene, hit flags, points and normals",
             lambda: small().intersect(one[0], directions[:4], need=("hit", "point", "normal"))),
            ("scene, an origin per ray", lambda: small().intersect(origins[:4], directions[:4])),
            ("scene bvh, one origin", lambda: big().intersect(camera, directions[:64], route=routes.BVH)),
            ("scene bvh, an origin per ray (the walk)",
             lambda: big().intersect(origins, directions, route=routes.BVH)),
            ("scene bvh, a large query with an origin per ray (packets of near rays)",
             lambda: big().intersect(*_rays(routes.COHERENT_FROM, dtype, 3), route=routes.BVH)),
            ("scene bvh, scattered shadow rays (packets in their origins' order)",
             lambda: _scattered_shadow_rays(big(), routes.ORDERED_FROM, dtype, 4)),
            ("scene bvh, axis-aligned rays with an origin each (float64 slabs)",
             lambda: big().intersect(origins[:4], np.tile(np.array([0, 0, 1], dtype), (4, 1)), route=routes.BVH)),
            ("scene, rays from surfaces (robust's later tiers)",
             lambda: touching().intersect(np.repeat(surface, 2, axis=0), directions[:4]))]
    for route in (routes.GRID, routes.CELLS):
        out.append((f"scene {route}", lambda r=route: big().intersect(camera, directions, route=r)))
    out.append(("scene cells, a large scene (its grid's build and table on Numba's threads)",
                lambda: large().intersect(camera, _rays(LARGE_RAYS, dtype, 2)[1], route=routes.CELLS)))
    return [(f"{label} ({np.dtype(dtype).name})", call) for label, call in out]


def plan(dtypes=DTYPES):
    """Every course call for ``dtypes`` (float32, float64), in order: a ValueError naming a dtype not one of them."""
    unknown = [d for d in dtypes if d not in DTYPES]
    if unknown:
        raise ValueError(f"dtypes: expected float32 or float64, got {', '.join(map(repr, unknown))}")
    return [entry for dtype in dtypes for entry in calls(np.dtype(dtype).type)]


def warm(dtypes=DTYPES, progress=None):
    """Run every course call for ``dtypes``; ``progress(label)`` after each. Returns the labels run."""
    done = []
    for label, call in plan(dtypes):
        call()
        done.append(label)
        if progress is not None:
            progress(label)
    return done
