"""cordsim: an open, workflow-managed reproduction of a hyper-viscoelastic spinal cord-pia
finite element study (Ogden + QLV cord, Ogden pia; indentation and pellet-impact validation).

SI units (m, kg, s, N, Pa) everywhere inside the package; configuration values carry their unit
in the key name and are converted once, in :mod:`cordsim.units`.

Importing the package points Numba's on-disk cache (unless ``NUMBA_CACHE_DIR`` is already set) at
``.numba_cache/<source hash>`` inside the project, the hash of :data:`JIT_SOURCES`: Numba does not
notice when a function defined in another file changes, so a cache keyed by the sources of every
compiled function that calls into another file can never serve stale code, and an edit anywhere
else (the gap diagnosis, a scenario, the plots) compiles nothing again and reruns no warm-up.

It also makes idle OpenMP workers sleep (``OMP_WAIT_POLICY=PASSIVE``, unless the variable is set).
The solver runs its element kernels on its own threads and its nodal loops as Numba parallel
loops (OpenMP): a worker left spinning after a nodal loop holds a core the element threads need
(``full``, 2 threads, 50k elements: 857-993 -> 687-768 ns per element-cycle on the 2-core VM;
docs/performance.md, item 15). The OpenMP runtime reads the variable when it starts, at the
first parallel loop, so it must be set on import.
"""

import ast
import hashlib
import os
import sys
from pathlib import Path

__version__ = "0.1.0"


_PACKAGE = Path(__file__).resolve().parent


def _code(path: Path) -> bytes:
    """What a module does, without what it says: its syntax tree with the docstrings removed,
    dumped without positions, so comments, docstrings and layout leave it unchanged."""
    tree = ast.parse(path.read_bytes(), filename=str(path))
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
                and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree).encode()


def source_hash(*parts: str) -> str:
    """SHA-256 (16 hex digits) of the code of the named package parts (subpackages or modules,
    relative to the package: ``"solver"``, ``"scenarios/impact.py"``), or of the whole package
    when none is named. Each simulation rule takes the hash of the code its results depend on
    as a param (:class:`cordsim.plan.common.CommonPlan`): a change to that code reruns it, a
    comment or a docstring does not (:func:`_code`)."""
    digest = hashlib.sha256()
    for root in [_PACKAGE / part for part in parts] or [_PACKAGE]:
        if not root.exists():
            raise ValueError(f"source_hash: {root.relative_to(_PACKAGE)!s} is not part of the "
                             "cordsim package")
        for path in [root] if root.is_file() else sorted(root.rglob("*.py")):
            digest.update(path.relative_to(_PACKAGE).as_posix().encode())
            digest.update(_code(path))
    return digest.hexdigest()[:16]


#: the package parts holding the compiled (Numba) code and everything it calls, and the module
#: that rewrites that code into its float32 twins: the key of the on-disk cache and of the
#: workflow's warm-up. ``bench.py``'s one compiled loop calls nothing
#: and Numba checks its own file, so it needs no key (tests/test_numba_cache.py checks both).
JIT_SOURCES = ("solver", "materials", "precision.py")


def _numba_cache_dir() -> Path:
    project = _PACKAGE.parents[1]
    base = project / ".numba_cache" if (project / "pyproject.toml").exists() else (
        Path.home() / ".cache" / "cordsim" / "numba")
    return base / source_hash(*JIT_SOURCES)


os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
if "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = str(_numba_cache_dir())
    if "numba" in sys.modules:  # imported before cordsim: its config has already read the env
        sys.modules["numba"].config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]
