"""Secondary rays: a diffuse bounce (closest hit) and a shadow ray toward a point light (hit-only, t_max at the light)
from each camera ray's hit, spawned by ``Scene.spawn`` and ``spawn_to``, on the One-Weekend-like scene and on
spheres on a camera's frustum; ours beside Mitsuba 3 on the same rays, ns per ray, each contender timed in blocks of
its own."""

from functools import partial

import numpy as np

from . import frustum, mitsuba_peer, weekend
from .timing import block_rounds, paired_ratio

LIGHT = np.array([4.0, 12.0, 8.0])  # the point light of the One-Weekend scene's shadow rays, above it
WEEKEND = "One Weekend"
QUERIES = ("bounce", "shadow")
TARGET_SCENES = (WEEKEND, "M=4096", "M=65536")  # the scenes whose ratios to Mitsuba have a target


def ratio_name(query, scene):
    """The bench's name of ours / Mitsuba for ``query`` rays on ``scene``."""
    return f"{query} rays, {scene}: ours / mitsuba 3 (throughput)"


RATIOS = [ratio_name(query, scene) for scene in TARGET_SCENES for query in QUERIES]


def diffuse(normals, rng):
    """Lambertian bounce directions n + a random unit vector (Ray Tracing in One Weekend), never zero."""
    v = rng.normal(size=normals.shape)
    d = normals + v / np.linalg.norm(v, axis=1, keepdims=True)
    return np.where(np.linalg.norm(d, axis=1, keepdims=True) > 1e-6, d, normals)


def weekend_scene(width):
    """(centers, radii, origin, directions, light) of the One-Weekend-like scene and camera, float32."""
    centers, radii = (x.astype(np.float32) for x in weekend.spheres())
    origin, directions = weekend.camera(width)
    return centers, radii, origin, directions, LIGHT


def frustum_scene(rays, spheres):
    """(centers, radii, origin, directions, light) of ``spheres`` spheres on a camera's frustum, float32."""
    origin, directions, centers, radii = frustum.camera(rays, spheres, np.float32)
    return centers, radii, origin, directions, frustum.light(origin, directions, centers)


def secondary_rays(centers, radii, origin, directions, light, seed=0):
    """(scene, bounce (origins, directions), shadow (origins, directions, t_max)) from the camera's hits, float32."""
    from ..scene import Scene

    scene = Scene(centers, radii)
    hits = scene.intersect(origin, directions, need=("index", "point", "normal", "point_error"))
    kept = hits.index >= 0
    hits = type(hits)(*(None if f is None else f[kept] for f in hits))
    bounce = diffuse(hits.normal.astype(np.float64), np.random.default_rng(seed)).astype(np.float32)
    return scene, (scene.spawn(hits, bounce), bounce), scene.spawn_to(hits, light)


def bounce_and_shadow(name, arrays, repeats, rounds, progress, mitsuba_missing):
    """The row of scene ``name`` (``arrays`` as ``weekend_scene`` gives them): ns/ray of ours and (where installed)
    Mitsuba's bounce and shadow queries, and ours / Mitsuba per query."""
    scene, (o, d), (so, sd, t_max) = secondary_rays(*arrays)
    functions = {"ours bounce": partial(scene.intersect, o, d),
                 "ours shadow": partial(scene.intersect, so, sd, need="hit", t_max=t_max)}
    if mitsuba_missing is None:
        functions["mitsuba 3 llvm bounce"] = mitsuba_peer.closest_hit_timer(o, d, scene.centers, scene.radii)
        functions["mitsuba 3 llvm shadow"] = mitsuba_peer.shadow_timer(so, sd, t_max, scene.centers, scene.radii)
    times = block_rounds(functions, repeats, lambda what: progress(f"secondary rays, {name}: {what}"), rounds=rounds)
    row = {"scene": name, "spheres": len(scene.radii), "rays": len(d), "rounds": times,
           "ns_per_ray": {key: min(values) / len(d) * 1e9 for key, values in times.items()}}
    if mitsuba_missing is None:
        row["ours_vs_mitsuba"] = {query: paired_ratio(times[f"mitsuba 3 llvm {query}"], times[f"ours {query}"])
                                  for query in QUERIES}
    return row


def rows(config, progress, mitsuba_missing):
    """The rows of the One-Weekend scene (config.weekend_width) and of each of config.secondary_spheres spheres on a
    frustum (config.secondary_rays camera rays)."""
    scenes = {WEEKEND: partial(weekend_scene, config.weekend_width),
              **{f"M={m}": partial(frustum_scene, config.secondary_rays, m) for m in config.secondary_spheres}}
    return [bounce_and_shadow(name, make(), config.repeats, config.rounds, progress, mitsuba_missing)
            for name, make in scenes.items()]


def ratios(rows_):
    """The bench's ratios of ``rows`` (>1: ours faster), where Mitsuba ran."""
    return {ratio_name(query, row["scene"]): value for row in rows_
            for query, value in row.get("ours_vs_mitsuba", {}).items()}
