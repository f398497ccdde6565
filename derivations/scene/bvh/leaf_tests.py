"""A ray's tests at a leaf of a bvh Tree, the walk's stack and its step down from a node: shared by the rays that
walk alone (walk.py) and the packets that walk together (hybrid.py).

Templates (kernels/template.py), bound per kernel with sphere_test.py, whose sphere test they call, so a ray's hit
is brute force's."""

from numba.cpython.unsafe.numbers import trailing_zeros

from ...kernels.template import template
from ..sphere_test import (
    UNSETTLED,
    better,
    extent,
    kept,
    margin_of,
    own_quantities,
    roots_own,
    surely_hit,
    unsettled,
)

HUGE_LIST, EVERY_SPHERE = ~0, ~(1 << 3)  # leaf refs of no count (a tree leaf has 1-7): the huge spheres, or all


@template(inline="always")
def rejection(fx, fy, fz, C_j, K_j, dx, dy, dz, a, open_, lo, best):
    """(h, Δ, Δ's margin, ``kept``) of a sphere from its ``own_quantities`` for a ray of direction d, a = ‖d‖²:
    branch-free, so that it vectorises across rays."""
    h = dx * fx + dy * fy + dz * fz
    disc = h * h - a * C_j
    margin = margin_of(a, K_j)
    return h, disc, margin, kept(open_, h, disc, a, margin, best, lo)


@template(inline="always")
def sphere_for_ray(o, i, centers, radii, j, dx, dy, dz, a, norm_d, lo, best, chosen, spare, ranged, hit_only):
    """Sphere j for ray i (its origin o[i]) with (best, chosen, spare) so far: the rejection tests, the roots, the
    deferral of a first unsettled sphere, ``better``. Returns the new (best, chosen, spare) and whether the ray
    still searches (not once UNSETTLED or, hit-only, hit)."""
    fx, fy, fz, C_j, K_j, S_j, C_margin = own_quantities(o, i, centers, radii, j)
    h, disc, margin, keep = rejection(fx, fy, fz, C_j, K_j, dx, dy, dz, a, True, lo, best)
    if not keep:
        return best, chosen, spare, True
    if hit_only and surely_hit(hit_only, ranged, disc, margin, C_j, C_margin, h, norm_d, extent(S_j), a, lo,
                                best):
        return best, j, spare, False
    near, far, settled = roots_own(o, i, dx, dy, dz, centers, radii, j)
    return verdict(j, settled, near, far, lo, best, chosen, spare, hit_only)


@template(inline="always")
def verdict(j, settled, near, far, lo, best, chosen, spare, hit_only):
    """(best, chosen, spare, searching) once a ray's rejection test keeps sphere j and robust's first program gives
    its roots: the deferral of a first unsettled sphere (the ray stops at a second), else ``better``."""
    if not settled:
        chosen, spare = unsettled(chosen, spare, j)
        return best, chosen, spare, chosen != UNSETTLED
    t = near if near >= lo else far
    if better(t, j, lo, best, chosen):
        return t, j, spare, not hit_only
    return best, chosen, spare, True


@template(inline="always")
def leaf(o, i, centers, radii, order, huge, r, dx, dy, dz, a, norm_d, lo, best, chosen, spare, ranged, hit_only):
    """The spheres of leaf r for ray i (``sphere_for_ray`` each, until the ray stops searching): Tree.ref's
    ~(first << 3 | count) of ``order``, or HUGE_LIST (every sphere of ``huge``) or EVERY_SPHERE (of ``order``)."""
    q = ~r
    listed = huge if r == HUGE_LIST else order
    first = q >> 3 if q & 7 else 0
    last = first + (q & 7) if q & 7 else listed.shape[0]
    searching = True
    for p in range(first, last):
        best, chosen, spare, searching = sphere_for_ray(o, i, centers, radii, listed[p], dx, dy, dz, a, norm_d, lo,
                                                        best, chosen, spare, ranged, hit_only)
        if not searching:
            break
    return best, chosen, spare, searching


@template(inline="always")
def pushed(stack, entry, base, top, r, t):
    """r with entry t pushed on the stack above ``base``, entries kept farthest first so that the nearest is taken
    next; the new top."""
    k = top
    while k > base and entry[k - 1] < t:
        stack[k], entry[k] = stack[k - 1], entry[k - 1]
        k -= 1
    stack[k], entry[k] = r, t
    return top + 1


@template(inline="always")
def descend(mask, r, ref, stack, entry, lanes, top):
    """From inner node r, whose slots ``mask`` (not 0) a walk may enter, with ``lanes`` their entry t: (the node it
    takes next, the new top of ``stack``). A single entered child is taken at once, of two the farther is pushed
    (one compare), more are pushed farthest first and the nearest taken from the top."""
    s = trailing_zeros(mask)
    mask &= mask - 1
    if not mask:
        return ref[r, s], top
    s2 = trailing_zeros(mask)
    mask &= mask - 1
    if not mask:
        near, far = (s, s2) if lanes[s] <= lanes[s2] else (s2, s)
        stack[top], entry[top] = ref[r, far], lanes[far]
        return ref[r, near], top + 1
    base = top
    mask |= (1 << s) | (1 << s2)
    while mask:
        s = trailing_zeros(mask)
        mask &= mask - 1
        top = pushed(stack, entry, base, top, ref[r, s], lanes[s])
    return stack[top - 1], top - 1


@template(inline="always")
def descend_any(mask, r, ref, stack, top):
    """``descend`` for a hit-only walk, whose bound never shrinks while it searches, so that no order pays: the
    first entered child taken next, the others pushed as they come, no entry kept."""
    s = trailing_zeros(mask)
    mask &= mask - 1
    while mask:
        stack[top] = ref[r, trailing_zeros(mask)]
        mask &= mask - 1
        top += 1
    return ref[r, s], top
