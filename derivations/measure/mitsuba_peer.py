"""Mitsuba 3's sphere as an optional peer: its first-hit distance on our rays, and its closest-hit throughput.

Mitsuba reports one distance per ray, the first root ≥ 0, so it is compared on that (``metrics.first_hit``).
The pip wheel carries float32 variants only: ``scalar_rgb`` (one ray at a time, used for accuracy, one sphere
per ray) and ``llvm_ad_rgb`` (JIT-vectorised, used for throughput).
"""

import functools

import numpy as np

ACCURACY_VARIANT = "scalar_rgb"
SPEED_VARIANT = "llvm_ad_rgb"


def unavailable():
    """None when Mitsuba 3 can be imported with both variants, else the reason it is skipped."""
    try:
        import mitsuba
    except ImportError:
        return "mitsuba is not installed (pip install mitsuba): Mitsuba 3 peer skipped"
    missing = [v for v in (ACCURACY_VARIANT, SPEED_VARIANT) if v not in mitsuba.variants()]
    if missing:
        return f"mitsuba {mitsuba.__version__} lacks the variants {', '.join(missing)}: Mitsuba 3 peer skipped"
    return None


def version():
    """The installed Mitsuba version string."""
    import mitsuba

    return mitsuba.__version__


def first_hit_distances(origins, directions, centers, radii):
    """Mitsuba's first-hit distance for each ray against its own sphere (float32, ``scalar_rgb``); inf on a miss."""
    import mitsuba as mi

    mi.set_variant(ACCURACY_VARIANT)
    out = np.empty(len(radii), dtype=np.float32)
    for i, (o, d, c, r) in enumerate(zip(origins.tolist(), directions.tolist(), centers.tolist(), radii.tolist())):
        sphere = mi.load_dict({"type": "sphere", "center": c, "radius": r})
        out[i] = sphere.ray_intersect_preliminary(mi.Ray3f(o, d)).t
    return out


def _scene(centers, radii):
    """The ``llvm_ad_rgb`` scene of these spheres, built once per process for the same float32 centers and radii (a
    scene of 65 536 spheres takes Mitsuba 5–8 s to load)."""
    import mitsuba as mi

    mi.set_variant(SPEED_VARIANT)
    c, r = (np.ascontiguousarray(a, dtype=np.float32) for a in (centers, radii))
    return _loaded(c.tobytes(), r.tobytes())


@functools.lru_cache(maxsize=4)
def _loaded(centers_bytes, radii_bytes):
    """The Mitsuba scene of the spheres whose float32 centers and radii are these bytes."""
    import mitsuba as mi

    centers = np.frombuffer(centers_bytes, dtype=np.float32).reshape(-1, 3)
    radii = np.frombuffer(radii_bytes, dtype=np.float32)
    return mi.load_dict({"type": "scene", **{f"s{j}": {"type": "sphere", "center": c, "radius": r}
                                             for j, (c, r) in enumerate(zip(centers.tolist(), radii.tolist()))}})


def closest_hit_timer(origin, directions, centers, radii):
    """A function that runs one closest-hit query of all rays from ``origin`` on a Mitsuba scene of the spheres."""
    import drjit as dr
    import mitsuba as mi

    scene = _scene(centers, radii)
    d = directions.astype(np.float32)
    o = np.broadcast_to(np.asarray(origin, dtype=np.float32), d.shape)
    ray = mi.Ray3f(mi.Point3f(*(np.ascontiguousarray(o[:, k]) for k in range(3))),
                   mi.Vector3f(*(np.ascontiguousarray(d[:, k]) for k in range(3))))

    def query():
        t = scene.ray_intersect_preliminary(ray).t
        dr.eval(t)
        return np.asarray(t)

    return query


def shadow_timer(origins, directions, t_max, centers, radii):
    """A function that runs one hit-only query (``Scene.ray_test``) of rays with their own maxt on the spheres."""
    import drjit as dr
    import mitsuba as mi

    scene = _scene(centers, radii)
    o, d = origins.astype(np.float32), directions.astype(np.float32)
    ray = mi.Ray3f(mi.Point3f(*(np.ascontiguousarray(o[:, k]) for k in range(3))),
                   mi.Vector3f(*(np.ascontiguousarray(d[:, k]) for k in range(3))))
    ray.maxt = mi.Float(np.ascontiguousarray(t_max, dtype=np.float32))

    def query():
        hit = scene.ray_test(ray)
        dr.eval(hit)
        return np.asarray(hit)

    return query


def spawn_origins(points, normals, directions):
    """Mitsuba's ``Interaction.spawn_ray(d).o`` for each float32 point, normal and direction (``llvm_ad_rgb``)."""
    import drjit as dr
    import mitsuba as mi

    mi.set_variant(SPEED_VARIANT)
    columns = [[np.ascontiguousarray(a[:, k], dtype=np.float32) for k in range(3)]
               for a in (points, normals, directions)]
    si = dr.zeros(mi.SurfaceInteraction3f, len(points))
    si.p, si.n = mi.Point3f(*columns[0]), mi.Normal3f(*columns[1])
    return np.array(si.spawn_ray(mi.Vector3f(*columns[2])).o).T.astype(np.float32)
