"""Loop templates: ordinary Numba source, compiled per kernel against a generated module's straight-line programs.

A template is a plain function marked ``@template(**numba_options)``. Its free names (the programs ``fast``,
``precise``, …, the types ``T`` and ``W`` and compile-time constants such as ``ROBUST``) are declared as
placeholders in its own module and bound by ``bind`` to one generated module's values: Numba freezes globals as
constants, so every branch on a constant is resolved at compile time and each kernel gets loops specialised to it.
A bound template's code is filed under the generated module's path, so Numba caches it per kernel on disk.

A template with ``variants`` is bound once per variant, each under its own name with its own constants: one body
for both kinds of origin, say, compiled as two functions whose branches on the constant are pruned before Numba
types anything. Inlining the body into two wrappers that pass the constant as an argument compiles the same code,
but copies the whole body's IR, and inlines what its pruned branches call, per wrapper.
"""

import ast
import hashlib
import importlib
import importlib.util
import inspect
import types
from importlib.metadata import version

import numba

OPTIONS = {"cache": True, "error_model": "numpy"}
PACKAGE = __package__.split(".")[0]


def template(variants=None, **options):
    """Marks a function as a loop template, compiled by ``bind`` with Numba ``options`` (a callable value is
    called with the bound scope, so an option may depend on the kernel's constants); ``variants``, {name:
    {constant: value}}, binds it under each name with those constants instead of under its own."""

    def mark(function):
        function.numba_options, function.variants = options, variants
        return function

    return mark


def templates(module):
    """The templates a module defines, by name."""
    return {name: value for name, value in vars(module).items()
            if inspect.isfunction(value) and hasattr(value, "numba_options") and value.__module__ == module.__name__}


def loop_modules(names):
    """The modules of the dotted ``names``, imported: the loop modules a generated module binds."""
    return tuple(map(importlib.import_module, names))


def _imports(module):
    """The package modules ``module``'s source imports (lazily or not), and whether it imports Numba."""
    found, numba_ = [], False
    for node in ast.walk(ast.parse(inspect.getsource(module))):
        if isinstance(node, ast.Import):
            numba_ |= any(alias.name.split(".")[0] == "numba" for alias in node.names)
            found += [alias.name for alias in node.names if alias.name.split(".")[0] == PACKAGE]
        elif isinstance(node, ast.ImportFrom):
            base = importlib.util.resolve_name("." * node.level + (node.module or ""), module.__package__) \
                if node.level else node.module
            numba_ |= base.split(".")[0] == "numba"
            if base.split(".")[0] != PACKAGE:
                continue
            parent = importlib.import_module(base)
            found += [f"{base}.{alias.name}" if isinstance(getattr(parent, alias.name, None), types.ModuleType)
                      else base for alias in node.names]
    return [importlib.import_module(name) for name in found], numba_


def sources(names):
    """The package modules a generated module runs: the named ones and every package module they import, followed
    through the modules that import Numba (what runs compiled; a module without it, such as route.py's constants,
    counts but is not followed), in a stable order."""
    found, todo = {}, list(loop_modules(names))
    while todo:
        module = todo.pop()
        if module.__name__ in found:
            continue
        found[module.__name__] = module
        imported, compiled = _imports(module)
        todo += imported if compiled or module.__name__ in names else []
    return [found[name] for name in sorted(found)]


def fingerprint(names):
    """A digest of the package's version and the source of every module ``sources(names)`` finds: a generated
    module that prints it is recompiled when any of them changes, or the package is upgraded."""
    text = version(PACKAGE) + "".join(inspect.getsource(m) for m in sources(names))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def shared_scope(modules):
    """The names the template modules define, in one scope: a name two of them give different values would
    silently take the later module's value in the earlier's templates, so it raises ValueError."""
    scope, owner = {}, {}
    for module in modules:
        for name, value in vars(module).items():
            if name.startswith("__"):
                continue
            if name in scope and scope[name] is not value and not (
                    isinstance(value, (int, float, str)) and type(value) is type(scope[name]) and value == scope[name]):
                raise ValueError(f"template modules {owner[name]} and {module.__name__} both define {name!r} "
                                 f"({scope[name]!r}, {value!r}): one scope binds them all")
            scope[name], owner[name] = value, owner.get(name, module.__name__)
    return scope


def bind(namespace, modules):
    """Compile the templates of ``modules`` against ``namespace`` (a generated module's globals: its programs,
    types and constants); the compiled functions are added to ``namespace`` under the templates' names."""
    scope = shared_scope(modules)
    scope.update(namespace)
    compiled, scopes = {}, [scope]
    for module in modules:
        for name, function in templates(module).items():
            for bound_name, constants in (function.variants or {name: None}).items():
                names = scope if constants is None else {**scope, **constants}
                scopes += [] if names is scope else [names]
                code = function.__code__.replace(co_filename=namespace["__file__"], co_name=bound_name)
                bound = types.FunctionType(code, names, bound_name, function.__defaults__)
                bound.__qualname__ = bound_name  # Numba's cache files are named by it
                options = {k: (v(names) if callable(v) else v) for k, v in function.numba_options.items()}
                compiled[bound_name] = numba.njit(**{**OPTIONS, **options})(bound)
    for names in scopes:
        names.update(compiled)
    namespace.update(compiled)
