"""Secondary rays on the One-Weekend-like scene: a diffuse bounce (closest hit) and a shadow ray toward a point light
(hit-only, t_max at the light) from each camera ray's hit, spawned by ``Scene.spawn`` and ``spawn_to``; ours
beside Mitsuba 3 on the same rays, ns per ray, each contender timed in blocks of its own."""

from functools import partial

import numpy as np

from . import mitsuba_peer, weekend
from .timing import block_rounds, paired_ratio

LIGHT = np.array([4.0, 12.0, 8.0])  # the point light of the shadow rays, above the scene
RATIOS = {query: f"{query} rays, One Weekend: ours / mitsuba 3 (throughput)" for query in ("bounce", "shadow")}


def diffuse(normals, rng):
    """Lambertian bounce directions n + a random unit vector (Ray Tracing in One Weekend), never zero."""
    v = rng.normal(size=normals.shape)
    d = normals + v / np.linalg.norm(v, axis=1, keepdims=True)
    return np.where(np.linalg.norm(d, axis=1, keepdims=True) > 1e-6, d, normals)


def secondary_rays(width, seed=0):
    """(scene, bounce (origins, directions), shadow (origins, directions, t_max)) from the camera's hits, float32."""
    from ..scene import Scene

    centers, radii = (x.astype(np.float32) for x in weekend.spheres())
    origin, directions = weekend.camera(width)
    scene = Scene(centers, radii)
    hits = scene.intersect(origin, directions, need=("index", "point", "normal", "point_error"))
    kept = hits.index >= 0
    hits = type(hits)(*(None if f is None else f[kept] for f in hits))
    bounce = diffuse(hits.normal.astype(np.float64), np.random.default_rng(seed)).astype(np.float32)
    return scene, (scene.spawn(hits, bounce), bounce), scene.spawn_to(hits, LIGHT)


def bounce_and_shadow(width, repeats, rounds, progress, mitsuba_missing):
    """ns/ray of ours and (where installed) Mitsuba's bounce and shadow queries, and ours / Mitsuba per query."""
    scene, (o, d), (so, sd, t_max) = secondary_rays(width)
    functions = {"ours bounce": partial(scene.intersect, o, d),
                 "ours shadow": partial(scene.intersect, so, sd, need="hit", t_max=t_max)}
    if mitsuba_missing is None:
        functions["mitsuba 3 llvm bounce"] = mitsuba_peer.closest_hit_timer(o, d, scene.centers, scene.radii)
        functions["mitsuba 3 llvm shadow"] = mitsuba_peer.shadow_timer(so, sd, t_max, scene.centers, scene.radii)
    times = block_rounds(functions, repeats, lambda what: progress(f"secondary rays: {what}"), rounds=rounds)
    rays = len(d)
    row = {"rays": rays, "rounds": times,
           "ns_per_ray": {name: min(values) / rays * 1e9 for name, values in times.items()}}
    if mitsuba_missing is None:
        row["ours_vs_mitsuba"] = {query: paired_ratio(times[f"mitsuba 3 llvm {query}"], times[f"ours {query}"])
                                  for query in ("bounce", "shadow")}
    return row


def ratios(row):
    """The bench's ratios of a ``bounce_and_shadow`` row (>1: ours faster), where Mitsuba ran."""
    return {RATIOS[query]: value for query, value in row.get("ours_vs_mitsuba", {}).items()}
