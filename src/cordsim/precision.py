"""Working precision of the element and law arithmetic: float64 (the default) or float32 (the
field's single-precision impact executables: element and law arithmetic in float32; nodal
coordinates, velocities, forces and the time integration stay float64).

The float32 kernels are not a second copy of the source. :func:`twin` compiles a kernel module's
own source once more with every float literal (and ``math.nan`` / ``inf`` / ``pi``) made a NumPy
float32 scalar, its module-level ``REAL = np.float64`` made ``np.float32`` and its float
constants and arrays (its own and those it imports) rounded to float32, and with its imports of
other kernel modules bound to their twins (:data:`TWINNED`) and of
:mod:`cordsim.materials.vecmath` to :mod:`cordsim.materials.vecmath32`. Numba then types every
body in single precision (a float64 literal would promote it), which
``tests/test_precision.py`` checks on the compiled code. A twin's functions keep their source
file and lines, so Numba's disk cache is stamped by the real source, under qualified names
``float32.<name>`` of their own; the twin module is registered in ``sys.modules`` as
``<module>[float32]``.

:func:`cordsim.materials.single_precision` gives a built material's float32 form (parameters
rounded by :func:`single_params`, the twin's kernel, float32 state).
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import inspect
import sys
import threading
import types
from typing import Any, NamedTuple

import numpy as np

#: the working precisions of the element and law arithmetic (``precision`` settings)
PRECISIONS = ("float64", "float32")

#: kernel modules with float literals in jitted code: each gets a float32 twin
TWINNED = frozenset({
    "cordsim.materials.eigen", "cordsim.materials.tensor", "cordsim.materials.kernel",
    "cordsim.materials.viscoelastic", "cordsim.materials.variant", "cordsim.materials.damage",
    "cordsim.materials.failure", "cordsim.materials.poroviscous", "cordsim.materials.law",
    "cordsim.materials.ogden", "cordsim.materials.linear_elastic", "cordsim.materials.null",
    "cordsim.solver.full_block", "cordsim.solver.reduced_block", "cordsim.solver.elements",
    "cordsim.solver.element_stress",
})
#: modules written for float32 by hand, in place of their float64 counterparts
REPLACED = {"cordsim.materials.vecmath": "cordsim.materials.vecmath32"}

_MATH_CONSTANTS = ("nan", "inf", "pi", "e", "tau")
_TWINS: dict[str, types.ModuleType] = {}
#: one builder at a time (the engine's threads ask for the element twins; a twin builds the twins
#: it imports, hence reentrant)
_BUILDING = threading.RLock()


def check_precision(key: str, value: Any) -> str:
    """``value`` if it names a precision, else a ValueError naming ``key``."""
    if value not in PRECISIONS:
        raise ValueError(f"{key} = {value!r}; allowed: {', '.join(PRECISIONS)}")
    return value


class _Single(ast.NodeTransformer):
    """Float literals and math constants to float32 calls; ``REAL`` to np.float32; imports of
    kernel modules to their twins; every module-level function renamed for the disk cache."""

    def __init__(self, package: str):
        self.package = package

    @staticmethod
    def _single(node: ast.expr) -> ast.expr:
        return ast.copy_location(ast.Call(ast.Name("__single__", ast.Load()), [node], []), node)

    def visit_Constant(self, node: ast.Constant) -> ast.expr:
        return self._single(node) if type(node.value) is float else node

    def visit_BinOp(self, node: ast.BinOp) -> ast.expr:
        # (0.0,) * 21: Python folds it into one constant, which the calls would prevent
        if (isinstance(node.op, ast.Mult) and isinstance(node.left, ast.Tuple)
                and isinstance(node.right, ast.Constant) and type(node.right.value) is int):
            repeated = ast.Tuple(node.left.elts * node.right.value, ast.Load())
            return self.visit(ast.copy_location(repeated, node))
        return self.generic_visit(node)

    def visit_Attribute(self, node: ast.Attribute) -> ast.expr:
        if (isinstance(node.value, ast.Name) and node.value.id == "math"
                and node.attr in _MATH_CONSTANTS):
            return self._single(node)
        return self.generic_visit(node)

    def visit_Assign(self, node: ast.Assign) -> ast.AST:
        if [ast.unparse(t) for t in node.targets] == ["REAL"]:
            node.value = ast.copy_location(ast.parse("__single__", mode="eval").body, node.value)
            return node
        return self.generic_visit(node)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> ast.AST | list[ast.stmt]:
        module = importlib.util.resolve_name("." * node.level + (node.module or ""),
                                             self.package)
        kept, bound = [], []
        for alias in node.names:
            full = f"{module}.{alias.name}"
            name = alias.asname or alias.name
            if full in TWINNED or full in REPLACED:
                bound.append(ast.parse(f"{name} = __twin__({full!r})").body[0])
            elif module in TWINNED or module in REPLACED:
                bound.append(ast.parse(f"{name} = __twin__({module!r}).{alias.name}").body[0])
            else:
                kept.append(alias)
        out = ([ast.ImportFrom(node.module, kept, node.level)] if kept else []) + bound
        return [ast.copy_location(s, node) for s in out]

    def visit_Module(self, node: ast.Module) -> ast.Module:
        self.generic_visit(node)
        for stmt in node.body:  # module level only: Numba rejects decorated inner functions
            if isinstance(stmt, ast.FunctionDef):
                stmt.decorator_list.append(ast.Name("__renamed__", ast.Load()))
        return node


def _renamed(func):
    """The innermost decorator of every twin function: its own disk-cache entry."""
    func.__qualname__ = f"float32.{func.__qualname__}"
    return func


def _to_single(value: Any) -> Any:
    """A module-level float, float64 array or tuple of floats in float32; anything else as is."""
    if type(value) is float:
        return np.float32(value)
    if isinstance(value, np.ndarray) and value.dtype == np.float64:
        return value.astype(np.float32)
    if type(value) is tuple and value and all(type(v) is float for v in value):
        return tuple(np.float32(v) for v in value)
    return value


def twin(name: str) -> types.ModuleType:
    """The float32 twin of kernel module ``name`` (built once per process)."""
    if name in REPLACED:
        return importlib.import_module(REPLACED[name])
    if name not in TWINNED:
        raise ValueError(f"module {name!r} has no float32 twin; allowed: {sorted(TWINNED)}")
    with _BUILDING:
        return _TWINS[name] if name in _TWINS else _build(name)


def _build(name: str) -> types.ModuleType:
    """The twin of ``name``, registered (here and in ``sys.modules``) before its source runs, so
    that an import which reaches it again finds it."""
    original = importlib.import_module(name)
    path = inspect.getsourcefile(original)
    tree = _Single(original.__package__).visit(ast.parse(inspect.getsource(original)))
    module = types.ModuleType(f"{name}[float32]", original.__doc__)
    module.__dict__.update(__file__=path, __package__=original.__package__, __single__=np.float32,
                           __twin__=twin, __renamed__=_renamed)
    _TWINS[name] = sys.modules[module.__name__] = module
    exec(compile(ast.fix_missing_locations(tree), path, "exec"), module.__dict__)
    for key, value in list(module.__dict__.items()):
        if isinstance(value, type) and value.__module__ == module.__name__:
            # a class the source defines (parameter and state records): the original, so that
            # both precisions' values are of one type and the laws' dispatch on it holds
            module.__dict__[key] = getattr(original, key)
        else:
            module.__dict__[key] = _to_single(value)
    return module


def in_precision(module: types.ModuleType, precision: str) -> types.ModuleType:
    """``module`` itself for float64, its float32 twin for float32 (the kernels' callers pick
    their kernels from it by name)."""
    return module if check_precision("precision", precision) == "float64" else twin(
        module.__name__)


def single_params(params: NamedTuple) -> NamedTuple:
    """Kernel parameters with every float (nested tuples and NamedTuples included) rounded to
    float32, so that the law's twin is compiled for float32 parameters."""
    def convert(value):
        if isinstance(value, tuple):
            items = [convert(v) for v in value]
            return type(value)(*items) if hasattr(value, "_fields") else tuple(items)
        return np.float32(value) if type(value) is float else value
    return convert(params)


__all__ = ["PRECISIONS", "REPLACED", "TWINNED", "check_precision", "in_precision",
           "single_params", "twin"]
