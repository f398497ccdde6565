"""How wrong computed roots are against the exact ones: ULP statistics, hit/miss, signs, NaN/inf, range ends."""

import numpy as np

from .ulp import is_normal, ulp_error

ROBUST_BOUND_ULPS = 2.0


def _summary(errors):
    """Median, p99 and max of the finite ULP errors (None when there are none)."""
    errors = errors[np.isfinite(errors)]
    if errors.size == 0:
        return {"median": None, "p99": None, "max": None}
    return {"median": float(np.median(errors)), "p99": float(np.percentile(errors, 99)),
            "max": float(errors.max())}


def range_errors(computed, truth, residual, hit, dtype):
    """How many hits whose exact root lies past the normal range are wrong: not the same ±inf where it overflows,
    more than one spacing (2⁻¹⁴⁹ or 2⁻¹⁰⁷⁴) off where it is subnormal."""
    tiny = np.finfo(dtype).tiny
    with np.errstate(invalid="ignore"):
        overflow = hit & np.isinf(truth)
        subnormal = hit & (np.abs(truth) < tiny) & ((truth != 0) | (residual != 0))
        off = ulp_error(computed, truth, residual, dtype)
    return int(np.count_nonzero(overflow & (computed != truth)) + np.count_nonzero(subnormal & ~(off <= 1)))


def compare(exact, t_near, t_far):
    """Error of computed (t_near, t_far) against ``exact`` (an ExactRoots), as a JSON-ready dict.

    ULP statistics cover rays whose exact root is a normal float of the dtype and that the method also hits;
    ``range_errors`` counts the roots past the normal range that are wrong (see range_errors). A computed hit is
    a ray with at least one root that is not NaN.
    """
    t_near = np.asarray(t_near, dtype=np.float64).ravel()
    t_far = np.asarray(t_far, dtype=np.float64).ravel()
    hit = exact.hit.ravel()
    computed_hit = ~(np.isnan(t_near) & np.isnan(t_far))
    errors = exact.ulp_error(t_near.reshape(exact.t_near.shape), t_far.reshape(exact.t_far.shape))
    result = {"rays": int(hit.size), "hits": int(hit.sum()),
              "disagreements": int(np.count_nonzero(computed_hit != hit))}
    sign_errors = nonfinite = not_normal = off_range = 0
    for which, computed, truth, residual, error in (
            ("near", t_near, exact.t_near.ravel(), exact.near_residual.ravel(), errors[0].ravel()),
            ("far", t_far, exact.t_far.ravel(), exact.far_residual.ravel(), errors[1].ravel())):
        normal = hit & is_normal(truth, exact.dtype)
        result[f"t_{which}"] = _summary(np.where(normal, error, np.nan))
        truth_sign = np.where(truth != 0, np.sign(truth), np.sign(residual))
        both = hit & computed_hit & np.isfinite(computed)
        sign_errors += int(np.count_nonzero(both & (truth_sign * np.sign(computed) < 0)))
        nonfinite += int(np.count_nonzero(hit & np.isfinite(truth) & ~np.isfinite(computed)))
        not_normal += int(np.count_nonzero(hit & ~is_normal(truth, exact.dtype)))
        off_range += range_errors(computed, truth, residual, hit, exact.dtype)
    result.update(sign_errors=sign_errors, nonfinite=nonfinite, roots_not_normal=not_normal, range_errors=off_range)
    return result


def max_ulp(metrics):
    """The largest max ULP error over the roots in metrics (t_near, t_far or t_first; 0 if none comparable)."""
    values = [metrics[k]["max"] for k in ("t_near", "t_far", "t_first")
              if k in metrics and metrics[k]["max"] is not None]
    return max(values, default=0.0)


def within_bound(metrics, ulps=ROBUST_BOUND_ULPS):
    """Whether metrics meet robust's promise: ≤ ulps on both roots, no hit/miss, sign, NaN/inf or range errors."""
    return (max_ulp(metrics) <= ulps and metrics["disagreements"] == 0 and metrics["sign_errors"] == 0
            and metrics["nonfinite"] == 0 and metrics.get("range_errors", 0) == 0)


def first_hit(t_near, t_far):
    """The first root ≥ 0 of each ray, inf where there is none (what a renderer's ray query returns)."""
    t_near, t_far = np.asarray(t_near, dtype=np.float64), np.asarray(t_far, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.where(t_near >= 0, t_near, np.where(t_far >= 0, t_far, np.inf))


def compare_first_hit(exact, t, hit=None):
    """Error of computed first-hit distances ``t`` (inf: no hit, or a root past the range) against the exact
    first root ≥ 0; with ``hit`` (a hit-only query's answer), hit/miss is judged on it instead: a root past the
    range is a hit."""
    t = np.asarray(t, dtype=np.float64).ravel()
    truth, residual, exists = (x.ravel() for x in exact.first_hit())
    errors = ulp_error(t, truth, residual, exact.dtype)
    normal = is_normal(truth, exact.dtype)
    wrong = (np.asarray(hit).ravel() != exists) if hit is not None else (np.isinf(t) != np.isinf(truth))
    return {"rays": int(t.size), "hits": int(np.count_nonzero(exists)),
            "disagreements": int(np.count_nonzero(wrong)),
            "t_first": _summary(np.where(normal, errors, np.nan)),
            "sign_errors": int(np.count_nonzero(t < 0)), "nonfinite": int(np.count_nonzero(np.isnan(t))),
            "range_errors": range_errors(t, truth, residual, exists, exact.dtype)}
