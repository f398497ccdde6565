"""Seeded variants of the sheet: each student's own x, y, A, o, d, c, r, every step decided, answers as plain text.

Variant ``S-k`` is the k-th candidate drawn for seed S, from its own random stream, so an id alone finds it.
A degenerate candidate (x ∥ y, a zero entry of z, A z = 0, ⟨x, y⟩ = 0, the sphere behind the origin or
its centre on the line) is no variant; ``variants`` also skips a candidate whose note it has handed out,
whose case the teacher excluded, or with any step not decided.
"""

import random
import re
from dataclasses import dataclass, field
from functools import cached_property
from math import gcd, isqrt

import sympy as sp

from . import exercise1, exercise2_numbers

CASES = ("secant", "tangent", "miss")
SURDS = (2, 3, 5)
MOST_VARIANTS = 1000
MOST_CANDIDATES = 200  # per variant asked for: the draws are rejected rarely, so this bounds a hopeless request
ID = re.compile(r"(\d{1,9})-(\d{1,6})")


def _quadruples(largest=15):
    """Primitive (a, b, c, n) with a² + b² + c² = n², 0 < a ≤ b ≤ c: unit directions (a, b, c)/n, no zero entry."""
    found = []
    for n in range(2, largest + 1):
        for a in range(1, n):
            for b in range(a, n):
                c2 = n * n - a * a - b * b
                c = isqrt(max(c2, 0))
                if c >= b and c * c == c2 and gcd(gcd(a, b), gcd(c, n)) == 1:
                    found.append((a, b, c, n))
    return tuple(found)


QUADRUPLES = _quadruples()


def ascii_text(value):
    """A number, vector or matrix as plain ASCII the package's parser reads: sqrt(2), ^, [a, b, c], [[..], [..]]."""
    if isinstance(value, sp.MatrixBase):
        if value.shape[1] == 1:
            return "[" + ", ".join(ascii_text(e) for e in value) + "]"
        return "[" + ", ".join(ascii_text(value.row(i).T) for i in range(value.rows)) + "]"
    return sp.sstr(_simplest(sp.S(value))).replace("**", "^")


def _simplest(value):
    """A number rationalised with its common factor out, e.g. √14(1 + √3)/14; functions have their arguments done."""
    if isinstance(value, sp.Function):
        return value.func(*(_simplest(a) for a in value.args), evaluate=False)
    if not value.is_number or _nested(value):
        return value
    value = sp.radsimp(value)
    return sp.factor_terms(value) if value.is_Mul else value


def _nested(value):
    """A square root of a sum, such as √(6 − 2√2): rationalising or factoring it only makes it longer."""
    return any(p.exp.is_Rational and p.exp.q == 2 and p.base.is_Add for p in sp.S(value).atoms(sp.Pow))


def _over_norm(vector, norm):
    """v/‖z‖ in its simplest text: rationalised when ‖z‖² is rational, else v/√N with common squares cancelled."""
    N = sp.expand(norm**2)
    if N.is_Rational:
        return ascii_text(vector / norm)
    contents = [e.as_content_primitive()[0] for e in vector if e != 0]
    c_v = sp.gcd_list(contents) if all(c.is_Integer for c in contents) else sp.S.One
    c_N = N.as_content_primitive()[0]
    g = max(k for k in range(1, isqrt(int(c_N)) + 1) if c_v % k == 0 and c_N % (k * k) == 0) if c_N.is_Integer else 1
    return f"{ascii_text(vector / g)}/sqrt({sp.sstr(sp.expand(N / g**2)).replace('**', '^')})"


def key_text(result):
    """A result in its simplest plain text; ẑ and u, written z/‖z‖ and Az/‖z‖ on the sheet, keep that shape."""
    display = result.display
    if isinstance(display, sp.MatMul) and len(display.args) == 2 and isinstance(display.args[1], sp.MatrixBase):
        return _over_norm(display.args[1], 1 / display.args[0])
    return ascii_text(result.value)


@dataclass(frozen=True)
class Variant:
    """One student's sheet: x, y, A for exercise 1; o, d, c, r and the case for exercise 2."""

    seed: int
    number: int
    x: sp.ImmutableMatrix
    y: sp.ImmutableMatrix
    A: sp.ImmutableMatrix
    o: sp.ImmutableMatrix
    d: sp.ImmutableMatrix
    c: sp.ImmutableMatrix
    r: sp.Expr
    case: str
    exclude: tuple = field(default=(), compare=False)

    @property
    def id(self):
        return f"{self.seed}-{self.number}"

    @cached_property
    def parameters(self):
        """The numbers by name, as plain text the parser reads."""
        names = ("x", "y", "A", "o", "d", "c", "r")
        return {name: ascii_text(getattr(self, name)) for name in names}

    @property
    def note(self):
        """STACK's question note: two variants with the same note are the same question."""
        p = self.parameters
        return (f"x = {p['x']}, y = {p['y']}, A = {p['A']}; o = {p['o']}, d = {p['d']}, c = {p['c']}, "
                f"r = {p['r']} ({self.case})")

    def exercises(self):
        """The variant's derivations by name: exercise 1 with its x, y, A; exercise 2 at its o, d, c, r."""
        return {"exercise1": exercise1.derivation(self.x, self.y, self.A),
                "exercise2": exercise2_numbers.derivation(self.o, self.d, self.c, self.r)}

    @property
    def all_verified(self):
        """True exactly when every step of both exercises is decided true."""
        return all(d.all_verified for d in self.exercises().values())

    def expected(self, quantity):
        """The exact value of a quantity such as ``exercise1.z``; ValueError names one this variant has not."""
        exercise, _, name = str(quantity).partition(".")
        found = self.exercises().get(exercise)
        if found is None or name not in found.results:
            if exercise == "exercise2" and name in ("t_near", "t_far"):
                raise ValueError(f"quantity: in variant {self.id} the ray misses the sphere, so there is no {name}")
            raise ValueError(f"quantity: variant {self.id} has no {quantity!r}; it has {', '.join(self.quantities())}")
        return found.results[name].value

    def quantities(self):
        """Every quantity this variant asks for, in the sheet's order, ``exercise2.case`` last."""
        return [f"{e}.{n}" for e, d in self.exercises().items() for n in d.results] + ["exercise2.case"]

    @cached_property
    def answers(self):
        """The answer key: every quantity as plain text the parser reads, and the case as a word."""
        derivations = self.exercises()
        key = {f"{e}.{n}": key_text(r) for e, d in derivations.items() for n, r in d.results.items()}
        key["exercise2.case"] = self.case
        return key

    def to_json(self):
        """The contract of ``derivations variants --json``, one variant."""
        return {"id": self.id, "note": self.note, "all_verified": self.all_verified,
                "parameters": self.parameters, "answers": self.answers}


def _surd(rng, p):
    return rng.choice((1, -1)) * sp.sqrt(p)


def _exercise1(rng):
    """x with one entry ±√p, y nonzero integers (a third of the time one entry ±√p too), A nonzero integers.

    One surd per variant keeps every answer in ℚ(√p), as the sheet's are in ℚ(√2).
    """
    p = rng.choice(SURDS)
    x = [rng.choice((-2, -1, 0, 1, 2)) for _ in range(3)]
    x[rng.randrange(3)] = _surd(rng, p)
    y = [rng.choice((-2, -1, 1, 2)) for _ in range(3)]
    if rng.random() < 1 / 3:
        y[rng.randrange(3)] = _surd(rng, p)
    A = [[rng.choice((-3, -2, -1, 1, 2, 3)) for _ in range(3)] for _ in range(3)]
    return sp.ImmutableMatrix(x), sp.ImmutableMatrix(y), sp.ImmutableMatrix(A)


def _exercise1_degenerate(x, y, A):
    """x ∥ y (z = 0), a zero entry of z (a trivial cofactor), two zeros in x, ⟨x, y⟩ = 0, or A z = 0."""
    z = x.cross(y).applyfunc(sp.expand)
    return (any(e == 0 for e in z) or sum(e == 0 for e in x) > 1 or sp.expand(x.dot(y)) == 0
            or all(sp.expand(e) == 0 for e in A * z))


def _direction(rng):
    a, b, c, n = rng.choice(QUADRUPLES)
    entries = [sp.Rational(rng.choice((1, -1)) * e, n) for e in (a, b, c)]
    rng.shuffle(entries)
    return sp.ImmutableMatrix(entries)


def _exercise2(rng, case):
    """o, d, c with the sphere ahead of o (⟨d, c − o⟩ > 0) off the line (D > 0), and r making the case exactly."""
    for _ in range(50):
        o = sp.ImmutableMatrix([rng.randint(-3, 3) for _ in range(3)])
        d = _direction(rng)
        c = sp.ImmutableMatrix([rng.randint(-5, 5) for _ in range(3)])
        a = d.dot(c - o)
        D2 = (c - o).dot(c - o) - a**2
        if a <= 0 or D2 <= 0:
            continue
        floor_D = isqrt(int(sp.floor(D2)))
        if case == "secant":
            r = sp.Integer(floor_D + rng.randint(1, 2))
        elif case == "tangent":
            r = sp.radsimp(sp.sqrt(D2))  # r = D exactly: the tangent is built, not found
        else:
            below = [k for k in range(1, floor_D + 1) if k * k < D2]
            if not below:
                continue
            r = sp.Integer(rng.choice(below))
        return o, d, c, r
    return None


def candidate(seed, number):
    """The k-th candidate for a seed, or None when its draw is degenerate; it depends on (seed, k) only."""
    rng = random.Random(f"derivations-variant:{seed}:{number}")
    x, y, A = _exercise1(rng)
    case = rng.choice(CASES)
    ray = _exercise2(rng, case)
    if _exercise1_degenerate(x, y, A) or ray is None:
        return None
    return Variant(seed, number, x, y, A, *ray, case)


def _cases(cases):
    chosen = tuple(CASES if cases is None else cases)
    unknown = [c for c in chosen if c not in CASES]
    if unknown or not chosen:
        raise ValueError(f"cases: expected some of {', '.join(CASES)}, got {', '.join(map(str, chosen)) or 'none'}")
    return chosen


def _seed(seed):
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 10**9:
        raise ValueError(f"seed: expected an integer in [0, 10⁹), got {seed!r}")
    return seed


def variants(count, seed, *, cases=None):
    """``count`` variants for ``seed``, each all verified, notes distinct, only the given exercise-2 cases.

    >>> [v.id for v in variants(2, 7)] == [v.id for v in variants(2, 7)]
    True
    """
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MOST_VARIANTS:
        raise ValueError(f"count: expected an integer from 1 to {MOST_VARIANTS}, got {count!r}")
    seed, chosen = _seed(seed), _cases(cases)
    found, notes, stop = [], set(), MOST_CANDIDATES * count
    for number in range(stop):
        drawn = candidate(seed, number)
        if drawn is not None and drawn.case in chosen and drawn.note not in notes and drawn.all_verified:
            found.append(drawn)
            notes.add(drawn.note)
            if len(found) == count:
                return found
    raise ValueError(f"count: only {len(found)} of {count} variants found in {stop} draws for seed {seed}")


def variant(identifier):
    """The variant with this id (``"S-k"``, as ``variants`` hands out); ValueError says why there is none."""
    match = ID.fullmatch(identifier.strip()) if isinstance(identifier, str) else None
    if match is None:
        raise ValueError(f"variant: expected an id SEED-NUMBER as 'derivations variants' lists them, "
                         f"got {str(identifier)[:40]!r}")
    seed, number = int(match[1]), int(match[2])
    found = candidate(seed, number)
    if found is None:
        raise ValueError(f"variant: {identifier} is not a variant of seed {seed} (that draw was rejected)")
    return found
