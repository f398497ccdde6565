"""Named, seeded stress regimes: ray–sphere inputs that break ordinary code, with tilted random directions.

``generate(name, n, dtype, seed=0)`` returns ``Rays(origins, directions, centers, radii)`` of that dtype; the
same name, n, dtype and seed always give the same rays. Geometry is drawn in float64 and then rounded to the
dtype, so the stated parameters (heights, gaps, distances) are nominal: the exact ground truth
(``exact.exact_roots``) is always taken of the rounded floats. REGIMES live at human scales; RANGE_REGIMES
take ordinary scenes to the ends of the dtype's range (positions and directions scaled by powers of ten);
STRESS_REGIMES is both.
"""

import zlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


class Rays(NamedTuple):
    """One ray and one sphere per row: origins (N, 3), directions (N, 3), centers (N, 3), radii (N,)."""

    origins: np.ndarray
    directions: np.ndarray
    centers: np.ndarray
    radii: np.ndarray


@dataclass(frozen=True)
class Regime:
    """A named family of inputs; ``draw(rng, n, dtype)`` returns float64 geometry (o, d, c, r)."""

    name: str
    description: str
    draw: Callable


def _unit(rng, n):
    """n random unit vectors, uniform on the sphere (never axis-aligned in practice)."""
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _log_uniform(rng, low, high, n):
    """n values whose logarithm is uniform on [log low, log high]."""
    return np.exp(rng.uniform(np.log(low), np.log(high), n))


def _perpendicular(rng, axis):
    """A random unit vector perpendicular to each row of ``axis``."""
    v = np.cross(axis, _unit(rng, len(axis)))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _aim(rng, origins, centers, radii, gap):
    """Unit directions from origins whose lines pass at distance gap·r from the centres (gap < ‖c − o‖/r)."""
    to_center = centers - origins
    length = np.linalg.norm(to_center, axis=1)
    g = gap * radii
    offset = g * length / np.sqrt(length**2 - g**2)  # aim at c + offset·u⊥ so the line's distance to c is g
    target = centers + offset[:, None] * _perpendicular(rng, to_center / length[:, None])
    d = target - origins
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def _scene(rng, n, distance_low, distance_high):
    """Ordinary spheres (c in a 20-unit box, r in [0.5, 3]) seen from distance·r, aimed within 1.3 r."""
    centers = rng.uniform(-10, 10, (n, 3))
    radii = rng.uniform(0.5, 3, n)
    origins = centers + (rng.uniform(distance_low, distance_high, n) * radii)[:, None] * _unit(rng, n)
    return origins, _aim(rng, origins, centers, radii, rng.uniform(0, 1.3, n)), centers, radii


def _ordinary(rng, n, dtype):
    return _scene(rng, n, 1.5, 20)


def _far_small(rng, n, dtype):
    ratio = (1e2, 1e5) if dtype == np.float32 else (1e6, 1e8)
    radii = _log_uniform(rng, 0.1, 10, n)
    origins = rng.uniform(-1, 1, (n, 3))
    centers = origins + (_log_uniform(rng, *ratio, n) * radii)[:, None] * _unit(rng, n)
    return origins, _aim(rng, origins, centers, radii, rng.uniform(0, 1.3, n)), centers, radii


def _ground_plane(rng, n, dtype):
    radii = _log_uniform(rng, 1e3, 6.4e6, n)
    height = _log_uniform(rng, 1e-2, 1, n)
    up = _unit(rng, n)
    origins = rng.uniform(-1, 1, (n, 3))
    centers = origins - (radii + height)[:, None] * up
    below = np.radians(rng.uniform(-5, 90, n))  # angle below the horizon; a few look slightly up
    directions = -np.sin(below)[:, None] * up + np.cos(below)[:, None] * _perpendicular(rng, up)
    return origins, directions, centers, radii


def _grazing(rng, n, dtype):
    radii = _log_uniform(rng, 0.1, 10, n)
    centers = rng.uniform(-10, 10, (n, 3))
    origins = centers + (rng.uniform(2, 50, n) * radii)[:, None] * _unit(rng, n)
    gap = 1 + rng.choice((-1, 1), n) * _log_uniform(rng, 1e-7, 1e-1, n)
    return origins, _aim(rng, origins, centers, radii, gap), centers, radii


def _large_coordinates(rng, n, dtype):
    origins, directions, centers, radii = _scene(rng, n, 1.5, 20)
    offset = (rng.uniform(0.5, 2, n) * 1e6)[:, None] * _unit(rng, n)
    return origins + offset, directions, centers + offset, radii


def _tiny_spheres(rng, n, dtype):
    radii = _log_uniform(rng, 1e-3, 1e-2, n)
    origins = rng.uniform(-10, 10, (n, 3))
    centers = origins + rng.uniform(1, 10, n)[:, None] * _unit(rng, n)
    return origins, _aim(rng, origins, centers, radii, rng.uniform(0, 1.3, n)), centers, radii


def _inside(rng, n, dtype):
    centers = rng.uniform(-10, 10, (n, 3))
    radii = rng.uniform(0.5, 3, n)
    origins = centers + (rng.uniform(0, 0.99, n) * radii)[:, None] * _unit(rng, n)
    return origins, _unit(rng, n), centers, radii


def _b_zero(rng, n, dtype):
    # Small integers times powers of two: o − c = f and d = f × w are exact, so (o − c)·d is exactly 0.
    f = rng.integers(-64, 65, (n, 3)).astype(float)
    f[np.all(f == 0, axis=1)] = (1.0, 2.0, 3.0)
    w = rng.integers(-64, 65, (n, 3)).astype(float)
    d = np.cross(f, w)
    d[np.all(d == 0, axis=1)] = np.cross(f, (1.0, -3.0, 7.0))[np.all(d == 0, axis=1)]
    d[np.all(d == 0, axis=1)] = np.cross(f, (5.0, 1.0, -2.0))[np.all(d == 0, axis=1)]
    f *= np.ldexp(1.0, rng.integers(-4, 5, n))[:, None]
    d *= np.ldexp(1.0, rng.integers(-8, 1, n))[:, None]
    centers = rng.integers(-1000, 1001, (n, 3)) / 16.0
    radii = np.linalg.norm(f, axis=1) * rng.uniform(0.5, 2, n)  # hit exactly when the origin is inside
    return centers + f, d, centers, radii


def _unnormalised(rng, n, dtype):
    origins, directions, centers, radii = _scene(rng, n, 1.5, 20)
    return origins, directions * _log_uniform(rng, 1e-3, 1e3, n)[:, None], centers, radii


def _secondary(rng, n, dtype):
    centers = rng.uniform(-10, 10, (n, 3))
    radii = _log_uniform(rng, 0.1, 1e3, n)
    origins = centers + radii[:, None] * _unit(rng, n)  # on the surface, up to rounding
    return origins, _unit(rng, n), centers, radii


REGIMES = {regime.name: regime for regime in (
    Regime("ordinary", "spheres r 0.5–3 seen from 1.5–20 r, aimed within 1.3 r", _ordinary),
    Regime("far_small", "small far sphere: distance/radius 1e2–1e5 (float32), 1e6–1e8 (float64)", _far_small),
    Regime("ground_plane", "huge sphere R 1e3–6.4e6 as a ground plane, origin 1e-2–1 above it", _ground_plane),
    Regime("grazing", "centre-to-line distance within 1e-7–1e-1 (relative) of r, either side", _grazing),
    Regime("large_coordinates", "ordinary scene offset by ~1e6 in every coordinate", _large_coordinates),
    Regime("tiny_spheres", "r 1e-3–1e-2 at distance 1–10", _tiny_spheres),
    Regime("inside", "origin inside the sphere (up to 0.99 r from the centre)", _inside),
    Regime("b_zero", "ray exactly perpendicular to o − c: b = 0 (sign(0) matters)", _b_zero),
    Regime("unnormalised", "ordinary scene, ‖d‖ from 1e-3 to 1e3", _unnormalised),
    Regime("secondary", "secondary rays leaving the surface (one root ≈ 0), r 0.1–1e3", _secondary),
)}


# Decimal exponents of the scales per dtype: huge and tiny positions, subnormal directions (whose largest
# component stays above the smallest subnormal, so that no direction rounds to zero).
SCALES = {np.float32: {"huge": (10, 36), "tiny": (-36, -10), "subnormal": (-43, -39), "near_max": 38.2},
          np.float64: {"huge": (100, 305), "tiny": (-305, -100), "subnormal": (-318, -309), "near_max": 308.2}}


def _scaled(position, direction):
    """A regime: the ordinary scene with positions (o, c, r) times P and directions times D, where position and
    direction name how P and D are drawn: "huge", "tiny", "subnormal" (decimal exponents uniform in SCALES),
    "unit" (1), "same" (D = P) or "inverse" (D = 1/P)."""
    def draw(rng, n, dtype):
        origins, directions, centers, radii = _scene(rng, n, 1.5, 20)
        exponent = {"unit": np.zeros(n)}
        for kind in ("huge", "tiny", "subnormal"):
            exponent[kind] = rng.uniform(*SCALES[dtype][kind], n)
        p = exponent[position]
        exponent.update(same=p, inverse=-p)
        P, D = 10.0 ** p, 10.0 ** exponent[direction]
        return origins * P[:, None], directions * D[:, None], centers * P[:, None], radii * P
    return draw


def _near_max(rng, n, dtype):
    """Spheres at up to ~max in every coordinate with the origin across zero from them, seen from 1.5–4 radii:
    o − c passes max in many rays, and roots do."""
    centers = rng.choice((-1, 1), (n, 3)) * rng.uniform(0.2, 1, (n, 3))
    origins = -centers * rng.uniform(0.5, 1, (n, 1))
    radii = np.minimum(np.linalg.norm(origins - centers, axis=1) / rng.uniform(1.5, 4, n), 1)
    directions = _aim(rng, origins, centers, radii, rng.uniform(0, 1.3, n))
    scale = 10.0 ** SCALES[dtype]["near_max"]
    return origins * scale, directions, centers * scale, radii * scale


RANGE_REGIMES = {regime.name: regime for regime in (
    Regime("huge_unit", "ordinary scene at 1e100–1e305 (float32: 1e10–1e36), unit directions", _scaled("huge", "unit")),
    Regime("huge_same", "scene and directions both at 1e100–1e305 (1e10–1e36): t of order 1", _scaled("huge", "same")),
    Regime("huge_inverse", "scene at 1e100–1e305 (1e10–1e36), directions at its inverse: roots overflow",
           _scaled("huge", "inverse")),
    Regime("tiny_unit", "ordinary scene at 1e-305–1e-100 (float32: 1e-36–1e-10), unit directions",
           _scaled("tiny", "unit")),
    Regime("tiny_same", "scene and directions both at 1e-305–1e-100 (1e-36–1e-10): t of order 1",
           _scaled("tiny", "same")),
    Regime("tiny_inverse", "scene at 1e-305–1e-100 (1e-36–1e-10), directions at its inverse: roots underflow",
           _scaled("tiny", "inverse")),
    Regime("subnormal_direction", "ordinary scene, directions at 1e-318–1e-309 (float32: 1e-43–1e-39): roots "
           "overflow", _scaled("unit", "subnormal")),
    Regime("near_max", "spheres at up to ~max across zero from the origin (o − c overflows), unit directions",
           _near_max),
)}
STRESS_REGIMES = {**REGIMES, **RANGE_REGIMES}


def generate(name, n, dtype=np.float64, seed=0):
    """n rays of the named regime (any of STRESS_REGIMES) in dtype (float32 or float64), reproducible from
    (name, n, dtype, seed)."""
    if name not in STRESS_REGIMES:
        raise ValueError(f"name: expected one of {', '.join(STRESS_REGIMES)}, got {name!r}")
    dtype = np.dtype(dtype)
    if dtype not in (np.float32, np.float64):
        raise TypeError(f"dtype: expected float32 or float64, got {dtype}")
    if int(n) != n or n < 1:
        raise ValueError(f"n: expected a positive integer, got {n!r}")
    rng = np.random.default_rng([seed, zlib.crc32(name.encode()), dtype.itemsize])
    arrays = STRESS_REGIMES[name].draw(rng, int(n), dtype.type)
    return Rays(*(np.ascontiguousarray(a, dtype=dtype) for a in arrays))
