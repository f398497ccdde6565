"""The plain-language text of a parse tree, with the parentheses it needs (hints and messages quote it)."""

PRECEDENCE = {"eq": 0, "add": 1, "sub": 1, "mul": 2, "div": 2, "neg": 3, "pow": 4}
SPELLING = {"eq": " = ", "add": " + ", "sub": " - ", "mul": "*", "div": "/", "pow": "^"}


def unparse(node, most=60):
    """Plain text for a tree, with the parentheses it needs; shortened to about ``most`` characters."""
    text = _unparse(node)
    return text if len(text) <= most else text[:most - 1] + "…"


def _unparse(node):
    kind = node[0]
    if kind in ("int", "dec", "const", "name"):
        return str(node[1])
    if kind == "call":
        return f"{node[1]}({', '.join(_unparse(a) for a in node[2])})"
    if kind == "vec":
        return "[" + ", ".join(_unparse(e) for e in node[1]) + "]"
    if kind == "mat":
        return "[" + ", ".join("[" + ", ".join(_unparse(e) for e in row) + "]" for row in node[1]) + "]"
    if kind == "T":
        return _wrapped(node[1], 5) + "^T"
    if kind == "neg":
        return "-" + _wrapped(node[1], 3)
    left, right = node[1], node[2]
    level = PRECEDENCE[kind]
    if kind == "pow":  # right associative
        return _wrapped(left, level + 1) + "^" + _wrapped(right, level)
    return _wrapped(left, level) + SPELLING[kind] + _wrapped(right, level + 1)  # left associative: a - (b - c)


def _wrapped(node, level):
    text = _unparse(node)
    return f"({text})" if PRECEDENCE.get(node[0], 9) < level else text
