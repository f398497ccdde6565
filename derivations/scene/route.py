"""The route of a closest-hit query: every threshold that picks one, and ``choose``, the one place that decides.

Routes: BRUTE_FORCE (from a shared origin, ray by ray over every sphere), SWEEP (blocks of rays over every
sphere; rays with an origin each always sweep), BVH (through the scene's tree), GRID (through a grid over a
camera's directions, ray by ray) and CELLS (through that grid, cell by cell). Every route gives the same hits;
a route forced where the query cannot take it (a grid for rays with an origin each, say) gives way to the next
that it can, in that order: CELLS, GRID, BVH, then brute force.
"""

BRUTE_FORCE, SWEEP, BVH, GRID, CELLS = ROUTES = ("brute force", "sweep", "bvh", "grid", "cells")

BVH_FROM = 64  # spheres from which a scene builds a bounding-volume hierarchy (fewer: brute force is faster)
GRID_FROM = 8  # spheres from which a camera's query may take a direction grid,
GRID_PAIRS = 1 << 22  # and from this many rays × spheres, as may its tree; fewer sweep (``small``): a few ms at
# most, by a kernel that compiles in seconds on a fresh machine where a grid's or a tree's take tens
GRID_RAYS_FROM = 1024  # rays from which a query may take a grid: its O(M) build is paid once per camera,
SPHERES_PER_RAY = 8  # and at most this many spheres per ray
SWEEP_FROM = 2  # spheres from which a shared origin's query sweeps (one sphere: ray by ray is faster)
PACKET_FROM = 8  # rays per cell on average from which a query through a grid goes cell by cell
LAZY_FROM = 4  # spheres per ray of a grid query from which its table rows are made where a ray needs them
ROWS_PER_PACKET = 4  # about the spheres a BVH packet tests: a scene with more per packet of a query makes the
# rows of its sphere table where they are used, not all of them first
COHERENT_FROM = 1 << 15  # rays with an origin each from which a query through the tree walks its rays in
# packets (bvh/hybrid.py): a kernel of its own, whose compile (16-20 s on a fresh machine) a small query skips
ORDERED_FROM = 1 << 14  # hit-only rays from which a query that bvh/ray_order.py reorders takes the packets too:
# sorted by origin, shadow rays at 4096 spheres save about 50 ns each, so 2^14 save what 2^15 camera bounces do


def _known(route):
    """route, a ValueError unless it is None or one of ROUTES."""
    if route is not None and route not in ROUTES:
        raise ValueError(f"route: expected one of {', '.join(ROUTES)} or None, got {route!r}")
    return route


def builds_tree(spheres, route=None):
    """Whether a scene of ``spheres`` spheres has a tree for its queries to take (from BVH_FROM), or a query forced
    to BVH needs one."""
    return spheres >= BVH_FROM or _known(route) == BVH


def grid_declines(rays, spheres):
    """Whether a query is too small for a grid: fewer than GRID_RAYS_FROM rays or one per SPHERES_PER_RAY
    spheres."""
    return rays < max(GRID_RAYS_FROM, spheres / SPHERES_PER_RAY)


def small(rays, spheres, shared):
    """Whether a query from one origin is small enough to sweep, tree or not: fewer than GRID_PAIRS rays ×
    spheres."""
    return shared and rays * spheres < GRID_PAIRS


def tries_grid(rays, spheres, *, shared, robust, t_min, route=None):
    """Whether a query tries a direction grid (one origin, robust, t_min ≥ 0): from GRID_FROM spheres, not
    ``small`` and not ``grid_declines``; forced to GRID or CELLS, whatever its size."""
    if not (shared and robust and t_min >= 0):
        return False
    if _known(route) is not None:
        return route in (GRID, CELLS)
    return spheres >= GRID_FROM and not small(rays, spheres, shared) and not grid_declines(rays, spheres)


def lazy_table(rays, spheres):
    """Whether a grid query makes its sphere table's rows where a ray needs them: LAZY_FROM spheres per ray."""
    return spheres >= LAZY_FROM * rays


def choose(rays, spheres, *, shared, tree=False, cells=None, route=None):
    """The route of a query of ``rays`` rays on ``spheres`` spheres, from one origin (``shared``) or one each,
    with a tree or not, through a grid of ``cells`` cells (None: none was built): CELLS from PACKET_FROM rays per
    cell with a whole sphere table, else GRID; else BVH, unless ``small``; else SWEEP, or BRUTE_FORCE on fewer than
    SWEEP_FROM spheres from one origin. ``route`` forces one where the query can take it (see the module)."""
    forced = _known(route) is not None
    if cells is not None and (not forced or route in (GRID, CELLS)):
        whole = not lazy_table(rays, spheres)
        if whole and (route == CELLS if forced else rays >= PACKET_FROM * cells):
            return CELLS
        return GRID
    if tree and (route in (BVH, GRID, CELLS) if forced else not small(rays, spheres, shared)):
        return BVH
    if not shared:
        return SWEEP
    if forced:
        return BRUTE_FORCE if route == BRUTE_FORCE else SWEEP
    return BRUTE_FORCE if spheres < SWEEP_FROM else SWEEP


def bounds_in_loop(rays, spheres, *, tree, route=None):
    """Whether a query of rays with an origin each reads a t_min, t_max per ray in its loop: where ``choose`` takes
    BVH for it (the tree walked ray by ray, bvh/walk.py); else ray_bounds.per_ray answers them by scalar queries."""
    return choose(rays, spheres, shared=False, tree=tree, route=route) == BVH


def coherent(rays, ordered=False):
    """Whether a query of ``rays`` rays with an origin each, through the tree, walks them in packets (bvh/hybrid.py):
    from COHERENT_FROM rays, or from ORDERED_FROM where (``ordered``) it is hit-only and takes them in its origins'
    order (bvh/ray_order.py)."""
    return rays >= (ORDERED_FROM if ordered else COHERENT_FROM)
