"""Spawning rays from hits: ``point_error``, a proven per-component bound on |point − exact point|, and ``spawn``,
the hit point moved along its normal by a proven radial bound, so that a ray leaving outward never meets its sphere
again and one leaving inward starts strictly inside it (docs/design.md, "Spawning rays from hits").

Every bound is computed in float64 from the query's floats, then enlarged by SLACK for its own roundings.
"""

import numpy as np

SLACK = 1.0 + 2.0**-40  # enlarges a float64 bound past the roundings of the few operations that computed it
DOT_ERROR = 4.1 * 2.0**-53  # |fl(d·n) − d·n| / (‖d‖‖n‖): d scaled by its largest component, a float64 dot
NORMAL_ERROR = 2.2  # angle between n = fl(fl(p − c)/r) and p − c, in units of u
ROUNDING = 3.0  # |o′ₖ − (pₖ ± δ nₖ)| / (u |o′ₖ|): rounded to nearest, then one step away from the surface
DOMAIN = 0.25  # spawn is proved where ρ, δ and Q ≤ DOMAIN·r: a sphere many ULPs across, an inward move short of c


def unit_roundoff(dtype):
    """u of the query's dtype: 2⁻²⁴ for float32, 2⁻⁵³ for float64."""
    return float(np.finfo(dtype).eps) / 2


def tiny(dtype):
    """The smallest positive subnormal of dtype, as float64."""
    return float(np.finfo(dtype).smallest_subnormal)


def point_error(o, d, t, point, dtype):
    """e ≥ |point − (o + t* d)| per component, t* the exact root: rows of (N, 3), inf where the point is not finite.

    point = fl(o + fl(t d)) in dtype and robust's t = fl(t̃) with |t̃ − t*| ≤ τ|t*| (τ ≤ u/2), so that
    |t − t*| ≤ 2u|t|; each rounding costs u of its result's magnitude, an underflow the dtype's smallest subnormal.
    """
    u, zeta = unit_roundoff(dtype), tiny(dtype)
    d64, t64 = np.asarray(d, np.float64), np.asarray(t, np.float64)[:, None]
    subnormal_t = np.abs(t64) < np.finfo(dtype).tiny  # then t is off by up to a subnormal, absolutely
    with np.errstate(invalid="ignore", over="ignore"):
        m = np.abs(t64 * d64)  # |t d_k|: fl(t d_k) is within u(1 + u)|t d_k| of it, t d_k within 2u of t* d_k
        e = (u * np.abs(np.asarray(point, np.float64)) + 3.0 * u * (1.0 + u) * m
             + zeta * (2.0 + np.where(subnormal_t, np.abs(d64), 0.0))) * SLACK
    return np.where(np.isfinite(e), e, np.inf)


def norms(x):
    """‖x‖ per row of (N, 3), scaled by the largest component so that no square overflows or underflows."""
    top = np.max(np.abs(x), axis=1)
    safe = np.where(top > 0, top, 1.0)
    return top * np.sqrt(np.sum((x / safe[:, None]) ** 2, axis=1))


def normals(points, centers, radii):
    """n = fl(fl(p − c)/r) in the points' dtype, the formula of Hits.normal."""
    return (points - centers) / radii[:, None]


def radial_bound(e, n, r, u):
    """ρ ≥ |‖p − c‖ − r|: Σ|nₖ|eₖ to first order, plus ‖n − n*‖‖e‖ (n's roundings, 2.01u‖p − c‖/r ≤ 2.6u in
    the domain) and ‖e‖²/r terms."""
    norm_e = norms(e)
    return (np.sum(np.abs(n) * e, axis=1) + 2.6 * u * norm_e + 1.5 * norm_e * (norm_e / r)) * SLACK


def offsets(points, e, n, r, dtype):
    """δ per ray: the distance along n that puts the origin outside (inside) the exact sphere with room for any
    outward (inward) direction, or NaN where ρ, δ or the origin's rounding Q passes DOMAIN·r (the proof needs the
    sphere wider than its error, and an inward move shorter than the sphere is deep)."""
    u, zeta = unit_roundoff(dtype), tiny(dtype)
    rho = radial_bound(e, n, r, u)
    shrink = (1.0 - rho / r) * (1.0 - 2.1 * u)
    delta0 = rho / shrink * SLACK
    norm_p = norms(np.asarray(points, np.float64))
    bound = 2.0 * delta0
    for _ in range(3):  # δ ≤ bound is assumed in Q; three rounds settle it wherever the proof's domain holds
        q = ROUNDING * u * (norm_p + 1.01 * bound) * (1.0 + 2.0**-20) + 7.0 * u * bound + 3.0 * zeta
        alpha = DOT_ERROR + NORMAL_ERROR * u + 1.01 * q / (r - rho)
        mu = 1.01 * np.maximum(q * (q / (r - rho)), 2.0 * r * alpha * alpha)
        delta = (rho + mu) / shrink * SLACK
        settled = delta <= bound
        bound = np.where(settled, bound, 2.0 * delta)
    return np.where(settled & (rho <= DOMAIN * r) & (delta <= DOMAIN * r) & (q <= DOMAIN * r), delta, np.nan)


def moved(points, n, delta, side, dtype):
    """p + side·δ·n per component, rounded one step further in the direction of side·nₖ (nₖ = 0: p)."""
    step = side[:, None] * np.asarray(n, np.float64)
    target = np.asarray(points, np.float64) + (delta * (1.0 + 4.0 * unit_roundoff(dtype)))[:, None] * step
    nearest = target.astype(dtype)
    away = np.nextafter(nearest, np.where(step > 0, np.inf, -np.inf).astype(dtype))
    return np.where(step == 0, points, away).astype(dtype)


def sides(directions, n):
    """+1 where fl(d·n) > 0 (the direction leaves outward), −1 where it leaves inward (or along the surface)."""
    d = np.asarray(directions, np.float64)
    top = np.max(np.abs(d), axis=1, keepdims=True)
    dot = np.sum(d / np.where(top > 0, top, 1.0) * np.asarray(n, np.float64), axis=1)
    return np.where(dot > 0, 1.0, -1.0)


def hit_offsets(point, index, error, centers, radii):
    """(n, δ) per ray of a query's hits on spheres (centers, radii): δ NaN where nothing was hit or outside the
    proof's domain."""
    dtype = point.dtype
    safe = np.maximum(index, 0)
    c, r = centers[safe].astype(dtype), radii[safe].astype(dtype)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        n = normals(point, c, r)
        delta = offsets(point, error, n, r.astype(np.float64), dtype)
    return n, np.where(index >= 0, delta, np.nan)
