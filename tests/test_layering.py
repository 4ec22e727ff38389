"""The package's layering: every import of one part of ``cordsim`` by another points down.

The parts are the subpackages and root modules of ``src/cordsim``; :data:`LAYERS` lists them
from the bottom (leaves that import no other part) to the top (the entry points), as
docs/architecture.md draws them. A part may import any part of a lower layer and none of its own
or a higher one, so the physics never depends on the workflow's plan, the report or the
configuration checks, and no import loop can form between parts.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "cordsim"

#: bottom to top
LAYERS = (
    ("units", "io", "analysis", "precision"),
    ("materials", "data"),
    ("mesh", "solver"),
    ("scenarios",),
    ("validation", "gap"),
    ("fitting", "studies"),
    ("plan", "reporting"),
    ("config",),
    ("cli", "bench"),
)
RANK = {part: rank for rank, parts in enumerate(LAYERS) for part in parts}


def _parts() -> set[str]:
    return {p.name.removesuffix(".py") for p in PACKAGE.iterdir()
            if (p.is_dir() and (p / "__init__.py").exists())
            or (p.suffix == ".py" and p.name != "__init__.py")}


def _imports(path: Path, parts: set[str]) -> set[str]:
    """The parts of cordsim that the module at ``path`` imports (at any depth of its code)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("cordsim"):
            dotted = node.module.split(".")
            names = dotted[1:2] if len(dotted) > 1 else [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            names = [a.name.split(".")[1] for a in node.names if a.name.startswith("cordsim.")]
        else:
            continue
        found |= set(names) & parts
    return found


def test_every_part_has_a_layer():
    assert _parts() == set(RANK)


@pytest.mark.parametrize("part", sorted(RANK))
def test_a_part_imports_only_lower_layers(part):
    parts = _parts()
    root = PACKAGE / part
    files = sorted(root.rglob("*.py")) if root.is_dir() else [PACKAGE / f"{part}.py"]
    upward = sorted(f"{path.relative_to(PACKAGE)} imports cordsim.{target}"
                    for path in files for target in _imports(path, parts) - {part}
                    if RANK[target] >= RANK[part])
    assert not upward, upward
