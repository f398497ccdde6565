"""The scene's generated kernel and the closest-hit query through it, by the route that route.choose gives."""

from functools import cache

import numba
import numpy as np

from ..kernels.generate import kernel
from ..kernels.inputs import finite_vectors, nonzero_directions
from . import route as routes
from .bvh import ray_order
from .bvh.walk import WIDE_PENDING
from .sphere_test import UNSETTLED

LOOPS = ("derivations.scene.sphere_test", "derivations.scene.brute_force", "derivations.scene.settle",
         "derivations.scene.bvh.slabs", "derivations.scene.bvh.traverse", "derivations.scene.bvh.leaf_tests",
         "derivations.scene.bvh.ray_setup", "derivations.scene.bvh.walk", "derivations.scene.bvh.hybrid",
         "derivations.scene.grid.rays", "derivations.scene.grid.cells")  # bound


@cache
def scene_kernel(method, dtype):
    """The Numba kernel of a scene's queries (t_near and t_far, the scene's loops bound): kernels/generate.py."""
    return kernel(method, "numba", dtype, ("t_near", "t_far"), loops=LOOPS)


def closest(run, o, d, centers, radii, t_min, t_max, hit_only, tree=None, camera=None, route=None):
    """Closest hit of each ray over all spheres through the scene kernel ``run``: (t in its working type, index, hit),
    hit None but where a hit-only query went cell by cell; t empty for a hit-only query that went cell by cell or walked
    the tree with origins of its own; through the ``camera``'s grid and sphere table (grid/camera.py) or ``tree`` (a bvh
    Tree of the spheres) where route.choose takes them, else by brute force, then what the route's loop left to robust's
    later tiers settled (settle.py). A hit-only query's index is a sphere hit, not the closest. t_min, t_max: floats, or
    (N,) arrays where route.bounds_in_loop takes them."""
    module = run.module
    t, index, deferred, hit = _route(module, o, d, centers, radii, t_min, t_max, hit_only, tree, camera, route)
    if deferred.max(initial=-1) >= 0:  # one pass; every UNSETTLED ray has deferred its first sphere too
        lo, hi = _working(module, t_min, t_max)
        pending = np.flatnonzero(deferred >= 0)
        unsettled = index[pending] == UNSETTLED
        lost, pending = pending[unsettled], pending[~unsettled]
        if pending.size:
            module.settle_pairs(o, d, centers, radii, pending, deferred[pending], lo, hi, hit_only, t, index)
        if lost.size:
            lo, hi = (bound if bound.shape[0] == 1 else bound[lost] for bound in (lo, hi))
            best_t, chosen = module.settle_rays(o if o.shape[0] == 1 else o[lost], d[lost], centers, radii, lo, hi,
                                                hit_only)
            index[lost] = chosen
            if t.size:
                t[lost] = best_t
        if hit is not None:
            hit |= index >= 0
    return t, index, hit


def _working(module, t_min, t_max):
    """t_min, t_max as arrays of the kernel's working type, (N,) or (1,) for all rays: as the loops and settle.py
    that read a bound per ray take them."""
    return tuple(np.atleast_1d(np.asarray(bound, module.W)) for bound in (t_min, t_max))


def _walked(module, o, d, centers, radii, lo, hi, hit_only, tree):
    """closest_bvh_walk's (best_t, empty for a hit-only query; index, deferred) for rays with their own origins and
    bounds lo, hi (``_working``), by closest_bvh_hybrid's packets where route.coherent takes them (bvh/hybrid.py), but
    for a closest-hit query most of whose packets' origins lie apart (``ray_order.apart``: alone, each ray walks its own
    nodes, where their packet would walk the nodes of all sixteen); in the order of their origins (bvh/ray_order.py)
    where that gains, for a hit-only query."""
    tree_arrays = tree.bounds, tree.order, tree.huge, tree.slots, tree.ref, tree.reach, tree.depth
    n = d.shape[0]
    apart = routes.coherent(n, ordered=hit_only) and ray_order.apart(
        o, ray_order.packet_spread(tree.bounds, tree.slots, ray_order.APART))
    if hit_only and apart:
        order = ray_order.origin_order(o)
        if ray_order.agree(d, order):
            o2, d2, lo2, hi2 = ray_order.in_order(o, d, lo, hi, order)
            answers = module.closest_bvh_hybrid(o2, d2, centers, radii, lo2, hi2, hit_only, *tree_arrays)
            return ray_order.put_back(*answers, order)
    packets = routes.coherent(n) and (hit_only or not apart)
    walk = module.closest_bvh_hybrid if packets else module.closest_bvh_walk
    return walk(o, d, centers, radii, lo, hi, hit_only, *tree_arrays)


def _route(module, o, d, centers, radii, t_min, t_max, hit_only, tree, camera, route):
    """(best_t in the kernel's working type, index, deferred, hit) by the route route.choose takes (``closest``)."""
    grid = None if camera is None else camera.grid
    taken = routes.choose(d.shape[0], centers.shape[0], shared=o.shape[0] == 1, tree=tree is not None,
                          cells=None if grid is None else grid.start.shape[0] - 1, route=route)
    if taken == routes.CELLS:
        flat = np.ascontiguousarray(d).reshape(-1)
        t, index, deferred, hit = module.closest_packets(o, flat, centers, radii, camera.table, t_min, t_max,
                                                         hit_only, numba.get_num_threads(), *grid)
        return t, index, deferred, hit if hit_only else None
    if taken == routes.GRID:
        return (*module.closest_grid(o, d, centers, radii, camera.table, t_min, t_max, hit_only, *grid), None)
    if taken == routes.BVH and o.shape[0] != 1:
        lo, hi = _working(module, t_min, t_max)
        t, index, deferred = _walked(module, o, d, centers, radii, lo, hi, hit_only, tree)
        if index.min(initial=0) <= WIDE_PENDING:  # one pass, rarely true (WIDE_PENDING is the least index left)
            wide = np.flatnonzero(index == WIDE_PENDING)  # rays the float32 step does not take: by float64 slabs
            finite_vectors("origins", o[wide])  # every ray it takes is valid (Scene._checks_in_walk)
            nonzero_directions(d[wide])
            wide_t, index[wide], deferred[wide] = module.closest_bvh_wide(
                o, d, centers, radii, lo, hi, hit_only, tree.bounds, tree.child, tree.ref, tree.order, tree.huge,
                tree.depth, wide)
            if t.size:  # a hit-only query's t is empty
                t[wide] = wide_t
        return t, index, deferred, None
    if taken == routes.BVH:
        return (*module.closest_bvh_shared(o, d, centers, radii, t_min, t_max, hit_only, tree.bounds, tree.child,
                                           tree.count, tree.order, tree.huge, tree.depth), None)
    if o.shape[0] != 1:
        loop = module.closest_own_origins
    else:
        loop = module.closest_ray_by_ray if taken == routes.BRUTE_FORCE else module.closest_sweep
    return (*loop(o, d, centers, radii, t_min, t_max, hit_only), None)
