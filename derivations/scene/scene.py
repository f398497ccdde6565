"""The public scene API: ``Scene(centers, radii).intersect(...)``, the closest hit of each ray, as ``Hits``.

The query's inputs are checked as ``roots()`` checks its own (kernels/inputs.py); route.py picks how the query
runs (brute force, BVH, camera grid) and closest.py runs it through the scene's generated kernel."""

from math import inf, isfinite
from typing import NamedTuple

import numpy as np

from ..kernels.inputs import common_dtype, finite_vectors, float_array, known_method, nonzero_directions, positive_radii
from . import route as routes

FIELDS = ("hit", "t", "index", "point", "normal")


class Hits(NamedTuple):
    """Closest hit per ray; a field not asked for in ``need`` is None."""

    hit: object
    t: object
    index: object
    point: object
    normal: object


class Scene:
    """Spheres (centers (M, 3), radii (M,)) to intersect rays with, closest hit first; from route.BVH_FROM spheres
    through a bounding-volume hierarchy built here (bvh/), or for a camera's query (one origin, rays within about
    80° of their mean) through a grid over its directions built for it (grid/), kept for the next query from that
    origin whose rays it covers; else by brute force (route.py decides). The spheres are read at construction:
    change them and make a new Scene."""

    def __init__(self, centers, radii):
        centers, radii = finite_vectors("centers", centers), positive_radii(radii)
        if centers.ndim != 2 or radii.ndim != 1 or len(centers) != len(radii) or not len(radii):
            raise ValueError("centers, radii: expected shapes (M, 3) and (M,) with M ≥ 1, "
                             f"got {centers.shape} and {radii.shape}")
        self.centers, self.radii = centers, radii
        self.tree, self.camera = None, None
        if routes.builds_tree(len(radii)):
            self._build_tree()

    def _build_tree(self):
        from .bvh.build import Tree

        self.tree = Tree.build(self.centers, self.radii)

    def intersect(self, origins, directions, *, need=("t", "index"), t_min=0.0, t_max=inf, method="robust",
                  route=None):
        """The closest hit in [t_min, t_max] per ray; origins (3,) shared by all rays or (N, 3); ``route`` (one of
        route.ROUTES) forces a route where the query can take it, the same hits by any."""
        from .closest import closest, scene_kernel

        need = (need,) if isinstance(need, str) else tuple(need)
        if not need or any(n not in FIELDS for n in need):
            raise ValueError(f"need: expected a non-empty subset of {', '.join(FIELDS)}, got {need!r}")
        o, d = finite_vectors("origins", origins), float_array("directions", directions, vectors=True)
        if d.ndim != 2:
            raise ValueError(f"directions: expected shape (N, 3), got {d.shape}")
        if o.ndim == 1:
            o = o[None, :]
        if o.ndim != 2 or len(o) not in (1, len(d)):
            raise ValueError(f"origins: expected shape (3,) or ({len(d)}, 3) to match directions, "
                             f"got {np.shape(origins)}")
        if not (isfinite(t_min) and t_max >= t_min and t_max == t_max):
            raise ValueError(f"t_min, t_max: expected finite t_min ≤ t_max, got {t_min!r}, {t_max!r}")
        method = known_method(method)
        if routes.builds_tree(len(self.radii), route) and self.tree is None:
            self._build_tree()
        dtype = common_dtype(o, d, self.centers, self.radii)
        o, d, centers, radii = (a if a.dtype == dtype else a.astype(dtype) for a in (o, d, self.centers, self.radii))
        hit_only = set(need) <= {"hit"}
        run = scene_kernel(method, dtype)
        camera = None
        if routes.tries_grid(len(d), len(radii), shared=len(o) == 1, robust=method == "robust", t_min=t_min,
                             tree=self.tree is not None, route=route):
            from .grid.camera import camera_of

            camera = camera_of(self.camera, run, o, d, centers, radii, check=nonzero_directions)
            if camera is not None:  # kept for the next query from its origin
                self.camera = camera
        else:
            nonzero_directions(d)
        t, index, hit = closest(run, o, d, centers, radii, float(t_min), float(t_max), hit_only, self.tree, camera,
                                route)
        if need == ("t", "index"):
            return Hits(None, t, index, None, None)
        fields = {"t": t, "index": index}
        if hit is None and {"hit", "point", "normal"} & set(need):
            from .hit_flags import hit_flags

            hit = hit_flags(index)
        fields["hit"] = hit
        if {"point", "normal"} & set(need):
            with np.errstate(invalid="ignore", over="ignore"):
                point = np.where(hit[:, None], o + np.where(hit, t, 0)[:, None] * d, np.nan)
            fields["point"] = point.astype(dtype)
            if "normal" in need:
                safe = np.maximum(index, 0)
                normal = np.where(hit[:, None], (point - centers[safe]) / radii[safe, None], np.nan)
                fields["normal"] = normal.astype(dtype)
        return Hits(*(fields[name] if name in need else None for name in FIELDS))
