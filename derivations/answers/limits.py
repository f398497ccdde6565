"""Limits on an answer, checked in pure Python before any SymPy work, so that no input can make a check explode."""

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Limits:
    """The bounds an answer must keep; every one is checked before a SymPy object is built."""

    length: int = 2000          # characters of the answer
    depth: int = 40             # nesting of brackets and of the parse tree
    nodes: int = 400            # nodes of the parse tree
    digits: int = 30            # digits of one number literal
    exponent: int = 100         # |n| for a constant exponent n
    root: int = 12              # q for a root x^(p/q) or root(x, q)
    degree: int = 100           # total degree after full expansion (upper bound)
    terms: int = 2000           # terms after full expansion (upper bound)
    bits: int = 14000           # bits of an integer constant arithmetic could produce (upper bound); below the
                                # 14 284 bits of Python's 4300-digit int-to-text limit, which would fail mid-check
    seconds: float = 0.8        # wall clock for building and deciding, enforced by killing a worker process


DEFAULT = Limits()


class LimitError(ValueError):
    """An answer outside one of the Limits; ``limit`` names which one."""

    def __init__(self, limit, message):
        super().__init__(message)
        self.limit = limit


@dataclass(frozen=True)
class Cost:
    """Upper bounds for one sub-tree: its expanded degree and term count, and its integer size in bits."""

    degree: int
    terms: int
    bits: int
    value: object = None    # the exact Fraction when the sub-tree is a small rational constant


def measure(tree, limits=DEFAULT):
    """The cost of a parse tree, raising LimitError as soon as a bound is passed; iterative, so deep trees are safe."""
    from fractions import Fraction

    costs = {}
    stack = [(tree, False)]
    while stack:
        node, ready = stack.pop()
        children = [c for c in node[1:] if isinstance(c, tuple)]
        if node[0] in ("call", "vec", "mat"):
            children = list(_flatten(node[2] if node[0] == "call" else node[1]))
        if not ready:
            stack.append((node, True))
            stack.extend((c, False) for c in children)
            continue
        costs[id(node)] = _cost(node, [costs[id(c)] for c in children], limits, Fraction)
    return costs[id(tree)]


def _flatten(items):
    """The nodes in a list of nodes or of rows of nodes."""
    for item in items:
        if isinstance(item, list):
            yield from item
        else:
            yield item


def _cost(node, parts, limits, Fraction):
    """The cost of one node from its children's costs."""
    kind = node[0]
    if kind == "int":
        return Cost(0, 1, node[1].bit_length(), Fraction(node[1]))
    if kind == "dec":
        value = Fraction(node[1])
        return Cost(0, 1, value.numerator.bit_length() + value.denominator.bit_length(), value)
    if kind in ("const", "name"):
        return Cost(1 if kind == "name" else 0, 1, 1)
    if kind == "neg":
        a = parts[0]
        return Cost(a.degree, a.terms, a.bits, -a.value if a.value is not None else None)
    if kind in ("add", "sub"):
        a, b = parts
        value = None
        if a.value is not None and b.value is not None:
            value = a.value + b.value if kind == "add" else a.value - b.value
        return _bounded(Cost(max(a.degree, b.degree), a.terms + b.terms, max(a.bits, b.bits) + 1, value), limits)
    if kind in ("mul", "div"):
        a, b = parts
        value = None
        if a.value is not None and b.value is not None:
            value = a.value * b.value if kind == "mul" else (a.value / b.value if b.value else None)
        return _bounded(Cost(a.degree + b.degree, a.terms * b.terms, a.bits + b.bits, value), limits)
    if kind == "pow":
        return _power(*parts, limits)
    if kind == "call":
        return _call(node, parts, limits)
    if kind == "mat" or kind == "vec":
        rows = len(node[1])
        return Cost(max((p.degree for p in parts), default=0), max((p.terms for p in parts), default=1) * rows,
                    max((p.bits for p in parts), default=1))
    if kind in ("T", "eq"):
        return Cost(max(p.degree for p in parts), sum(p.terms for p in parts), max(p.bits for p in parts))
    raise ValueError(f"tree: unknown node kind {kind!r}")


def _power(base, exponent, limits):
    """a^n expands to at most C(k+n-1, n) terms of k; a^(p/q) needs q within the root limit."""
    n = exponent.value
    if n is None:  # a symbolic or irrational exponent: no expansion, the result is a new atom
        return Cost(1, 1, max(base.bits, exponent.bits))
    if n.denominator > limits.root:
        raise LimitError("root", f"a root of order {n.denominator} is beyond the limit {limits.root}")
    whole = math.ceil(abs(n))
    if whole > limits.exponent:
        raise LimitError("exponent", f"the exponent {_short(n)} is beyond the limit ±{limits.exponent}")
    terms = math.comb(min(base.terms, limits.terms) + whole - 1, whole) if whole else 1
    value = None
    if base.value is not None and n.denominator == 1 and (base.value or n > 0):
        if base.bits * whole <= limits.bits:
            value = base.value ** int(n)
    return _bounded(Cost(base.degree * whole, terms, base.bits * max(whole, 1), value), limits)


def _call(node, parts, limits):
    """A function is a new atom; a root keeps its radicand's cost (it enters the deciders' relations)."""
    bits = max(p.bits for p in parts)
    if node[1] == "root":
        order = parts[1].value
        if order is None or order.denominator != 1 or not 1 <= order <= limits.root:
            raise LimitError("root", f"root(x, n) needs an integer 1 ≤ n ≤ {limits.root}")
    if node[1] in ("sqrt", "cbrt", "root"):
        return _bounded(Cost(max(1, parts[0].degree), parts[0].terms, bits), limits)
    return Cost(1, 1, bits)


def _bounded(cost, limits):
    """Raise when a cost passes a limit."""
    if cost.value is not None and cost.value.numerator.bit_length() + cost.value.denominator.bit_length() > limits.bits:
        raise LimitError("bits", f"a constant grows beyond {limits.bits} bits")
    if cost.degree > limits.degree:
        raise LimitError("degree", f"the expanded degree could reach {cost.degree}, beyond the limit {limits.degree}")
    if cost.terms > limits.terms:
        raise LimitError("terms", f"the expansion could have {_short(cost.terms)} terms, "
                                  f"beyond the limit {limits.terms}")
    if cost.bits > limits.bits:
        raise LimitError("bits", f"a number could grow to {_short(cost.bits)} bits, beyond the limit {limits.bits}")
    return cost


def _short(number):
    """A number for a message, shortened when it is long."""
    text = str(number)
    return text if len(text) <= 20 else f"{text[:8]}…({len(text)} digits)"
