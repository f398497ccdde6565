"""Self-hits and lost far sides of rays spawned from hits, per stress regime and dtype, decided in exact arithmetic.

From each regime's hits (the camera rays' closest hits on their own spheres) rays leave outward (a hemisphere
about the normal, grazing ones included) and inward (the same, reversed); which side a ray leaves by is spawn's
rule (fl(d·n) > 0: outward), so a grazing ray counts on the side spawn chose. An outward ray *self-hits* where its
origin's line meets the sphere it leaves at a t ≥ 0; an inward ray *loses the far side* where its origin is not
strictly inside (the first root it would meet is then the near side, or none). Origins: ``spawn`` (Scene.spawn),
``bare point`` (the hit point itself) and ``epsilon`` (the point moved EPSILON along the normal); offsets of
spawn in ULPs of the scale at the point, the largest of |o|, |p| and |c| + r.
"""

import numpy as np

from ..scene import Scene
from ..scene.spawn import hit_offsets, sides
from .exact import exact_roots
from .regimes import STRESS_REGIMES, generate

EPSILON = 1e-4  # the fixed offset along the normal a renderer might take (Ray Tracing in One Weekend: t_min 0.001)
GRAZING = (0.0, 2.0**-30, 2.0**-12)  # normal components of the grazing directions drawn (the rest: a hemisphere)
STRATEGIES = ("spawn", "bare point", "epsilon")
MITSUBA = "mitsuba spawn_ray"  # a strategy where Mitsuba 3 is installed, float32 only (its pip wheel's type)
UNCLEAR = 2.0**-18  # |d·n| below which a float32 dot product may give the other side: not counted for Mitsuba


def leaving(normals, rng):
    """Unit directions with d·n ≥ 0 per row: a third grazing (n-components GRAZING), the rest uniform about n."""
    n = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    v = rng.normal(size=n.shape)
    tangent = v - np.sum(v * n, axis=1, keepdims=True) * n
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    d = np.where(np.sum(v * n, axis=1, keepdims=True) < 0, -v, v)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    grazing = rng.integers(0, 3 * len(GRAZING), len(n))
    lift = np.array(GRAZING)[np.minimum(grazing, len(GRAZING) - 1)]
    return np.where((grazing < len(GRAZING))[:, None], tangent + lift[:, None] * n, d)


def regime_hits(name, n, dtype, seed=0):
    """(scene, hits, camera origins, refused) of a regime's rays: the hits on the ray's own sphere within spawn's
    domain kept; refused counts those outside it (a point not finite, or a sphere not wider than its error)."""
    rays = generate(name, n, dtype, seed)
    with np.errstate(over="ignore", invalid="ignore"):  # the range regimes' boxes pass float32's range
        scene = Scene(rays.centers, rays.radii)
    hits = scene.intersect(rays.origins, rays.directions, need=("t", "index", "point", "normal", "point_error"),
                           route="brute force")
    own = hits.index == np.arange(n)
    _, delta = hit_offsets(hits.point, hits.index, hits.point_error, scene.centers, scene.radii)
    kept = own & np.isfinite(delta)
    return scene, type(hits)(*(None if f is None else f[kept] for f in hits)), rays.origins[kept], int(
        (own & ~kept).sum())


def _origins(strategy, scene, hits, directions):
    """The origins a strategy gives for rays leaving hits along directions."""
    if strategy == "spawn":
        return scene.spawn(hits, directions)
    if strategy == "bare point":
        return hits.point
    if strategy == MITSUBA:
        from .mitsuba_peer import spawn_origins

        return spawn_origins(hits.point, hits.normal, directions)
    side = np.where(np.sum(directions.astype(np.float64) * hits.normal, axis=1) > 0, 1.0, -1.0)
    return (hits.point + (EPSILON * side)[:, None] * hits.normal).astype(hits.point.dtype)


def failures(origins, directions, centers, radii, outward):
    """(self-hits, lost far sides) per ray: an outward ray (``outward``: fl(d·n) > 0, spawn.sides) that meets its
    sphere at t ≥ 0; an inward one whose origin is not strictly inside."""
    exact = exact_roots(origins, directions, centers, radii, dtype=np.float64)
    meets = (exact.discriminant_sign >= 0) & (exact.far_sign >= 0)
    inside = (exact.near_sign < 0) & (exact.far_sign > 0)
    return outward & meets, ~outward & ~inside


def offset_ulps(origins, points, camera_origins, centers, radii):
    """max_k |o′_k − p_k| per ray in ULPs of the scale max(‖o‖∞, ‖p‖∞, ‖c‖∞ + r) in the points' dtype."""
    dtype = points.dtype
    scale = np.max(np.abs(np.column_stack([camera_origins, points])), axis=1)
    scale = np.maximum(scale, np.max(np.abs(centers.astype(np.float64)), axis=1) + radii)
    ulp = np.spacing(scale.astype(dtype)).astype(np.float64)
    return np.max(np.abs(origins.astype(np.float64) - points.astype(np.float64)), axis=1) / ulp


def spawn_rows(n=200, dtypes=("float32", "float64"), regimes=tuple(STRESS_REGIMES), seed=0, mitsuba=False):
    """A row per regime × dtype × strategy: hits, hits refused (outside spawn's domain; the same for every
    strategy), self-hits, lost far sides and (spawn) the largest offset in ULPs where t is a normal float (a
    subnormal t is itself off by more); with ``mitsuba``, Mitsuba 3's spawn_ray on the float32 hits too."""
    rows = []
    for dtype in dtypes:
        for name in regimes:
            scene, hits, camera_origins, refused = regime_hits(name, n, dtype, seed)
            rng = np.random.default_rng(seed)
            out = leaving(hits.normal.astype(np.float64), rng).astype(dtype)
            index = hits.index
            centers, radii = scene.centers[index], scene.radii[index]
            normal_t = np.abs(hits.t) >= np.finfo(dtype).tiny
            for strategy in (*STRATEGIES, MITSUBA) if mitsuba and dtype == "float32" else STRATEGIES:
                row = {"regime": name, "dtype": dtype, "strategy": strategy, "hits": int(len(index)),
                       "refused": refused, "self_hits": 0, "lost_far_sides": 0}
                clear = np.abs(np.sum(out.astype(np.float64) * hits.normal, axis=1)) > UNCLEAR
                for d in (out, -out) if len(index) else ():
                    o = _origins(strategy, scene, hits, d)
                    self_hits, lost = failures(o, d, centers, radii, sides(d, hits.normal) > 0)
                    if strategy == MITSUBA:  # its side is its own float32 d·n's: count where that cannot differ
                        self_hits, lost = self_hits & clear, lost & clear
                    row["self_hits"] += int(self_hits.sum())
                    row["lost_far_sides"] += int(lost.sum())
                    if strategy == "spawn" and normal_t.any():
                        ulps = offset_ulps(o[normal_t], hits.point[normal_t], camera_origins[normal_t],
                                           centers[normal_t], radii[normal_t])
                        row["max_offset_ulps"] = max(row.get("max_offset_ulps", 0.0), float(ulps.max()))
                rows.append(row)
    return rows
