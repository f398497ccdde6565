"""The public scene API: ``Scene(centers, radii).intersect(...)``, the closest hit of each ray, as ``Hits``.

The query's inputs are checked as ``roots()`` checks its own (kernels/inputs.py), but rays that walk the tree ray by
ray, which the walk checks (``Scene._checks_in_walk``); route.py picks how the query runs (brute force, BVH, camera
grid) and closest.py runs it through the scene's generated kernel."""

from math import inf
from typing import NamedTuple

import numpy as np

from ..kernels.inputs import common_dtype, finite_vectors, float_array, known_method, nonzero_directions, positive_radii
from . import route as routes
from .ray_bounds import checked_bounds, per_ray

FIELDS = ("hit", "t", "index", "point", "normal", "point_error")


class Hits(NamedTuple):
    """Closest hit per ray; a field not asked for in ``need`` is None."""

    hit: object
    t: object
    index: object
    point: object
    normal: object
    point_error: object = None


class Scene:
    """Spheres (centers (M, 3), radii (M,)) to intersect rays with, closest hit first; from route.BVH_FROM spheres
    through a bounding-volume hierarchy (bvh/, ``tree``) built by the first query that takes it, or for a camera's
    query (one origin, rays within about 80° of their mean) through a grid over its directions built for it
    (grid/), kept for the next query from that origin whose rays it covers; else by brute force (route.py
    decides). The spheres are read at construction: change them and make a new Scene."""

    def __init__(self, centers, radii):
        centers, radii = finite_vectors("centers", centers), positive_radii(radii)
        if centers.ndim != 2 or radii.ndim != 1 or len(centers) != len(radii) or not len(radii):
            raise ValueError("centers, radii: expected shapes (M, 3) and (M,) with M ≥ 1, "
                             f"got {centers.shape} and {radii.shape}")
        self.centers, self.radii = centers, radii
        self._tree, self.camera = None, None

    @property
    def tree(self):
        """The bvh Tree of the spheres from route.BVH_FROM spheres or once a query forced to route.BVH built it
        (else None), built the first time it is read or a query takes it: a scene that only a camera's grid or the
        sweep serves never builds one."""
        return self._tree if self._tree is not None else self._tree_for(None)

    def _tree_for(self, route):
        """The scene's tree, built now if none is yet, where route.builds_tree says a scene of its spheres has one
        or a query forced to ``route`` needs one; else None."""
        if not routes.builds_tree(len(self.radii), route):
            return None
        if self._tree is None:
            from .bvh.build import Tree

            self._tree = Tree.build(self.centers, self.radii)
        return self._tree

    def intersect(self, origins, directions, *, need=("t", "index"), t_min=0.0, t_max=inf, method="robust",
                  route=None):
        """The closest hit in [t_min, t_max] per ray; origins (3,) shared by all rays or (N, 3); ``route`` (one of
        route.ROUTES) forces a route where the query can take it, the same hits by any."""
        need = (need,) if isinstance(need, str) else tuple(need)
        if not need or any(n not in FIELDS for n in need):
            raise ValueError(f"need: expected a non-empty subset of {', '.join(FIELDS)}, got {need!r}")
        o, d = float_array("origins", origins, vectors=True), float_array("directions", directions, vectors=True)
        if d.ndim != 2:
            raise ValueError(f"directions: expected shape (N, 3), got {d.shape}")
        if o.ndim == 1:
            o = o[None, :]
        if o.ndim != 2 or len(o) not in (1, len(d)):
            raise ValueError(f"origins: expected shape (3,) or ({len(d)}, 3) to match directions, "
                             f"got {np.shape(origins)}")
        if not self._checks_in_walk(len(o), len(d), route):
            o = finite_vectors("origins", o)
        t_min, t_max = checked_bounds(t_min, t_max, len(d))
        method = known_method(method)
        dtype = common_dtype(o, d, self.centers, self.radii)
        o, d, centers, radii = (a if a.dtype == dtype else a.astype(dtype) for a in (o, d, self.centers, self.radii))
        hit = None
        if (isinstance(t_min, np.ndarray) or isinstance(t_max, np.ndarray)) and not (
                len(o) != 1 and routes.bounds_in_loop(len(d), len(radii), tree=routes.builds_tree(len(radii), route),
                                                       route=route)):
            def query(rows, rays, lo, hi):
                return self._closest(rows, rays, centers, radii, lo, hi, False, method, route)[:2]

            t, index = per_ray(query, o, d, t_min, t_max, self._kernel(method, dtype).module.W)
        else:
            t, index, hit = self._closest(o, d, centers, radii, t_min, t_max, set(need) <= {"hit"}, method, route)
        if t.dtype != dtype and {"t", "point", "normal", "point_error"} & set(need):
            with np.errstate(over="ignore"):  # a t past the dtype's largest float rounds to inf, as a store would
                t = t.astype(dtype)
        return self._fields(need, o, d, centers, radii, t, index, hit, dtype)

    @staticmethod
    def _kernel(method, dtype):
        """The scene kernel of ``method`` for ``dtype`` (closest.scene_kernel)."""
        from .closest import scene_kernel

        return scene_kernel(method, dtype)

    def _closest(self, o, d, centers, radii, t_min, t_max, hit_only, method, route):
        """(t in the kernel's working type, index, hit) of checked rays (o (1, 3) or (N, 3), d and the spheres in the
        query's dtype) within t_min, t_max (floats, or arrays where route.bounds_in_loop takes them), through the
        scene's tree (built here the first time) or the camera's grid where route.py takes them (closest.closest)."""
        from .closest import closest

        run = self._kernel(method, d.dtype)
        camera = None
        if routes.tries_grid(len(d), len(radii), shared=len(o) == 1, robust=method == "robust", t_min=t_min,
                             route=route):
            from .grid.camera import camera_of

            camera = camera_of(self.camera, run, o, d, centers, radii, check=nonzero_directions)
            if camera is not None:  # kept for the next query from its origin
                self.camera = camera
        elif not self._checks_in_walk(len(o), len(d), route):
            nonzero_directions(d)
        cells = None if camera is None else camera.grid.start.shape[0] - 1
        taken = routes.choose(len(d), len(radii), shared=len(o) == 1, tree=routes.builds_tree(len(radii), route),
                              cells=cells, route=route)
        tree = self._tree_for(route) if taken == routes.BVH else None  # built where a query first takes it
        return closest(run, o, d, centers, radii, t_min, t_max, hit_only, tree, camera, route)

    def _checks_in_walk(self, origins, rays, route):
        """Whether a query of ``rays`` rays from ``origins`` origins walks the scene's tree, which has spheres in it,
        ray by ray: then the walk's float32 step takes only finite origins and finite nonzero directions, and what
        it leaves to closest_bvh_wide is checked there (closest.py), not every ray before."""
        if origins == 1 or routes.choose(rays, len(self.radii), shared=False, tree=routes.builds_tree(
                len(self.radii), route), route=route) != routes.BVH:
            return False
        tree = self._tree_for(route)
        return tree is not None and tree.order.shape[0] > 0

    def spawn(self, hits, directions):
        """Origins (N, 3) for rays leaving each hit along ``directions``: the point moved along its normal, to the
        side the direction leaves by, by a proven bound (spawn.py), so that an outward ray never meets the sphere it
        leaves and an inward one starts strictly inside it; NaN where the ray hit nothing."""
        from . import spawn

        point, index, error = self._spawn_fields(hits)
        d = finite_vectors("directions", directions)
        if d.shape != point.shape:
            raise ValueError(f"directions: expected shape {point.shape} to match hits, got {d.shape}")
        dtype, hit = point.dtype, index >= 0
        n, delta = spawn.hit_offsets(point, index, error, self.centers, self.radii)
        if np.any(hit & np.isnan(delta)):
            k = int(np.flatnonzero(hit & np.isnan(delta))[0])
            raise ValueError(f"hits: ray {k}'s point is not finite or its sphere is too small for its error bound")
        with np.errstate(invalid="ignore"):
            origins = spawn.moved(point, n, np.where(hit, delta, 0.0), spawn.sides(d, n), dtype)
        return np.where(hit[:, None], origins, np.nan).astype(dtype)

    def spawn_to(self, hits, targets):
        """(origins, directions, t_max) of shadow rays from each hit toward ``targets`` ((3,) or (N, 3)): spawned
        origins, directions target − origin, and a t_max (N,) that stops each just short of its target."""
        from .spawn import unit_roundoff

        point, _, _ = self._spawn_fields(hits)
        targets = finite_vectors("targets", targets)
        if targets.shape not in ((3,), point.shape):
            raise ValueError(f"targets: expected shape (3,) or {point.shape} to match hits, got {targets.shape}")
        dtype = point.dtype
        toward = np.where(np.isfinite(point), targets - point, 0.0).astype(dtype)
        origins = self.spawn(hits, toward)
        with np.errstate(invalid="ignore"):
            directions = (targets.astype(dtype) - origins).astype(dtype)
        t_max = np.full(len(point), 1.0 - 4.0 * unit_roundoff(dtype))
        return origins, directions, t_max

    @staticmethod
    def _spawn_fields(hits):
        """(point, index, point_error) of hits, a ValueError naming hits when a query did not ask for them."""
        if not isinstance(hits, Hits) or any(f is None for f in (hits.point, hits.index, hits.point_error)):
            raise ValueError("hits: expected the Hits of a query with need including index, point and point_error")
        if not (hits.point.shape == hits.point_error.shape and hits.point.shape == (len(hits.index), 3)):
            raise ValueError(f"hits: expected point, point_error (N, 3) and index (N,), got {hits.point.shape}, "
                             f"{hits.point_error.shape} and {hits.index.shape}")
        return hits.point, hits.index, hits.point_error

    @staticmethod
    def _fields(need, o, d, centers, radii, t, index, hit, dtype):
        """The Hits of a query's (t, index, hit), with the fields ``need`` names."""
        if need == ("t", "index"):
            return Hits(None, t, index, None, None)
        fields = {"t": t, "index": index}
        if hit is None and {"hit", "point", "normal", "point_error"} & set(need):
            from .hit_flags import hit_flags

            hit = hit_flags(index)
        fields["hit"] = hit
        if {"point", "normal", "point_error"} & set(need):
            with np.errstate(invalid="ignore", over="ignore"):
                point = np.where(hit[:, None], o + np.where(hit, t, 0)[:, None] * d, np.nan)
            fields["point"] = point.astype(dtype)
            if "normal" in need:
                safe = np.maximum(index, 0)
                normal = np.where(hit[:, None], (point - centers[safe]) / radii[safe, None], np.nan)
                fields["normal"] = normal.astype(dtype)
            if "point_error" in need:
                from .spawn import point_error

                fields["point_error"] = np.where(hit[:, None], point_error(o, d, t, point, dtype), np.nan)
        return Hits(*(fields[name] if name in need else None for name in FIELDS))
