"""The closest-hit loop of a generated kernel module: every ray against every sphere, the nearest root in [t_min, t_max].

From one shared origin (camera rays), the per-sphere quantities are computed once. A query sweeps SWEEP rays at
a time, sphere by sphere, the rejection tests vectorised across the rays; only a shared origin's hit-only query,
or one with fewer than SWEEP_FROM spheres, goes ray by ray (for hit-only, a branch-free pass over the spheres has
decided most rays already, and a ray stops at its first hit). The code calls the module's scalar programs
(scalar for the plain methods; fast, hoisted, hoisted_near, sphere and precise for robust) and prefer_512.
"""

from .robust import HIGH, LOW

SWEEP = 256  # camera rays per block of the sweep: its per-ray state stays in L1
SWEEP_FROM = 2  # spheres from which a shared origin's closest-t query sweeps (one sphere: ray by ray is faster)
FLOOR = 2.0**-1000  # the margins' absolute part: what underflow can cost (nothing in range: it rounds away)


def _scale(S):
    """K = 2⁻³⁹·S, S = ‖f‖² + r²; inf where S is out of robust's range, so that no test rejects or confirms."""
    return f"(W(2.0**-39) * {S} if W({LOW!r}) <= {S} <= W({HIGH!r}) else W(np.inf))"


def _margin(a, K):
    """The margin of Δ: a·K, plus what underflow can cost where a or K is tiny."""
    return f"({a} + W({FLOOR!r})) * {K} + W({FLOOR!r})"


def source(robust, unit):
    """closest_ray_by_ray, closest_sweep and closest_own_origins(o, d, centers, radii, t_min, t_max, hit_only) ->
    (best_t, index), in a kernel module's names; ``loop`` picks the one for a query.

    Shared: f = o − c exact and c = ‖f‖² − r² precise, once per sphere (robust's sphere program). A sphere costs
    no square root when it certainly misses, its near root certainly lies beyond the best t so far, or its far
    root certainly lies before t_min: tests on Δ with a margin a·2⁻³⁹(‖f‖² + r²) ≥ its error (see _margin). A
    hit-only query stops at the first sphere whose root in [t_min, t_max] is confirmed; over [0, ∞) from a shared
    origin it is first decided by signs in a branch-free pass (index is then some sphere hit), the exact loop
    taking the rest.
    """
    full = ("W(o[k, 0]), W(o[k, 1]), W(o[k, 2]), dx, dy, dz, W(centers[j, 0]), W(centers[j, 1]), "
            "W(centers[j, 2]), W(radii[j])")
    sphere = "W(o[0, 0]), W(o[0, 1]), W(o[0, 2]), W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2]), W(radii[j])"
    hoisted = "hoisted(dx, dy, dz, F[j, 0], F[j, 1], F[j, 2], F[j, 3], F[j, 4], F[j, 5], F[j, 6], F[j, 7], F[j, 8])"

    def pair(shared):
        """The lines that load one sphere's quantities, and those that compute its roots (res), per ray."""
        if shared:
            quantities = ["fx, fy, fz, C, K, E = F[j, 0], F[j, 2], F[j, 4], F[j, 10], F[j, 9], F[j, 11]",
                          "C_margin = W(0.0)" if robust else "C_margin = K"]
            near = hoisted.replace("hoisted(", "hoisted_near(")
            roots = ([f"near = {near}",  # the near root alone: one division, no far root
                      "res = (near[0], near[0], near[1])",
                      "if not (near[1] and near[0] >= lo):",
                      f"    res = {hoisted}"] if robust else [f"res = scalar({full})"])
        else:
            quantities = ["fx, fy, fz = W(o[k, 0]) - W(centers[j, 0]), W(o[k, 1]) - W(centers[j, 1]), "
                          "W(o[k, 2]) - W(centers[j, 2])",
                          "ff, rr = fx * fx + fy * fy + fz * fz, W(radii[j]) * W(radii[j])",
                          f"C, K = ff - rr, {_scale('(ff + rr)')}",
                          "E, C_margin = W(2.0**-45) * math.sqrt(ff + rr), K"]
            roots = [f"res = {'fast' if robust else 'scalar'}({full})"]
        if robust:
            roots += ["if not res[2]:", f"    res = precise({full})"]
        return quantities, roots

    def ray_loop():
        """From the shared origin, ray by ray, sphere by sphere, rejection tests first (a hit-only query stops at
        the first hit)."""
        quantities, roots = pair(True)
        return [
            "        for i in range(n):",
            "            if decided[i]:",
            "                continue",
            "            k = 0",
            "            dx, dy, dz = W(d[i, 0]), W(d[i, 1]), W(d[i, 2])",
            "            a = W(1.0)" if unit else "            a = dx * dx + dy * dy + dz * dz",
            "            best, chosen = hi, -1",
            "            norm_d = math.sqrt(a) if hit_only else W(0.0)",
            "            for j in range(m):",
            *["                " + q for q in quantities],
            "                h = dx * fx + dy * fy + dz * fz",
            "                disc = h * h - a * C",
            f"                margin = {_margin('a', 'K')}" if robust else "                margin = W(0.0)",
            "                if disc < -margin:",
            "                    continue",
            "                g = -h - a * best",
            "                if g > 0 and g * g > disc + margin:",
            "                    continue",
            "                g = a * lo + h",
            "                if g > 0 and g * g > disc + margin:",
            "                    continue",
            "                if hit_only and ranged and disc > margin and (C < -C_margin or h < -norm_d * E):",
            "                    chosen = j  # t_far > 0 certainly: the origin is inside, or the ray heads to the centre",
            "                    break",
            *["                " + line for line in roots],
            "                t = res[0] if res[0] >= lo else res[1]",
            "                if t >= lo and t <= best and (chosen < 0 or t < best):",
            "                    best, chosen = t, j",
            "                    if hit_only:",
            "                        break",
            "            index[i] = chosen",
            "            if chosen >= 0 and not hit_only:",
            "                best_t[i] = best",
        ]

    def swept(shared):
        """SWEEP rays at a time: sphere by sphere, ray_loop's rejection tests for every ray of the block in one
        branch-free (vectorised) pass; only the rays they keep go through the roots, one by one. The same tests,
        roots and order as ray by ray, so the same answers."""
        quantities, roots = pair(shared)
        lane = "                    "
        if shared:  # the sphere's quantities are the same for every ray
            sphere_wise, ray_wise, kept = ["                " + q for q in quantities], [], ["k = 0"]
        else:  # from the ray's own origin: per ray, as pair(False) computes them
            sphere_wise = ["                cx, cy, cz = W(centers[j, 0]), W(centers[j, 1]), W(centers[j, 2])",
                           "                rr = W(radii[j]) * W(radii[j])"]
            ray_wise = ["                    fx, fy, fz = OX[i] - cx, OY[i] - cy, OZ[i] - cz",
                        "                    ff = fx * fx + fy * fy + fz * fz",
                        f"                    C, K = ff - rr, {_scale('(ff + rr)')}"]
            kept = ["k = start + i", *quantities]
        return [
            f"        DX, DY, DZ, A, NORM, BEST, OX, OY, OZ = [np.empty({SWEEP}, W) for _ in range(9)]",
            f"        CHOSEN, OPEN, KEEP = np.empty({SWEEP}, np.int64), np.empty({SWEEP}, np.bool_), "
            f"np.empty({SWEEP}, np.bool_)",
            f"        for start in range(0, n, {SWEEP}):",
            f"            rays = min({SWEEP}, n - start)",
            "            for i in range(rays):",
            "                dx, dy, dz = W(d[start + i, 0]), W(d[start + i, 1]), W(d[start + i, 2])",
            "                DX[i], DY[i], DZ[i] = dx, dy, dz",
            "                A[i] = W(1.0)" if unit else "                A[i] = dx * dx + dy * dy + dz * dz",
            "                NORM[i] = math.sqrt(A[i]) if hit_only else W(0.0)",
            "                BEST[i], CHOSEN[i], OPEN[i] = hi, -1, not decided[start + i]",
            *([] if shared else ["                OX[i], OY[i], OZ[i] = W(o[start + i, 0]), W(o[start + i, 1]), "
                                 "W(o[start + i, 2])"]),
            "            for j in range(m):",
            *sphere_wise,
            "                anyone = False",
            "                for i in range(rays):  # branch-free: vectorised across the block's rays",
            *ray_wise,
            "                    h = DX[i] * fx + DY[i] * fy + DZ[i] * fz",
            "                    disc = h * h - A[i] * C",
            f"                    margin = {_margin('A[i]', 'K')}" if robust else "                    margin = W(0.0)",
            "                    g, e = -h - A[i] * BEST[i], A[i] * lo + h",
            "                    keep = OPEN[i] & ~(disc < -margin) & ~((g > 0) & (g * g > disc + margin)) & "
            "~((e > 0) & (e * e > disc + margin))",
            "                    KEEP[i] = keep",
            "                    anyone |= keep",
            "                if not anyone:",
            "                    continue",
            "                for i in range(rays):",
            "                    if not KEEP[i]:",
            "                        continue",
            *[lane + line for line in kept],
            "                    dx, dy, dz, a, norm_d, best = DX[i], DY[i], DZ[i], A[i], NORM[i], BEST[i]",
            "                    h = dx * fx + dy * fy + dz * fz",
            "                    disc = h * h - a * C",
            f"                    margin = {_margin('a', 'K')}" if robust else "                    margin = W(0.0)",
            "                    if hit_only and ranged and disc > margin and (C < -C_margin or h < -norm_d * E):",
            "                        CHOSEN[i], OPEN[i] = j, False  # t_far > 0 certainly",
            "                        continue",
            *[lane + line for line in roots],
            "                    t = res[0] if res[0] >= lo else res[1]",
            "                    if t >= lo and t <= best and (CHOSEN[i] < 0 or t < best):",
            "                        BEST[i], CHOSEN[i], OPEN[i] = t, j, not hit_only",
            "            for i in range(rays):",
            "                if not decided[start + i]:",
            "                    index[start + i] = CHOSEN[i]",
            "                    if CHOSEN[i] >= 0 and not hit_only:",
            "                        best_t[start + i] = BEST[i]",
        ]

    plain = ["            for q in range(3):", "                F[j, 2 * q] = W(o[0, q]) - W(centers[j, q])",
             "                F[j, 2 * q + 1] = W(0.0)",
             "            F[j, 7] = W(0.0)",
             "            ff, rr = F[j, 0] * F[j, 0] + F[j, 2] * F[j, 2] + F[j, 4] * F[j, 4], W(radii[j]) * W(radii[j])",
             "            F[j, 6], F[j, 8] = ff - rr, ff + rr"]
    prepare = ["        F = np.empty((m, 12), W)", "        for j in range(m):",
               *([f"            F[j, :9] = sphere({sphere})"] if robust else plain),
               f"            F[j, 9] = {_scale('F[j, 8]')}",
               "            F[j, 10] = F[j, 6] + F[j, 7]",
               "            F[j, 11] = W(2.0**-45) * math.sqrt(F[j, 8])"]
    signs = [  # hit-only over [0, ∞) from a shared origin: a branch-free pass over the spheres (SIMD across them)
        "        if hit_only and ranged and m >= 8:  # SIMD across spheres pays from about 8 of them",
        "            Fx, Fy, Fz, FC, FK, FE = F[:, 0].copy(), F[:, 2].copy(), F[:, 4].copy(), F[:, 10].copy(), "
        "F[:, 9].copy(), F[:, 11].copy()",
        f"            FCm = {'np.zeros(m, W)' if robust else '-FK'}  # robust's c is exact: its sign is certain",
        "            for i in range(n):",
        "                dx, dy, dz = W(d[i, 0]), W(d[i, 1]), W(d[i, 2])",
        "                a = W(1.0)" if unit else "                a = dx * dx + dy * dy + dz * dz",
        "                norm_d = math.sqrt(a)",
        "                found, maybe = 0, False",
        "                for j in range(m):",
        "                    h = dx * Fx[j] + dy * Fy[j] + dz * Fz[j]",
        "                    disc = h * h - a * FC[j]",
        f"                    margin = {_margin('a', 'FK[j]')}",
        "                    sure = (disc > margin) & ((FC[j] < FCm[j]) | (h < -norm_d * FE[j]))",
        "                    found = max(found, (j + 1) * sure)  # t_far > 0: origin inside, or heading to the centre",
        "                    maybe = maybe | (~(disc < -margin) & ((h <= 0) | ~(h * h > disc + margin)))  # NaN: maybe",
        "                index[i] = found - 1",
        "                decided[i] = found > 0 or not maybe  # the rest: the exact loop below",
    ]
    def function(name, body):
        """One of the three loops as its own function: a query compiles only the one it runs."""
        return "\n".join([
            "@numba.njit(cache=True, error_model='numpy')",
            f"def {name}(o, d, centers, radii, t_min, t_max, hit_only):",
            "    prefer_512()",
            "    n, m = d.shape[0], centers.shape[0]",
            "    best_t = np.full(n, np.inf, T)",
            "    index = np.empty(n, np.int64)  # every loop writes every ray's index",
            "    lo, hi = W(t_min), W(t_max)",
            "    ranged = lo == 0 and hi == np.inf  # hit-only then needs no root: t_far > 0 is decided by signs",
            "    decided = np.zeros(n, np.bool_)",
            *(line[4:] for line in body),  # the loops were printed one level deeper
            "    return best_t, index",
        ])

    return "\n\n\n".join([function("closest_ray_by_ray", prepare + signs + ray_loop()),
                             function("closest_sweep", prepare + swept(True)),
                             function("closest_own_origins", swept(False))])


def loop(module, origins, spheres, hit_only):
    """The module's closest-hit function for this query (see the module's docstring)."""
    if origins != 1:
        return module.closest_own_origins
    return module.closest_ray_by_ray if hit_only or spheres < SWEEP_FROM else module.closest_sweep
