"""The Numba cache key (cordsim.JIT_SOURCES) covers every compiled function that calls into
another file: Numba checks only a compiled function's own file, so a function compiled outside
the key that called one inside it, or a compiled module inside it that imported from outside,
could be served stale code from the cache."""

import ast
from pathlib import Path

import cordsim

PACKAGE = Path(cordsim.__file__).parent


def _in_key(path: Path) -> bool:
    rel = path.relative_to(PACKAGE)
    return any(rel == Path(part) or Path(part) in rel.parents for part in cordsim.JIT_SOURCES)


def _compiled_functions(tree: ast.Module) -> list[ast.FunctionDef]:
    def is_jit(dec: ast.expr) -> bool:
        node = dec.func if isinstance(dec, ast.Call) else dec
        name = node.attr if isinstance(node, ast.Attribute) else getattr(node, "id", "")
        return "jit" in name or name in ("point", "block", "overload", "intrinsic")
    return [f for f in ast.walk(tree) if isinstance(f, ast.FunctionDef)
            and any(is_jit(d) for d in f.decorator_list)]


def _cordsim_imports(tree: ast.Module) -> set[str]:
    return {n.module for n in ast.walk(tree)
            if isinstance(n, ast.ImportFrom) and (n.module or "").startswith("cordsim")}


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        yield path, ast.parse(path.read_text())


def test_every_part_of_the_key_holds_compiled_code():
    compiled = {path.relative_to(PACKAGE).parts[0] for path, tree in _modules()
                if _compiled_functions(tree)}
    # cordsim.precision compiles no function of its own: it rewrites the kernel modules' source
    # into their float32 twins, so what it does is compiled code all the same
    assert set(cordsim.JIT_SOURCES) - {"precision.py"} <= compiled
    assert "precision.py" in cordsim.JIT_SOURCES


def test_compiled_code_outside_the_key_calls_only_numba_numpy_math_and_builtins():
    for path, tree in _modules():
        if _in_key(path):
            continue
        for fn in _compiled_functions(tree):
            for call in (n for n in ast.walk(fn) if isinstance(n, ast.Call)):
                f = call.func
                root = f
                while isinstance(root, ast.Attribute):
                    root = root.value
                ok = (isinstance(f, ast.Name) and f.id in dir(__builtins__)) or (
                    isinstance(root, ast.Name) and root.id in ("numba", "np", "math"))
                assert ok, f"{path.name}:{call.lineno}: {fn.name} calls {ast.unparse(f)}"


def test_compiled_modules_in_the_key_import_nothing_from_outside_it():
    inside = {".".join(("cordsim", *p.relative_to(PACKAGE).with_suffix("").parts))
              for p, _ in _modules() if _in_key(p)}
    inside |= {f"cordsim.{part}" for part in cordsim.JIT_SOURCES}
    for path, tree in _modules():
        if _in_key(path) and _compiled_functions(tree):
            outside = {m for m in _cordsim_imports(tree)
                       if not any(m == i or m.startswith(i + ".") for i in inside)}
            assert not outside, f"{path.relative_to(PACKAGE)} imports {sorted(outside)}"
